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
    /// Predict the root's horizontal position as steps: each output frame's root x and z are
    /// the last input frame's plus the running sum of the network's per-frame steps (the other
    /// features stay absolute). An absolute root in the goal's frame spans metres, and a small
    /// relative error is a lurch of the whole body from one frame to the next; a step is a few
    /// centimetres, and unlike `extrapolate_root` it does not feed the network's own velocity
    /// back into the next prediction.
    #[serde(default)]
    pub root_velocity: bool,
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
        root_velocity: false,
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
        root_velocity: false,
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
        root_velocity: false,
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

/// A root step of one raw output unit, in normalized root units: about a frame's walking (1.3 m/s
/// is 4.3 cm a frame; the root's standard deviation in the goal's frame is 0.6–0.8 m).
pub const ROOT_STEP: f64 = 0.05;

/// The root x/z mask `[1, 1, 219]`, its complement, and the `[K, K]` matrix whose row i sums
/// the steps of frames 0..=i (times [`ROOT_STEP`]).
fn step_tensors(k: usize, dev: &candle_core::Device) -> Result<(Tensor, Tensor, Tensor)> {
    let mut mask = vec![0f32; FEATURES];
    mask[0] = 1.0;
    mask[2] = 1.0;
    let mask = Tensor::from_vec(mask, (1, 1, FEATURES), dev)?;
    let keep = (mask.ones_like()? - &mask)?;
    let tri: Vec<f32> =
        (0..k * k).map(|n| if n % k <= n / k { ROOT_STEP as f32 } else { 0.0 }).collect();
    Ok((mask, keep, Tensor::from_vec(tri, (k, k), dev)?))
}

pub struct WalkNet {
    pub config: WalkNetConfig,
    input: Linear,
    positions: Tensor,
    layers: Vec<EncoderLayer>,
    norm: LayerNorm,
    output: Linear,
    /// With `root_velocity`: the root x/z mask, its complement and the running-sum matrix,
    /// built once (the engine calls the network once per generated frame).
    steps: Option<(Tensor, Tensor, Tensor)>,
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
            steps: if config.root_velocity {
                Some(step_tensors(config.frames, vb.device())?)
            } else {
                None
            },
        })
    }

    /// `y` with its root x and z (features 0 and 2) read as per-frame steps of
    /// [`ROOT_STEP`] normalized units, summed from the last input frame's root (`root_velocity`).
    fn root_from_steps(&self, x: &Tensor, y: &Tensor) -> Result<Tensor> {
        let k = self.config.frames;
        let (mask, keep, tri) = self.steps.as_ref().expect("built with root_velocity");
        let steps = y.broadcast_mul(mask)?;
        let walked = tri.broadcast_left(y.dim(0)?)?.matmul(&steps.contiguous()?)?;
        let last = x.narrow(1, k - 1, 1)?.broadcast_mul(mask)?;
        (y.broadcast_mul(keep)? + walked)?.broadcast_add(&last)
    }

    /// `[batch, K, 219]` normalized frames → the next `[batch, K, 219]`.
    pub fn forward(&self, x: &Tensor) -> Result<Tensor> {
        let mut h = self.input.forward(x)?.broadcast_add(&self.positions)?;
        for l in &self.layers {
            h = l.forward(&h)?;
        }
        let mut y = self.output.forward(&self.norm.forward(&h)?)?;
        if self.config.root_velocity {
            y = self.root_from_steps(x, &y)?;
        }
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

#[cfg(test)]
mod tests {
    use super::*;
    use candle_core::{Device, IndexOp};
    use candle_nn::VarMap;

    #[test]
    fn a_root_velocity_net_walks_its_root_by_the_plain_nets_outputs_as_steps() {
        let dev = Device::Cpu;
        let varmap = VarMap::new();
        let plain =
            WalkNet::new(WalkNetConfig::TINY, super::super::seeded::var_builder(&varmap, 4, &dev))
                .unwrap();
        let stepping = WalkNet::new(
            WalkNetConfig { root_velocity: true, ..WalkNetConfig::TINY },
            super::super::seeded::var_builder(&varmap, 4, &dev),
        )
        .unwrap();
        let k = WalkNetConfig::TINY.frames;
        let x = Tensor::randn(0f32, 1.0, (2, k, FEATURES), &dev).unwrap();
        let raw = plain.forward(&x).unwrap();
        let out = stepping.forward(&x).unwrap();
        for b in 0..2 {
            let last = x.i((b, k - 1)).unwrap().to_vec1::<f32>().unwrap();
            let raw = raw.i(b).unwrap().to_vec2::<f32>().unwrap();
            let out = out.i(b).unwrap().to_vec2::<f32>().unwrap();
            for f in [0usize, 1, 5, k - 1] {
                for j in [0usize, 2] {
                    let walked: f32 = (0..=f).map(|i| raw[i][j]).sum::<f32>() * ROOT_STEP as f32;
                    assert!(
                        (out[f][j] - (last[j] + walked)).abs() < 1e-4,
                        "frame {f}, feature {j}"
                    );
                }
                // Everything else is the plain net's.
                for j in [1usize, 3, 100, FEATURES - 1] {
                    assert!((out[f][j] - raw[f][j]).abs() < 1e-5, "frame {f}, feature {j}");
                }
            }
        }
    }
}
