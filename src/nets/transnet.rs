//! TransNet (paper §3.6): a masked in-betweener. It reads M frames canonicalized to the last
//! one — the seed (the last frames of walking), the anchor pose at the origin, and between
//! them masked frames — and predicts every frame; the masked ones are the transition. Each
//! token is a frame's 219 normalized features plus a flag saying whether it is masked (the
//! features of a masked frame are zero), projected to d, with learned positions, through a
//! full-attention encoder (the same pre-norm layers as WalkNet), projected back to 219.
//!
//! **Interpolation as the base** (`interpolate`). Predicting the masked frames outright, the
//! first run lost to plain linear interpolation where it matters most: at step 3,500 its
//! frames were 28 cm per joint off the held-out truth against interpolation's 18 cm, because
//! the root — a few normalized units that are metres — came out wrong by tens of centimetres,
//! while interpolation gets a transition's root nearly right for free. So, as in two-stage
//! in-betweeners (Qin et al. 2022), the masked frames are first filled by linear interpolation
//! between the nearest given frames on either side, that is what the network reads in their
//! place, and its output is added to it: it learns the motion interpolation misses (the bend,
//! the steps, the arms), starting from interpolation's answer rather than from nothing.

use super::layers::{EncoderLayer, LayerNorm};
use crate::motion::features::FEATURES;
use candle_core::{D, Module, Result, Tensor};
use candle_nn::{Linear, VarBuilder, linear};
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
    /// Masked frames read, and the output adds to, linear interpolation (module doc). Runs
    /// from before it have none.
    #[serde(default)]
    pub interpolate: bool,
}

impl TransNetConfig {
    /// The paper's window: 60 seed frames, 59 infilled, the anchor; 3 layers, 8 heads, width 512.
    pub const PAPER: TransNetConfig = TransNetConfig {
        frames: 120,
        seed: 60,
        d_model: 512,
        heads: 8,
        layers: 3,
        ff: 1024,
        interpolate: true,
    };
    /// What trains on two CPU cores: a 30-frame seed (WalkNet's K, all the engine keeps of the
    /// walk anyway), 59 infilled frames (2 s), the anchor; width 256.
    pub const SMALL: TransNetConfig = TransNetConfig {
        frames: 90,
        seed: 30,
        d_model: 256,
        heads: 8,
        layers: 3,
        ff: 512,
        interpolate: true,
    };
    /// For tests.
    pub const TINY: TransNetConfig = TransNetConfig {
        frames: 40,
        seed: 10,
        d_model: 32,
        heads: 4,
        layers: 1,
        ff: 64,
        interpolate: true,
    };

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
            positions: vb.get_with_hints(
                (config.frames, d),
                "positions",
                candle_nn::Init::Randn { mean: 0.0, stdev: 0.02 },
            )?,
            layers: (0..config.layers)
                .map(|i| EncoderLayer::new(d, config.heads, config.ff, vb.pp(format!("layer{i}"))))
                .collect::<Result<_>>()?,
            norm: LayerNorm::new(d, vb.pp("norm"))?,
            output: if config.interpolate {
                // Small, so that the network starts out close to interpolation's answer.
                let o = vb.pp("output");
                let w = o.get_with_hints(
                    (FEATURES, d),
                    "weight",
                    candle_nn::Init::Randn { mean: 0.0, stdev: 1e-3 },
                )?;
                Linear::new(
                    w,
                    Some(o.get_with_hints(FEATURES, "bias", candle_nn::Init::Const(0.0))?),
                )
            } else {
                linear(d, FEATURES, vb.pp("output"))?
            },
        })
    }

    /// `[M, M]`: row i is frame i as a blend of the given frames — itself where given, else
    /// the linear interpolation between the nearest given frames before and after it (or the
    /// nearest one, at either end).
    pub fn interpolation(mask: &[f32]) -> Vec<f32> {
        let m = mask.len();
        let given: Vec<usize> = (0..m).filter(|&i| mask[i] < 0.5).collect();
        let mut w = vec![0f32; m * m];
        for i in 0..m {
            let before = given.iter().rev().find(|&&g| g <= i).copied();
            let after = given.iter().find(|&&g| g >= i).copied();
            match (before, after) {
                (Some(a), Some(b)) if a != b => {
                    let t = (i - a) as f32 / (b - a) as f32;
                    w[i * m + a] = 1.0 - t;
                    w[i * m + b] = t;
                }
                (Some(a), _) | (None, Some(a)) => w[i * m + a] = 1.0,
                (None, None) => {}
            }
        }
        w
    }

    /// `frames` `[b, M, 219]` normalized, `mask` `[b, M, 1]` (1 = masked) → `[b, M, 219]`.
    /// Masked frames' features are replaced here (by zeros, or with `interpolate` by the
    /// interpolation), whatever the caller put there. With `interpolate` every item of the
    /// batch must share the first item's mask.
    pub fn forward(&self, frames: &Tensor, mask: &Tensor) -> Result<Tensor> {
        let visible = frames.broadcast_mul(&(1.0 - mask)?)?;
        let base = if self.config.interpolate {
            let m = self.config.frames;
            let w = Self::interpolation(&mask.get(0)?.flatten_all()?.to_vec1::<f32>()?);
            Some(Tensor::from_vec(w, (1, m, m), frames.device())?.broadcast_matmul(&visible)?)
        } else {
            None
        };
        let x = Tensor::cat(&[base.as_ref().unwrap_or(&visible).clone(), mask.clone()], D::Minus1)?;
        let mut h = self.input.forward(&x)?.broadcast_add(&self.positions)?;
        for l in &self.layers {
            h = l.forward(&h)?;
        }
        let out = self.output.forward(&self.norm.forward(&h)?)?;
        match base {
            Some(b) => out + b,
            None => Ok(out),
        }
    }

    /// Multiply–adds ×2 of one forward pass.
    pub fn flops(&self) -> u64 {
        let c = self.config;
        let (m, d, f, l) = (c.frames as u64, c.d_model as u64, c.ff as u64, c.layers as u64);
        let mut io = 2 * m * (FEATURES as u64 + 1) * d + 2 * m * d * FEATURES as u64;
        if c.interpolate {
            io += 2 * m * m * FEATURES as u64;
        }
        io + l * (2 * m * (4 * d * d + 2 * d * f) + 2 * 2 * m * m * d)
    }
}

#[cfg(test)]
mod tests {
    use super::TransNet;

    #[test]
    fn masked_frames_are_interpolated_between_the_nearest_given_frames() {
        // Given, masked, masked, masked, given, masked (after the last given: held).
        let w = TransNet::interpolation(&[0.0, 1.0, 1.0, 1.0, 0.0, 1.0]);
        let row = |i: usize| &w[i * 6..i * 6 + 6];
        assert_eq!(row(0), &[1.0, 0.0, 0.0, 0.0, 0.0, 0.0]);
        assert_eq!(row(1), &[0.75, 0.0, 0.0, 0.0, 0.25, 0.0]);
        assert_eq!(row(2), &[0.5, 0.0, 0.0, 0.0, 0.5, 0.0]);
        assert_eq!(row(4), &[0.0, 0.0, 0.0, 0.0, 1.0, 0.0]);
        assert_eq!(row(5), &[0.0, 0.0, 0.0, 0.0, 1.0, 0.0]);
    }
}
