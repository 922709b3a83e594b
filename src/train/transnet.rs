//! Training TransNet on the transitions cache: random M-frame windows of every clip,
//! canonicalized to their last frame (the anchor at the origin facing +Z), with the frames
//! before the anchor masked; L2 on the masked frames' normalized features, weighted toward
//! the root as WalkNet's; Adam; checkpoints resumed from.
//!
//! **Curriculum.** The mask starts as the few frames just before the anchor and grows, one
//! frame every `curriculum / infilled` steps, until at step `curriculum` it covers every frame
//! between the seed and the anchor. The frames between the seed and the mask are given while it
//! grows. Validation always masks all of them, and is compared with linear interpolation
//! between the last seed frame and the anchor on the same frames.
//!
//! **Smoothness.** Each frame's L2 alone leaves the frames' errors independent, which shows
//! as jitter: at step 3,250 of the first run the infilled pelvis jumped 1–30 cm from frame to
//! frame. A second term, weighted `velocity_weight`, is the same weighted L2 on the frame-to-
//! frame differences of the masked frames' errors (the given frames around them counting as
//! exact), so that the motion's velocity is learned as well as its poses.
//!
//! **Sitting is scarce** (six CMU clips, ≈27 s of 94 min), so windows are drawn with the sit
//! clips weighted 20×, every other clip that is not walking 3×, walking 1×.

use super::common::{Rng, save_checkpoint};
use super::feet::FootLoss;
use crate::data::dataset::{Dataset, is_sitting};
use crate::motion::Motion;
use crate::motion::canonical::Canonical;
use crate::motion::features::{FEATURES, decode, decode_frame, encode};
use crate::nets::adam::Adam;
use crate::nets::transnet::{TransNet, TransNetConfig};
use candle_core::{Device, Result, Tensor};
use candle_nn::VarMap;
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};

/// Frames masked at step 0.
const FIRST_MASK: usize = 4;

#[derive(Clone, Debug)]
pub struct Options {
    pub config: TransNetConfig,
    pub steps: u64,
    pub batch: usize,
    pub lr: f64,
    pub dir: PathBuf,
    pub checkpoint_every: u64,
    pub seed: u64,
    /// Steps until the mask covers every infilled frame.
    pub curriculum: u64,
    pub input_noise: f32,
    /// Weight of the velocity term (module doc); 0: per-frame L2 only.
    pub velocity_weight: f32,
    /// Weights of the foot terms on the infilled frames (see [`super::feet`]); 0 and 0: none.
    pub foot_weight: f32,
    pub contact_weight: f32,
}

#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct State {
    pub step: u64,
    pub config: TransNetConfig,
    pub lr: f64,
    pub batch: usize,
    pub curriculum: u64,
    /// Runs from before the velocity term have none.
    #[serde(default)]
    pub velocity_weight: f32,
    #[serde(default)]
    pub foot_weight: f32,
    #[serde(default)]
    pub contact_weight: f32,
    /// The per-frame L2 on the masked frames (without the velocity term, so that it stays
    /// comparable across runs).
    pub train_loss: f32,
    pub validation: Option<Validation>,
}

#[derive(Clone, Copy, Debug, Serialize, Deserialize, PartialEq)]
pub struct Validation {
    /// Weighted L2 on the infilled frames of the held-out windows, everything masked.
    pub loss: f32,
    /// The same loss for linear interpolation between the last seed frame and the anchor.
    pub interpolation_loss: f32,
    /// How far the data's planted foot joints slide in the infilling: the root mean square
    /// of their step per frame, cm (see [`super::feet`]).
    #[serde(default)]
    pub planted_slide_cm: Option<f32>,
}

pub struct Trainer {
    pub net: TransNet,
    pub varmap: VarMap,
    pub adam: Adam,
    pub state: State,
    pub mean: Vec<f32>,
    pub std: Vec<f32>,
    rng: Rng,
    device: Device,
    weights: Tensor,
    input_noise: f32,
    /// Training windows as (clip, cumulative weight), for weighted sampling.
    windows: Vec<(usize, f64)>,
    /// Built once the normalization is known.
    feet: Option<FootLoss>,
}

fn clip_weight(name: &str) -> f64 {
    if is_sitting(name) {
        20.0
    } else if name.contains("_walk") {
        1.0
    } else {
        3.0
    }
}

impl Trainer {
    pub fn new(opts: &Options, ds: &Dataset) -> Result<Trainer> {
        let device = Device::Cpu;
        let mut varmap = VarMap::new();
        let net = TransNet::new(
            opts.config,
            crate::nets::seeded::var_builder(&varmap, opts.seed, &device),
        )?;
        let mut adam = super::common::adam_for(&varmap, opts.lr)?;
        let mut state = State {
            step: 0,
            config: opts.config,
            lr: opts.lr,
            batch: opts.batch,
            curriculum: opts.curriculum,
            velocity_weight: opts.velocity_weight,
            foot_weight: opts.foot_weight,
            contact_weight: opts.contact_weight,
            train_loss: f32::NAN,
            validation: None,
        };
        let mut stats = None;
        if let Some(saved) = super::common::saved_state::<State>(&opts.dir)? {
            if saved.config != opts.config {
                return Err(candle_core::Error::Msg(format!(
                    "{} holds a run with another config ({:?}); use another --out",
                    opts.dir.display(),
                    saved.config
                )));
            }
            super::common::load_weights(&opts.dir, &mut varmap, &mut adam, saved.step)?;
            stats =
                Some(candle_core::safetensors::load(opts.dir.join("stats.safetensors"), &device)?);
            state = State {
                lr: opts.lr,
                batch: opts.batch,
                curriculum: opts.curriculum,
                velocity_weight: opts.velocity_weight,
                foot_weight: opts.foot_weight,
                contact_weight: opts.contact_weight,
                ..saved
            };
        }
        adam.lr = opts.lr;
        let m = opts.config.frames;
        let mut windows = Vec::new();
        let mut total = 0.0;
        for c in (0..ds.clips()).filter(|&c| !ds.validation[c] && ds.clip(c).len() >= m) {
            total += clip_weight(ds.names.get(c).map(String::as_str).unwrap_or(""))
                * (ds.clip(c).len() - m + 1) as f64;
            windows.push((c, total));
        }
        let mut t = Trainer {
            net,
            varmap,
            adam,
            rng: Rng::at_step(opts.seed, state.step),
            state,
            mean: vec![0.0; FEATURES],
            std: vec![1.0; FEATURES],
            device: device.clone(),
            weights: super::walknet::loss_weights(1, &device)?,
            input_noise: opts.input_noise,
            windows,
            feet: None,
        };
        match stats {
            Some(s) => {
                t.mean = s["mean"].to_vec1()?;
                t.std = s["std"].to_vec1()?;
            }
            None => t.measure_statistics(ds),
        }
        t.feet = Some(FootLoss::new(&t.mean, &t.std, m, &device)?);
        Ok(t)
    }

    /// A random training window: its clip and first frame.
    fn draw(&mut self, ds: &Dataset) -> Option<(usize, usize)> {
        let total = self.windows.last()?.1;
        let x = self.rng.unit() * total;
        let i = self.windows.partition_point(|w| w.1 < x).min(self.windows.len() - 1);
        let c = self.windows[i].0;
        let n = ds.clip(c).len() - self.state.config.frames + 1;
        Some((c, self.rng.below(n)))
    }

    fn measure_statistics(&mut self, ds: &Dataset) {
        let saved = self.rng;
        let mut frames = Vec::new();
        for _ in 0..1000 {
            let Some((c, s)) = self.draw(ds) else { break };
            frames.extend(self.canonical_window(ds, c, s));
        }
        if !frames.is_empty() {
            (self.mean, self.std) = crate::data::dataset::mean_and_std(&frames);
        }
        self.rng = saved;
    }

    fn canonical_window(&self, ds: &Dataset, clip: usize, start: usize) -> Vec<[f32; FEATURES]> {
        let m = self.state.config.frames;
        let frames = &ds.clip(clip)[start..start + m];
        let motion = decode(frames, 30.0);
        let (root, rot) = decode_frame(&frames[m - 1]);
        let anchor = Motion { fps: 30.0, root: vec![root], rotations: vec![rot] };
        encode(&Canonical::of_frame(&anchor, 0).apply(&motion))
    }

    fn push_normalized(&self, frames: &[[f32; FEATURES]], out: &mut Vec<f32>) {
        for f in frames {
            out.extend((0..FEATURES).map(|k| (f[k] - self.mean[k]) / self.std[k]));
        }
    }

    /// How many frames before the anchor are masked at a step.
    pub fn masked_at(&self, step: u64) -> usize {
        let full = self.state.config.infilled().len();
        if self.state.curriculum == 0 {
            return full;
        }
        let grown = FIRST_MASK as u64 + (full as u64 * step) / self.state.curriculum;
        (grown as usize).min(full)
    }

    /// `[1, M, 1]`: 1 on the `n` frames just before the anchor.
    fn mask(&self, n: usize) -> Result<Tensor> {
        let m = self.state.config.frames;
        let v: Vec<f32> =
            (0..m).map(|i| if i + 1 < m && i + 1 + n >= m { 1.0 } else { 0.0 }).collect();
        Tensor::from_vec(v, (1, m, 1), &self.device)
    }

    /// Weighted L2 on the masked frames.
    fn masked_loss(&self, prediction: &Tensor, target: &Tensor, mask: &Tensor) -> Result<Tensor> {
        let per =
            (prediction - target)?.sqr()?.broadcast_mul(&self.weights)?.broadcast_mul(mask)?;
        let count = (mask.sum_all()?.to_scalar::<f32>()? as f64
            * prediction.dim(0)? as f64
            * FEATURES as f64)
            .max(1.0);
        per.sum_all()? / count
    }

    /// Weighted L2 on the frame-to-frame differences of the masked frames' errors.
    fn velocity_loss(&self, prediction: &Tensor, target: &Tensor, mask: &Tensor) -> Result<Tensor> {
        let m = self.state.config.frames;
        let error = (prediction - target)?.broadcast_mul(mask)?;
        let step = (error.narrow(1, 1, m - 1)? - error.narrow(1, 0, m - 1)?)?;
        let per = step.sqr()?.broadcast_mul(&self.weights)?;
        // Each masked run of n frames has n + 1 differences.
        let count = ((mask.sum_all()?.to_scalar::<f32>()? + 1.0) as f64
            * prediction.dim(0)? as f64
            * FEATURES as f64)
            .max(1.0);
        per.sum_all()? / count
    }

    pub fn step(&mut self, ds: &Dataset) -> Result<(f32, usize)> {
        let (m, b) = (self.state.config.frames, self.state.batch);
        let mut data = Vec::with_capacity(b * m * FEATURES);
        for _ in 0..b {
            let (c, s) = self.draw(ds).ok_or_else(|| {
                candle_core::Error::Msg(format!("no training clip has {m} frames"))
            })?;
            let w = self.canonical_window(ds, c, s);
            self.push_normalized(&w, &mut data);
        }
        let target = Tensor::from_vec(data, (b, m, FEATURES), &self.device)?;
        let mut input = target.clone();
        if self.input_noise > 0.0 {
            let noise: Vec<f32> =
                (0..b * m * FEATURES).map(|_| self.rng.normal() * self.input_noise).collect();
            input = (input + Tensor::from_vec(noise, (b, m, FEATURES), &self.device)?)?;
        }
        let mask = self.mask(self.masked_at(self.state.step))?;
        let prediction = self.net.forward(&input, &mask.repeat((b, 1, 1))?)?;
        let poses = self.masked_loss(&prediction, &target, &mask)?;
        let mut loss = if self.state.velocity_weight > 0.0 {
            (&poses
                + (self.velocity_loss(&prediction, &target, &mask)?
                    * self.state.velocity_weight as f64)?)?
        } else {
            poses.clone()
        };
        let (fw, cw) = (self.state.foot_weight, self.state.contact_weight);
        if fw > 0.0 || cw > 0.0 {
            let t = self.foot_loss().masked_terms(&prediction, &target, &mask)?;
            loss = ((loss + (t.position * fw as f64)?)? + (t.contact * cw as f64)?)?;
        }
        let touched = self.adam.backward_step(&loss)?;
        self.state.step = self.adam.step;
        let l = poses.to_scalar::<f32>()?;
        self.state.train_loss = l;
        Ok((l, touched))
    }

    /// Held-out windows (one every M frames of each validation clip), everything between the
    /// seed and the anchor masked: the network's loss and linear interpolation's.
    pub fn validate(&mut self, ds: &Dataset) -> Result<Validation> {
        let c = self.state.config;
        let m = c.frames;
        let mut windows = Vec::new();
        for clip in (0..ds.clips()).filter(|&k| ds.validation[k]) {
            let mut s = 0;
            while s + m <= ds.clip(clip).len() {
                windows.push((clip, s));
                s += m;
            }
        }
        let full = c.infilled().len();
        let mask = self.mask(full)?;
        let (mut net, mut lin, mut n) = (0.0, 0.0, 0usize);
        let mut slide = 0.0f64;
        for chunk in windows.chunks(32) {
            let mut data = Vec::new();
            for &(k, s) in chunk {
                let w = self.canonical_window(ds, k, s);
                self.push_normalized(&w, &mut data);
            }
            let b = chunk.len();
            let target = Tensor::from_vec(data, (b, m, FEATURES), &self.device)?;
            let pred = self.net.forward(&target, &mask.repeat((b, 1, 1))?)?;
            net += self.masked_loss(&pred, &target, &mask)?.to_scalar::<f32>()? * b as f32;
            slide +=
                self.foot_loss().masked_terms(&pred, &target, &mask)?.contact.to_scalar::<f32>()?
                    as f64
                    * b as f64;
            // Linear interpolation from the last seed frame to the anchor.
            let first = target.narrow(1, c.seed - 1, 1)?;
            let last = target.narrow(1, m - 1, 1)?;
            let t: Vec<f32> = (0..m)
                .map(|i| ((i as f32 - (c.seed - 1) as f32) / (m - c.seed) as f32).clamp(0.0, 1.0))
                .collect();
            let t = Tensor::from_vec(t, (1, m, 1), &self.device)?;
            let interp = (first.broadcast_mul(&(1.0 - &t)?)? + last.broadcast_mul(&t)?)?;
            lin += self.masked_loss(&interp, &target, &mask)?.to_scalar::<f32>()? * b as f32;
            n += b;
        }
        let n = n.max(1) as f32;
        let v = Validation {
            loss: net / n,
            interpolation_loss: lin / n,
            planted_slide_cm: Some(((slide / n as f64).sqrt() * 100.0) as f32),
        };
        self.state.validation = Some(v);
        Ok(v)
    }

    fn foot_loss(&self) -> &FootLoss {
        self.feet.as_ref().expect("Trainer::new builds the foot loss")
    }

    pub fn checkpoint(&self, dir: &Path) -> Result<()> {
        save_checkpoint(dir, &self.varmap, &self.adam, Some((&self.mean, &self.std)), &self.state)
    }
}
