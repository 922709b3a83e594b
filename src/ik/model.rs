//! The shipped pose prior (`assets/models/prior.safetensors`, card `prior.ron`): the VAE's
//! weights plus the joint ranges measured on its training data, which tell an unnatural
//! solution from a natural one.

use crate::body::limits::JointRanges;
use crate::nets::error::ModelError;
use crate::nets::loader;
use crate::nets::prior::{PosePrior, PriorConfig};
use candle_core::{Device, Result, Tensor};
use std::path::Path;

const SHIPPED_WEIGHTS: &[u8] = include_bytes!("../../assets/models/prior.safetensors");
const SHIPPED_CARD: &str = include_str!("../../assets/models/prior.ron");

/// What the shipped weights are: `assets/models/prior.ron` (metrics measured by `cargo run
/// --release -p choreo-lab --bin prior_metrics` and `ik_metrics`).
pub type PriorCard = crate::nets::card::Card<PriorConfig>;

impl PriorCard {
    pub fn shipped() -> std::result::Result<PriorCard, ModelError> {
        PriorCard::parse("assets/models/prior.ron", SHIPPED_CARD)
    }
}

pub struct Prior {
    pub net: PosePrior,
    pub ranges: JointRanges,
    pub device: Device,
}

impl Prior {
    /// The weights in the binary, loaded once.
    pub fn shipped() -> std::result::Result<&'static Prior, ModelError> {
        static P: std::sync::OnceLock<std::result::Result<Prior, String>> =
            std::sync::OnceLock::new();
        P.get_or_init(|| {
            PriorCard::shipped()
                .and_then(|c| Prior::from_bytes(c.config, SHIPPED_WEIGHTS))
                .map_err(|e| e.to_string())
        })
        .as_ref()
        .map_err(|e| ModelError::File {
            file: "assets/models/prior.safetensors".into(),
            message: e.clone(),
        })
    }

    /// The shipped format: the network's tensors plus `ranges` (see [`JointRanges::to_vec`]).
    pub fn from_bytes(config: PriorConfig, bytes: &[u8]) -> std::result::Result<Prior, ModelError> {
        let mut w = loader::shipped::<PosePrior>(config, bytes, &["ranges"])?;
        let ranges =
            w.extra.remove("ranges").ok_or_else(|| ModelError::Missing("ranges".into()))?;
        let ranges = JointRanges::from_slice(&ranges.to_vec1::<f32>()?)
            .ok_or_else(|| ModelError::WrongSize("ranges".into()))?;
        Ok(Prior { net: w.net, ranges, device: Device::Cpu })
    }

    /// A training checkpoint, with ranges measured elsewhere.
    pub fn load(dir: &Path, ranges: JointRanges) -> std::result::Result<Prior, ModelError> {
        Ok(Prior { net: loader::checkpoint::<PosePrior>(dir)?.net, ranges, device: Device::Cpu })
    }

    /// A checkpoint and ranges in the shipped format.
    pub fn checkpoint_to_bytes(dir: &Path, ranges: &JointRanges) -> Result<Vec<u8>> {
        let device = Device::Cpu;
        let mut tensors = candle_core::safetensors::load(dir.join("model.safetensors"), &device)?;
        let r = ranges.to_vec();
        let n = r.len();
        tensors.insert("ranges".into(), Tensor::from_vec(r, n, &device)?);
        crate::nets::card::to_bytes(&tensors)
    }
}
