//! WalkNet (paper §3.4): a BERT-style full-attention encoder that reads the last K frames,
//! canonicalized to the next goal, and predicts the next K. Input projection 219 → d, learned
//! positions, pre-norm encoder layers, output projection → 219, on normalized features; the
//! output is added to the last input frame (`residual`).

use super::layers::{EncoderLayer, LayerNorm};
use crate::motion::features::FEATURES;
use candle_core::{Module, Result, Tensor};
use candle_nn::{Linear, VarBuilder, linear};
use serde::{Deserialize, Serialize};

#[derive(Clone, Copy, Debug, Serialize, Deserialize, PartialEq)]
pub struct WalkNetConfig {
    /// K: frames in, frames out.
    pub frames: usize,
    pub d_model: usize,
    pub heads: usize,
    pub layers: usize,
    pub ff: usize,
    /// Predict each output frame as a change from the last input frame. In absolute terms the
    /// root's canonical position spans metres, and a small relative error per call is
    /// centimetres of root shaking from one frame to the next; as a change from the last frame,
    /// the same error is a fraction of one step.
    #[serde(default)]
    pub residual: bool,
    /// With `residual`: the root's horizontal position is predicted as a change from where
    /// its velocity over the last five input frames would carry it. Finding a velocity means
    /// subtracting two tokens' positions to a hundredth of their spread, which attention does
    /// badly; measured, the network's next-frame root error was twice a whole step without it.
    #[serde(default)]
    pub extrapolate_root: bool,
}

impl WalkNetConfig {
    /// The paper's: 3 layers, 8 heads, width 512.
    pub const PAPER: WalkNetConfig = WalkNetConfig {
        frames: 30,
        d_model: 512,
        heads: 8,
        layers: 3,
        ff: 1024,
        residual: false,
        extrapolate_root: false,
    };
    /// What trains on two CPU cores (DESIGN.md: width 256 runs ≈3× faster than 512).
    pub const SMALL: WalkNetConfig = WalkNetConfig {
        frames: 30,
        d_model: 256,
        heads: 8,
        layers: 3,
        ff: 512,
        residual: false,
        extrapolate_root: false,
    };
    /// For tests.
    pub const TINY: WalkNetConfig = WalkNetConfig {
        frames: 30,
        d_model: 32,
        heads: 4,
        layers: 1,
        ff: 64,
        residual: false,
        extrapolate_root: false,
    };

    /// Multiply–adds of one forward pass over one window, ×2 for FLOPs.
    pub fn flops(&self) -> u64 {
        let (k, d, f, l) =
            (self.frames as u64, self.d_model as u64, self.ff as u64, self.layers as u64);
        let io = 2 * k * FEATURES as u64 * d * 2;
        let per_layer = 2 * k * (4 * d * d + 2 * d * f) + 2 * 2 * k * k * d;
        io + l * per_layer
    }
}

pub struct WalkNet {
    pub config: WalkNetConfig,
    input: Linear,
    positions: Tensor,
    layers: Vec<EncoderLayer>,
    norm: LayerNorm,
    output: Linear,
}

impl WalkNet {
    pub fn new(config: WalkNetConfig, vb: VarBuilder) -> Result<Self> {
        let d = config.d_model;
        Ok(WalkNet {
            config,
            input: linear(FEATURES, d, vb.pp("input"))?,
            positions: vb.get_with_hints(
                (config.frames, d),
                "positions",
                candle_nn::Init::Randn { mean: 0.0, stdev: 0.02 },
            )?,
            layers: (0..config.layers)
                .map(|i| EncoderLayer::new(d, config.heads, config.ff, vb.pp(format!("layer{i}"))))
                .collect::<Result<_>>()?,
            norm: LayerNorm::new(d, vb.pp("norm"))?,
            output: linear(d, FEATURES, vb.pp("output"))?,
        })
    }

    /// `[batch, K, 219]` normalized frames → the next `[batch, K, 219]`.
    pub fn forward(&self, x: &Tensor) -> Result<Tensor> {
        let mut h = self.input.forward(x)?.broadcast_add(&self.positions)?;
        for l in &self.layers {
            h = l.forward(&h)?;
        }
        let y = self.output.forward(&self.norm.forward(&h)?)?;
        if !self.config.residual {
            return Ok(y);
        }
        let k = self.config.frames;
        let last = x.narrow(1, k - 1, 1)?;
        let y = y.broadcast_add(&last)?;
        if !self.config.extrapolate_root || k < 6 {
            return Ok(y);
        }
        // Velocity per frame of root x and z (features 0 and 2), times 1..=K frames ahead.
        let velocity = ((&last - x.narrow(1, k - 6, 1)?)? / 5.0)?;
        let mut mask = vec![0f32; FEATURES];
        mask[0] = 1.0;
        mask[2] = 1.0;
        let mask = Tensor::from_vec(mask, (1, 1, FEATURES), x.device())?;
        let ahead = Tensor::arange(1u32, k as u32 + 1, x.device())?
            .to_dtype(x.dtype())?
            .reshape((1, k, 1))?;
        y + velocity.broadcast_mul(&mask)?.broadcast_mul(&ahead)?
    }
}
