//! The pose prior (paper §3.3 uses VPoser, which is licence-restricted; this is our own of the
//! same kind): a variational autoencoder over the 21 body joints' rotations in 6D. The encoder
//! maps a pose to a Gaussian in a 32-dimensional latent space; the decoder maps any latent to a
//! pose. Inverse kinematics searches the latent space near its origin, where the decoder gives
//! poses like the data's.

use super::rotation::matrices_from_6d;
use crate::motion::pose::{POSE_FEATURES, POSE_JOINTS};
use candle_core::{Module, Result, Tensor};
use candle_nn::{Linear, VarBuilder, linear};
use serde::{Deserialize, Serialize};

#[derive(Clone, Copy, Debug, Serialize, Deserialize, PartialEq)]
pub struct PriorConfig {
    pub latent: usize,
    pub hidden: usize,
}

impl PriorConfig {
    /// VPoser's sizes: 32 latents, 512 hidden units.
    pub const STANDARD: PriorConfig = PriorConfig { latent: 32, hidden: 512 };
    /// For tests.
    pub const TINY: PriorConfig = PriorConfig { latent: 8, hidden: 32 };
}

/// Leaky ReLU from `maximum`, which has a backward pass.
fn leaky(x: &Tensor) -> Result<Tensor> {
    x.maximum(&(x * 0.2)?)
}

pub struct Encoder {
    l1: Linear,
    l2: Linear,
    mu: Linear,
    logvar: Linear,
}

pub struct Decoder {
    l1: Linear,
    l2: Linear,
    out: Linear,
}

pub struct PosePrior {
    pub config: PriorConfig,
    pub encoder: Encoder,
    pub decoder: Decoder,
}

impl PosePrior {
    pub fn new(config: PriorConfig, vb: VarBuilder) -> Result<Self> {
        let (h, l) = (config.hidden, config.latent);
        let e = vb.pp("encoder");
        let d = vb.pp("decoder");
        Ok(PosePrior {
            config,
            encoder: Encoder {
                l1: linear(POSE_FEATURES, h, e.pp("l1"))?,
                l2: linear(h, h, e.pp("l2"))?,
                mu: linear(h, l, e.pp("mu"))?,
                logvar: linear(h, l, e.pp("logvar"))?,
            },
            decoder: Decoder {
                l1: linear(l, h, d.pp("l1"))?,
                l2: linear(h, h, d.pp("l2"))?,
                out: linear(h, POSE_FEATURES, d.pp("out"))?,
            },
        })
    }

    /// Poses `[b, 126]` → the latent Gaussians' means and log-variances, each `[b, latent]`.
    pub fn encode(&self, pose: &Tensor) -> Result<(Tensor, Tensor)> {
        let e = &self.encoder;
        let h = leaky(&e.l2.forward(&leaky(&e.l1.forward(pose)?)?)?)?;
        Ok((e.mu.forward(&h)?, e.logvar.forward(&h)?.clamp(-12.0, 6.0)?))
    }

    /// Latents `[b, latent]` → local rotation matrices of joints 1..=21, `[b, 21, 3, 3]`.
    pub fn decode(&self, z: &Tensor) -> Result<Tensor> {
        let d = &self.decoder;
        let six = d.out.forward(&leaky(&d.l2.forward(&leaky(&d.l1.forward(z)?)?)?)?)?;
        let b = z.dim(0)?;
        matrices_from_6d(&six.reshape((b, POSE_JOINTS, 6))?)
    }

    /// Multiply–adds ×2 of decoding one latent.
    pub fn decode_flops(&self) -> u64 {
        let (h, l) = (self.config.hidden as u64, self.config.latent as u64);
        2 * (l * h + h * h + h * POSE_FEATURES as u64)
    }
}
