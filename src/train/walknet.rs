//! Training WalkNet on the walking cache: random 2K-frame windows of training clips (the first
//! K in, the next K out), L2 on normalized features, Adam; validation on fixed windows of the
//! validation clips; a checkpoint (weights, Adam moments, state) every so many steps.

use crate::data::dataset::Dataset;
use crate::motion::features::FEATURES;
use crate::nets::adam::Adam;
use crate::nets::walknet::{WalkNet, WalkNetConfig};
use candle_core::{DType, Device, Result, Tensor};
use candle_nn::{VarBuilder, VarMap};
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};

#[derive(Clone, Debug)]
pub struct Options {
    pub config: WalkNetConfig,
    pub steps: u64,
    pub batch: usize,
    pub lr: f64,
    pub dir: PathBuf,
    pub checkpoint_every: u64,
    pub validate_every: u64,
    pub seed: u64,
}

#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct State {
    pub step: u64,
    pub config: WalkNetConfig,
    pub lr: f64,
    pub batch: usize,
    pub train_loss: f32,
    pub val_loss: Option<f32>,
    pub best_val_loss: Option<f32>,
}

pub struct Trainer {
    pub net: WalkNet,
    pub varmap: VarMap,
    pub adam: Adam,
    pub state: State,
    rng: u64,
    device: Device,
}

fn next(rng: &mut u64) -> u64 {
    *rng ^= *rng << 13;
    *rng ^= *rng >> 7;
    *rng ^= *rng << 17;
    *rng
}

impl Trainer {
    /// A fresh model, or the checkpoint in `opts.dir` if one is there with the same config.
    pub fn new(opts: &Options) -> Result<Trainer> {
        let device = Device::Cpu;
        let mut varmap = VarMap::new();
        let net = WalkNet::new(opts.config, VarBuilder::from_varmap(&varmap, DType::F32, &device))?;
        let vars: Vec<_> = varmap.data().lock().unwrap().iter().map(|(k, v)| (k.clone(), v.clone())).collect();
        let mut adam = Adam::new(vars, opts.lr)?;
        let mut state = State { step: 0, config: opts.config, lr: opts.lr, batch: opts.batch, train_loss: f32::NAN, val_loss: None, best_val_loss: None };
        let state_path = opts.dir.join("state.json");
        if let Ok(text) = std::fs::read_to_string(&state_path) {
            let saved: State = serde_json::from_str(&text).map_err(|e| candle_core::Error::Msg(format!("{}: {e}", state_path.display())))?;
            if saved.config != opts.config {
                return Err(candle_core::Error::Msg(format!("{} holds a run with another config ({:?}); use another --out", opts.dir.display(), saved.config)));
            }
            varmap.load(opts.dir.join("model.safetensors"))?;
            let moments = candle_core::safetensors::load(opts.dir.join("adam.safetensors"), &device)?;
            adam.load_state(&moments, saved.step);
            state = State { lr: opts.lr, batch: opts.batch, ..saved };
        }
        adam.lr = opts.lr;
        Ok(Trainer { net, varmap, adam, rng: opts.seed.max(1) ^ (state.step.wrapping_mul(0x9E37_79B9_7F4A_7C15)).max(1), state, device })
    }

    fn window(&self, ds: &Dataset, clip: usize, start: usize, out: &mut Vec<f32>) {
        let frames = ds.clip(clip);
        for f in &frames[start..start + 2 * self.state.config.frames] {
            for k in 0..FEATURES {
                out.push((f[k] - ds.mean[k]) / ds.std[k]);
            }
        }
    }

    /// A batch of random training windows: (input, target), each `[batch, K, 219]`.
    pub fn batch(&mut self, ds: &Dataset, batch: usize) -> Result<(Tensor, Tensor)> {
        let k = self.state.config.frames;
        let train: Vec<usize> = (0..ds.clips()).filter(|&c| !ds.validation[c] && ds.clip(c).len() > 2 * k).collect();
        let total: usize = train.iter().map(|&c| ds.clip(c).len() - 2 * k).sum();
        let mut data = Vec::with_capacity(batch * 2 * k * FEATURES);
        for _ in 0..batch {
            // Uniform over all windows: pick a window index, find its clip.
            let mut w = (next(&mut self.rng) % total.max(1) as u64) as usize;
            for &c in &train {
                let n = ds.clip(c).len() - 2 * k;
                if w < n {
                    self.window(ds, c, w, &mut data);
                    break;
                }
                w -= n;
            }
        }
        let t = Tensor::from_vec(data, (batch, 2 * k, FEATURES), &self.device)?;
        Ok((t.narrow(1, 0, k)?, t.narrow(1, k, k)?))
    }

    pub fn loss(&self, input: &Tensor, target: &Tensor) -> Result<Tensor> {
        (self.net.forward(input)? - target)?.sqr()?.mean_all()
    }

    /// One step; returns the loss and how many variables received a gradient.
    pub fn step(&mut self, ds: &Dataset) -> Result<(f32, usize)> {
        let (x, y) = self.batch(ds, self.state.batch)?;
        let loss = self.loss(&x, &y)?;
        let touched = self.adam.backward_step(&loss)?;
        self.state.step = self.adam.step;
        let l = loss.to_scalar::<f32>()?;
        self.state.train_loss = l;
        Ok((l, touched))
    }

    /// Mean loss over fixed windows of the validation clips (one every K frames).
    pub fn validate(&mut self, ds: &Dataset) -> Result<f32> {
        let k = self.state.config.frames;
        let mut windows = Vec::new();
        for c in (0..ds.clips()).filter(|&c| ds.validation[c]) {
            let n = ds.clip(c).len();
            let mut s = 0;
            while s + 2 * k <= n {
                windows.push((c, s));
                s += k;
            }
        }
        if windows.is_empty() {
            return Ok(f32::NAN);
        }
        let mut sum = 0.0;
        for chunk in windows.chunks(64) {
            let mut data = Vec::new();
            for &(c, s) in chunk {
                self.window(ds, c, s, &mut data);
            }
            let t = Tensor::from_vec(data, (chunk.len(), 2 * k, FEATURES), &self.device)?;
            let l = self.loss(&t.narrow(1, 0, k)?, &t.narrow(1, k, k)?)?.to_scalar::<f32>()?;
            sum += l * chunk.len() as f32;
        }
        let v = sum / windows.len() as f32;
        self.state.val_loss = Some(v);
        if self.state.best_val_loss.is_none_or(|b| v < b) {
            self.state.best_val_loss = Some(v);
        }
        Ok(v)
    }

    /// Weights, normalization statistics, Adam moments and state, each written to a temporary
    /// file and renamed.
    pub fn checkpoint(&self, dir: &Path, ds: &Dataset) -> Result<()> {
        std::fs::create_dir_all(dir)?;
        let stats = std::collections::HashMap::from([
            ("mean".to_string(), Tensor::from_slice(&ds.mean, FEATURES, &self.device)?),
            ("std".to_string(), Tensor::from_slice(&ds.std, FEATURES, &self.device)?),
        ]);
        let tmp = dir.join("stats.safetensors.tmp");
        candle_core::safetensors::save(&stats, &tmp)?;
        std::fs::rename(&tmp, dir.join("stats.safetensors"))?;
        let tmp = dir.join("model.safetensors.tmp");
        self.varmap.save(&tmp)?;
        std::fs::rename(&tmp, dir.join("model.safetensors"))?;
        let tmp = dir.join("adam.safetensors.tmp");
        candle_core::safetensors::save(&self.adam.state(), &tmp)?;
        std::fs::rename(&tmp, dir.join("adam.safetensors"))?;
        let tmp = dir.join("state.json.tmp");
        std::fs::write(&tmp, serde_json::to_string_pretty(&self.state).unwrap_or_default())?;
        std::fs::rename(&tmp, dir.join("state.json"))?;
        Ok(())
    }
}
