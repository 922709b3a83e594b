//! TransNet (paper §3.6): a masked in-betweener. It reads M frames canonicalized to the last
//! one — the seed (the last frames of walking), the anchor pose at the origin, and between
//! them masked frames — and predicts every frame; the masked ones are the transition. Each
//! token is a frame's 219 normalized features plus a flag saying whether it is masked (the
//! features of a masked frame are zero), projected to d, with learned positions, through a
//! full-attention encoder (the same pre-norm layers as WalkNet), projected back to 219.

use super::layers::{EncoderLayer, LayerNorm};
use crate::motion::features::FEATURES;
use candle_core::{Module, Result, Tensor, D};
use candle_nn::{linear, Linear, VarBuilder};
use serde::{Deserialize, Serialize};

#[derive(Clone, Copy, Debug, Serialize, Deserialize, PartialEq)]
pub struct TransNetConfig {
    /// M: frames in a window; the last is the anchor.
    pub frames: usize,
    /// Leading frames that are always given (the seed).
    pub seed: usize,
    pub d_model: usize,
    pub heads: usize,
    pub layers: usize,
    pub ff: usize,
}

impl TransNetConfig {
    /// The paper's window: 60 seed frames, 59 infilled, the anchor; 3 layers, 8 heads, width 512.
    pub const PAPER: TransNetConfig = TransNetConfig { frames: 120, seed: 60, d_model: 512, heads: 8, layers: 3, ff: 1024 };
    /// What trains on two CPU cores: a 30-frame seed (WalkNet's K, all the engine keeps of the
    /// walk anyway), 59 infilled frames (2 s), the anchor; width 256.
    pub const SMALL: TransNetConfig = TransNetConfig { frames: 90, seed: 30, d_model: 256, heads: 8, layers: 3, ff: 512 };
    /// For tests.
    pub const TINY: TransNetConfig = TransNetConfig { frames: 40, seed: 10, d_model: 32, heads: 4, layers: 1, ff: 64 };

    /// The frames a full mask covers: between the seed and the anchor.
    pub fn infilled(&self) -> std::ops::Range<usize> {
        self.seed..self.frames - 1
    }
}

pub struct TransNet {
    pub config: TransNetConfig,
    input: Linear,
    positions: Tensor,
    layers: Vec<EncoderLayer>,
    norm: LayerNorm,
    output: Linear,
}

impl TransNet {
    pub fn new(config: TransNetConfig, vb: VarBuilder) -> Result<Self> {
        let d = config.d_model;
        Ok(TransNet {
            config,
            input: linear(FEATURES + 1, d, vb.pp("input"))?,
            positions: vb.get_with_hints((config.frames, d), "positions", candle_nn::Init::Randn { mean: 0.0, stdev: 0.02 })?,
            layers: (0..config.layers).map(|i| EncoderLayer::new(d, config.heads, config.ff, vb.pp(format!("layer{i}")))).collect::<Result<_>>()?,
            norm: LayerNorm::new(d, vb.pp("norm"))?,
            output: linear(d, FEATURES, vb.pp("output"))?,
        })
    }

    /// `frames` `[b, M, 219]` normalized, `mask` `[b, M, 1]` (1 = masked) → `[b, M, 219]`.
    /// Masked frames' features are zeroed here, whatever the caller put there.
    pub fn forward(&self, frames: &Tensor, mask: &Tensor) -> Result<Tensor> {
        let visible = frames.broadcast_mul(&(1.0 - mask)?)?;
        let x = Tensor::cat(&[visible, mask.clone()], D::Minus1)?;
        let mut h = self.input.forward(&x)?.broadcast_add(&self.positions)?;
        for l in &self.layers {
            h = l.forward(&h)?;
        }
        self.output.forward(&self.norm.forward(&h)?)
    }

    /// Multiply–adds ×2 of one forward pass.
    pub fn flops(&self) -> u64 {
        let c = self.config;
        let (m, d, f, l) = (c.frames as u64, c.d_model as u64, c.ff as u64, c.layers as u64);
        let io = 2 * m * (FEATURES as u64 + 1) * d + 2 * m * d * FEATURES as u64;
        io + l * (2 * m * (4 * d * d + 2 * d * f) + 2 * 2 * m * m * d)
    }
}
