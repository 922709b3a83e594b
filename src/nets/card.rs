//! What a shipped network is, and the file it ships in.
//!
//! Every shipped network is a safetensors file (its weights plus whatever it needs beside
//! them, such as normalization statistics) described by a RON card: its config, how it was
//! trained, on what data under which licence, and what it measures. Both are embedded in the
//! binary, so the card travels with the weights it describes.

use super::error::ModelError;
use candle_core::{Device, Result, Tensor};
use std::collections::{BTreeMap, HashMap};
use std::path::Path;

#[derive(Clone, Debug, serde::Serialize, serde::Deserialize)]
pub struct Card<C> {
    pub name: String,
    pub config: C,
    /// Steps, batch, learning rate, losses, the command that trained it.
    pub training: BTreeMap<String, String>,
    pub data: String,
    pub licence: String,
    /// What it measures, and the command each number comes from.
    pub metrics: BTreeMap<String, String>,
}

impl<C: serde::de::DeserializeOwned> Card<C> {
    /// A card's text; `file` names it in the error.
    pub fn parse(file: &str, text: &str) -> std::result::Result<Card<C>, ModelError> {
        ron::from_str(text)
            .map_err(|e| ModelError::File { file: file.to_string(), message: e.to_string() })
    }
}

impl<C: serde::Serialize> Card<C> {
    /// The card's text, headed by a comment saying what wrote it.
    pub fn to_text(&self, header: &str) -> String {
        let text = ron::ser::to_string_pretty(self, ron::ser::PrettyConfig::default())
            .expect("a card serializes");
        format!("// {header}\n{text}\n")
    }
}

/// Tensors as the bytes of a safetensors file.
pub fn to_bytes(tensors: &HashMap<String, Tensor>) -> Result<Vec<u8>> {
    let tmp = std::env::temp_dir().join(format!(
        "choreo-ship-{}-{:?}.safetensors",
        std::process::id(),
        std::thread::current().id()
    ));
    candle_core::safetensors::save(tensors, &tmp)?;
    let bytes = std::fs::read(&tmp);
    let _ = std::fs::remove_file(&tmp);
    Ok(bytes?)
}

/// A training checkpoint folder's network and normalization statistics in the shipped form:
/// the network's tensors plus `stats.mean` and `stats.std`.
pub fn checkpoint_with_stats(dir: &Path) -> Result<Vec<u8>> {
    let device = Device::Cpu;
    let mut tensors = candle_core::safetensors::load(dir.join("model.safetensors"), &device)?;
    let stats = candle_core::safetensors::load(dir.join("stats.safetensors"), &device)?;
    tensors.insert("stats.mean".into(), stats["mean"].clone());
    tensors.insert("stats.std".into(), stats["std"].clone());
    to_bytes(&tensors)
}

/// A training checkpoint folder's normalization statistics (`stats.safetensors`): mean, std.
pub fn checkpoint_stats(dir: &Path) -> Result<(Vec<f32>, Vec<f32>)> {
    let stats = candle_core::safetensors::load(dir.join("stats.safetensors"), &Device::Cpu)?;
    Ok((stats["mean"].to_vec1()?, stats["std"].to_vec1()?))
}

/// Takes the statistics out of shipped tensors, leaving the network's.
pub fn take_stats(
    tensors: &mut HashMap<String, Tensor>,
) -> std::result::Result<(Vec<f32>, Vec<f32>), ModelError> {
    let mut take = |name: &str| {
        tensors
            .remove(name)
            .ok_or_else(|| ModelError::Missing(name.to_string()))
            .and_then(|t| t.to_vec1::<f32>().map_err(ModelError::from))
    };
    Ok((take("stats.mean")?, take("stats.std")?))
}
