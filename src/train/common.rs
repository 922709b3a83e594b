//! What every training loop here shares: a small deterministic random source (so a resumed
//! run draws what a straight run would have drawn from the same step), and checkpoints
//! written file by file through temporary names, so a run killed mid-write leaves the last
//! good checkpoint.

use crate::nets::adam::Adam;
use candle_core::{Device, Result, Tensor};
use candle_nn::VarMap;
use std::path::Path;

pub use crate::nets::seeded::Rng;

fn replace(dir: &Path, name: &str, write: impl FnOnce(&Path) -> Result<()>) -> Result<()> {
    crate::files::replace_with(&dir.join(name), write)
}

/// Weights (`model.safetensors`), Adam moments (`adam.safetensors`), normalization statistics
/// if any (`stats.safetensors`: `mean`, `std`) and the run's state (`state.json`), in that
/// order: the state, which says which step the files are of, comes last.
pub fn save_checkpoint(
    dir: &Path,
    varmap: &VarMap,
    adam: &Adam,
    stats: Option<(&[f32], &[f32])>,
    state: &impl serde::Serialize,
) -> Result<()> {
    std::fs::create_dir_all(dir)?;
    if let Some((mean, std)) = stats {
        let d = Device::Cpu;
        let t = std::collections::HashMap::from([
            ("mean".to_string(), Tensor::from_slice(mean, mean.len(), &d)?),
            ("std".to_string(), Tensor::from_slice(std, std.len(), &d)?),
        ]);
        replace(dir, "stats.safetensors", |p| candle_core::safetensors::save(&t, p))?;
    }
    replace(dir, "model.safetensors", |p| varmap.save(p))?;
    replace(dir, "adam.safetensors", |p| candle_core::safetensors::save(&adam.state(), p))?;
    let text =
        serde_json::to_string_pretty(state).map_err(|e| candle_core::Error::Msg(e.to_string()))?;
    replace(dir, "state.json", |p| Ok(std::fs::write(p, text)?))
}

/// Adam over every variable of a model.
pub fn adam_for(varmap: &VarMap, lr: f64) -> Result<Adam> {
    let vars: Vec<_> = varmap
        .data()
        .lock()
        .map_err(|_| candle_core::Error::Msg("the variables' lock is poisoned".into()))?
        .iter()
        .map(|(k, v)| (k.clone(), v.clone()))
        .collect();
    Adam::new(vars, lr)
}

/// The state of the run checkpointed in `dir`, if there is one.
pub fn saved_state<S: serde::de::DeserializeOwned>(dir: &Path) -> Result<Option<S>> {
    let path = dir.join("state.json");
    match std::fs::read_to_string(&path) {
        Ok(text) => serde_json::from_str(&text)
            .map(Some)
            .map_err(|e| candle_core::Error::Msg(format!("{}: {e}", path.display()))),
        Err(_) => Ok(None),
    }
}

/// Weights and Adam moments of the checkpoint in `dir`, at `step`.
pub fn load_weights(dir: &Path, varmap: &mut VarMap, adam: &mut Adam, step: u64) -> Result<()> {
    varmap.load(dir.join("model.safetensors"))?;
    adam.load_state(
        &candle_core::safetensors::load(dir.join("adam.safetensors"), &Device::Cpu)?,
        step,
    );
    Ok(())
}
