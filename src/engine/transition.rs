//! Transitions with TransNet (paper §3.6–3.7): from the last frames of what the body is doing
//! into a target pose (an action's anchor, a walking pose placed along the next path, a
//! standing pose), infilling the frames between, in the target's canonical frame (the target at
//! the origin facing +Z).

use crate::motion::Motion;
use crate::motion::canonical::Canonical;
use crate::motion::features::{FEATURES, decode_frame, encode_frame};
use crate::nets::error::ModelError;
use crate::nets::loader;
use crate::nets::transnet::{TransNet, TransNetConfig};
use candle_core::{Device, Result, Tensor};
use candle_nn::VarMap;
use glam::{Quat, Vec3};
use std::path::Path;

const SHIPPED_WEIGHTS: &[u8] = include_bytes!("../../assets/models/transnet.safetensors");
const SHIPPED_CARD: &str = include_str!("../../assets/models/transnet.ron");

/// What the shipped weights are: `assets/models/transnet.ron`.
pub type TransCard = crate::nets::card::Card<TransNetConfig>;

impl TransCard {
    pub fn shipped() -> std::result::Result<TransCard, ModelError> {
        TransCard::parse("assets/models/transnet.ron", SHIPPED_CARD)
    }
}

pub struct TransModel {
    pub net: TransNet,
    mean: Vec<f32>,
    std: Vec<f32>,
    device: Device,
}

impl TransModel {
    /// A training checkpoint (`choreo train transnet --out DIR`).
    pub fn load(dir: &Path) -> std::result::Result<TransModel, ModelError> {
        let mut w = loader::checkpoint::<TransNet>(dir)?;
        let (mean, std) = loader::stats(&mut w.extra)?;
        Ok(TransModel { net: w.net, mean, std, device: Device::Cpu })
    }

    /// The weights that ship in the binary (`assets/models/transnet.safetensors`, described by
    /// `transnet.ron`; trained on Bandai, HDM05 and CMU data, CC BY-NC 4.0).
    pub fn shipped() -> std::result::Result<TransModel, ModelError> {
        Self::from_bytes(TransCard::shipped()?.config, SHIPPED_WEIGHTS)
    }

    /// The shipped format: the network's tensors plus `stats.mean` and `stats.std`.
    pub fn from_bytes(
        config: TransNetConfig,
        bytes: &[u8],
    ) -> std::result::Result<TransModel, ModelError> {
        let mut w = loader::shipped::<TransNet>(config, bytes, &["stats.mean", "stats.std"])?;
        let (mean, std) = loader::stats(&mut w.extra)?;
        Ok(TransModel { net: w.net, mean, std, device: Device::Cpu })
    }

    /// Random weights, always the same ones (tests, benchmarks).
    pub fn untrained(config: TransNetConfig) -> std::result::Result<TransModel, ModelError> {
        let device = Device::Cpu;
        let varmap = VarMap::new();
        let net = TransNet::new(config, crate::nets::seeded::var_builder(&varmap, 1, &device))?;
        Ok(TransModel { net, mean: vec![0.0; FEATURES], std: vec![1.0; FEATURES], device })
    }

    /// The frames from the end of `m` (at least the seed's length) into the target pose: the
    /// infilled frames joined to both ends (`continuity`), then the target itself.
    pub fn transition(
        &self,
        m: &Motion,
        target_root: Vec3,
        target: &[Quat; crate::body::JOINTS],
    ) -> Result<Motion> {
        let mut out = self.infill(m, target_root, target)?;
        super::continuity::join(m, &mut out, (target_root, target));
        out.push(target_root, *target);
        Ok(out)
    }

    /// The network's infilled frames alone, as it puts them out.
    pub fn infill(
        &self,
        m: &Motion,
        target_root: Vec3,
        target: &[Quat; crate::body::JOINTS],
    ) -> Result<Motion> {
        let c = self.net.config;
        if m.len() < c.seed {
            return Err(candle_core::Error::Msg(format!(
                "a transition needs {} frames before it, got {}",
                c.seed,
                m.len()
            )));
        }
        let goal = Motion { fps: m.fps, root: vec![target_root], rotations: vec![*target] };
        let canon = Canonical::of_frame(&goal, 0);
        let start = m.len() - c.seed;
        let before = canon.apply(&Motion {
            fps: m.fps,
            root: m.root[start..].to_vec(),
            rotations: m.rotations[start..].to_vec(),
        });
        let anchor = canon.apply(&goal);
        let mut data = vec![0f32; c.frames * FEATURES];
        let mut put = |i: usize, f: [f32; FEATURES]| {
            for k in 0..FEATURES {
                data[i * FEATURES + k] = (f[k] - self.mean[k]) / self.std[k];
            }
        };
        for i in 0..c.seed {
            put(i, encode_frame(before.root[i], &before.rotations[i]));
        }
        put(c.frames - 1, encode_frame(anchor.root[0], &anchor.rotations[0]));
        let mask: Vec<f32> =
            (0..c.frames).map(|i| if c.infilled().contains(&i) { 1.0 } else { 0.0 }).collect();
        let x = Tensor::from_vec(data, (1, c.frames, FEATURES), &self.device)?;
        let mask = Tensor::from_vec(mask, (1, c.frames, 1), &self.device)?;
        let y = self.net.forward(&x, &mask)?.get(0)?.to_vec2::<f32>()?;
        let mut out = Motion::new(m.fps);
        for row in &y[c.infilled()] {
            let mut f = [0.0; FEATURES];
            for k in 0..FEATURES {
                f[k] = row[k] * self.std[k] + self.mean[k];
            }
            canon.invert_features(&mut f);
            let (r, q) = decode_frame(&f);
            out.push(r, q);
        }
        Ok(out)
    }
}
