//! One loader for every network: from the shipped form (a card's config plus safetensors bytes
//! embedded in the binary) or from a training checkpoint folder (`state.json` with the config,
//! `model.safetensors`, and `stats.safetensors` where the network normalizes its features).
//! What ships beside a network's own tensors (normalization statistics, the prior's joint
//! ranges) comes back as `extra`, by name.

use super::error::ModelError;
use super::prior::{PosePrior, PriorConfig};
use super::transnet::{TransNet, TransNetConfig};
use super::walknet::{WalkNet, WalkNetConfig};
use candle_core::{DType, Device, Tensor};
use candle_nn::{VarBuilder, VarMap};
use std::collections::HashMap;
use std::path::Path;

/// A network that can be built from its config and a variable builder.
pub trait Network: Sized {
    type Config: serde::de::DeserializeOwned;
    fn build(config: Self::Config, vb: VarBuilder) -> candle_core::Result<Self>;
}

impl Network for WalkNet {
    type Config = WalkNetConfig;
    fn build(config: WalkNetConfig, vb: VarBuilder) -> candle_core::Result<Self> {
        WalkNet::new(config, vb)
    }
}

impl Network for TransNet {
    type Config = TransNetConfig;
    fn build(config: TransNetConfig, vb: VarBuilder) -> candle_core::Result<Self> {
        TransNet::new(config, vb)
    }
}

impl Network for PosePrior {
    type Config = PriorConfig;
    fn build(config: PriorConfig, vb: VarBuilder) -> candle_core::Result<Self> {
        PosePrior::new(config, vb)
    }
}

/// A loaded network and the tensors that came with it.
pub struct Loaded<N> {
    pub net: N,
    /// By name: `stats.mean`, `stats.std` (normalization statistics), `ranges` (the prior's).
    pub extra: HashMap<String, Tensor>,
}

/// The shipped form: `bytes` (a safetensors file) holds the network's tensors and the `extra`
/// ones, which are taken out before the network is built.
pub fn shipped<N: Network>(
    config: N::Config,
    bytes: &[u8],
    extra: &[&str],
) -> Result<Loaded<N>, ModelError> {
    let device = Device::Cpu;
    let mut tensors = candle_core::safetensors::load_buffer(bytes, &device)?;
    let extra = extra.iter().filter_map(|name| tensors.remove_entry(*name)).collect();
    let net = N::build(config, VarBuilder::from_tensors(tensors, DType::F32, &device))?;
    Ok(Loaded { net, extra })
}

/// A training checkpoint folder: the config from `state.json`, the weights from
/// `model.safetensors`, and `stats.safetensors`'s `mean` and `std`, where there is one, as
/// `stats.mean` and `stats.std`.
pub fn checkpoint<N: Network>(dir: &Path) -> Result<Loaded<N>, ModelError> {
    /// The part of a training run's `state.json` that says what network it trains.
    #[derive(serde::Deserialize)]
    struct Trained<C> {
        config: C,
    }
    let path = dir.join("state.json");
    let file = |message: String| ModelError::File { file: path.display().to_string(), message };
    let text = std::fs::read_to_string(&path).map_err(|e| file(e.to_string()))?;
    let state: Trained<N::Config> = serde_json::from_str(&text).map_err(|e| file(e.to_string()))?;
    let device = Device::Cpu;
    let mut varmap = VarMap::new();
    let net = N::build(state.config, VarBuilder::from_varmap(&varmap, DType::F32, &device))?;
    varmap.load(dir.join("model.safetensors"))?;
    let mut extra = HashMap::new();
    let stats = dir.join("stats.safetensors");
    if stats.exists() {
        let mut s = candle_core::safetensors::load(&stats, &device)?;
        for name in ["mean", "std"] {
            if let Some(t) = s.remove(name) {
                extra.insert(format!("stats.{name}"), t);
            }
        }
    }
    Ok(Loaded { net, extra })
}

/// The normalization statistics that came with a network (`stats.mean`, `stats.std`).
pub fn stats(extra: &mut HashMap<String, Tensor>) -> Result<(Vec<f32>, Vec<f32>), ModelError> {
    super::card::take_stats(extra)
}
