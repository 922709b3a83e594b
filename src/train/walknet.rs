//! Training WalkNet on the walking cache: random 2K-frame windows of training clips (the first
//! K in, the next K out), L2 on normalized features, Adam; validation on fixed windows of the
//! validation clips; a checkpoint (weights, Adam moments, state) every so many steps.
//!
//! Each window is canonicalized to a *goal frame* a little after its input half (paper eq. 1
//! uses the clip's last frame). At run time the goal is the next path point, 0.5–1.5 m ahead
//! when it takes over; canonicalizing only to the clip's end would show the network goals no
//! closer than the K output frames (≈ 1.3 m), and never the goals the engine actually gives it.
//! The input half also gets a little Gaussian noise, so that the network learns to pull its
//! own slightly-off frames back onto the data rather than compound them.

use super::feet::FootLoss;
use crate::data::dataset::Dataset;
use crate::motion::Motion;
use crate::motion::canonical::Canonical;
use crate::motion::features::{FEATURES, decode, decode_frame, encode, encode_frame};
use crate::nets::adam::Adam;
use crate::nets::walknet::{WalkNet, WalkNetConfig};
use candle_core::{Device, Result, Tensor};
use candle_nn::VarMap;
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
    /// Standard deviation of the noise added to the (normalized) input frames.
    pub input_noise: f32,
    /// Most frames of the network's own output fed back before the loss (0: teacher forcing
    /// only); see [`Trainer::step`].
    pub rollout: usize,
    /// Weights of the foot terms (see [`super::feet`]): the foot joints' positions and the
    /// planted feet's slide, both in m², added to the feature loss. 0 and 0: the paper's loss.
    pub foot_weight: f32,
    pub contact_weight: f32,
    /// Largest global gradient norm of a step (`None`: no clipping; see [`Adam::max_grad_norm`]).
    pub clip_grad_norm: Option<f64>,
}

/// Frames after the last input frame that a training goal may lie: 10–60, i.e. ≈ 0.4–2.6 m
/// ahead at walking speed.
const GOAL_AHEAD: (usize, usize) = (10, 60);

#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct State {
    pub step: u64,
    pub config: WalkNetConfig,
    pub lr: f64,
    pub batch: usize,
    pub train_loss: f32,
    pub val_loss: Option<f32>,
    pub best_val_loss: Option<f32>,
    /// How windows are canonicalized: "clip-end" (paper) or "goal-ahead" (see the module doc).
    #[serde(default = "clip_end")]
    pub goals: String,
    /// The loss: "uniform" L2 (paper) or "weighted" (see [`loss_weights`]).
    #[serde(default = "uniform")]
    pub loss: String,
    /// Most frames rolled out before the loss (0: teacher forcing; see [`Trainer::step`]).
    #[serde(default)]
    pub rollout: usize,
    /// The last validation loss after [`VALIDATION_ROLLOUT`] frames of the network's own.
    #[serde(default)]
    pub val_rollout_loss: Option<f32>,
    /// Weights of the foot terms this run trains with (see [`Options::foot_weight`]).
    #[serde(default)]
    pub foot_weight: f32,
    #[serde(default)]
    pub contact_weight: f32,
    /// The last validation slide of the data's planted foot joints, as predicted: the root
    /// mean square of their step from the frame before, cm (see [`super::feet`]).
    #[serde(default)]
    pub val_planted_slide_cm: Option<f32>,
}

/// Frames the network generates itself in [`Trainer::validate_rollout`].
pub const VALIDATION_ROLLOUT: usize = 10;

fn uniform() -> String {
    "uniform".into()
}

fn clip_end() -> String {
    "clip-end".into()
}

/// Training windows: the network's input, the frame its first prediction follows on screen
/// (`[b, 1, 219]`), and the data's next K frames.
struct Batch {
    input: Tensor,
    reference: Tensor,
    target: Tensor,
}

pub struct Trainer {
    pub net: WalkNet,
    pub varmap: VarMap,
    pub adam: Adam,
    pub state: State,
    rng: u64,
    device: Device,
    input_noise: f32,
    weights: Tensor,
    /// Built once the normalization is known; also measures validation's planted slide.
    feet: Option<FootLoss>,
    /// Normalization of the features, measured on goal-canonicalized training windows when a
    /// run starts (the cache's own statistics are of clips canonicalized to their end, whose
    /// root positions span the whole clip), then kept in the checkpoint.
    pub mean: Vec<f32>,
    pub std: Vec<f32>,
}

fn next(rng: &mut u64) -> u64 {
    *rng ^= *rng << 13;
    *rng ^= *rng >> 7;
    *rng ^= *rng << 17;
    *rng
}

/// Weights of the L2 loss per output frame and feature, `[K, 219]`, with mean 1.
///
/// Plain L2 over the 219 normalized features makes the root translation 3 features of 219:
/// an error of a third of a standard deviation in where the body is costs almost nothing,
/// and at run time it is centimetres of the whole body shaking from frame to frame. So the
/// root translation weighs 20× (height 10×), the root orientation 5×, the legs 2×. Frames are
/// weighted towards the near future (1 + 4·e^(−t/6)), because stride-1 generation keeps the
/// first frame of each forecast and blends only the next few.
pub fn loss_weights(frames: usize, device: &Device) -> Result<Tensor> {
    let mut feature = [1.0f32; FEATURES];
    feature[0] = 20.0;
    feature[2] = 20.0;
    feature[1] = 10.0;
    for f in feature.iter_mut().skip(3).take(9) {
        *f = 5.0;
    }
    for j in [1, 2, 4, 5, 7, 8, 10, 11] {
        for f in feature.iter_mut().skip(3 + 9 * j).take(9) {
            *f = 2.0;
        }
    }
    let mut w = Vec::with_capacity(frames * FEATURES);
    for t in 0..frames {
        let frame = 1.0 + 4.0 * (-(t as f32) / 6.0).exp();
        w.extend(feature.iter().map(|f| f * frame));
    }
    let mean = w.iter().sum::<f32>() / w.len() as f32;
    Tensor::from_vec(
        w.into_iter().map(|x| x / mean).collect::<Vec<_>>(),
        (frames, FEATURES),
        device,
    )
}

impl Trainer {
    /// A fresh model, or the checkpoint in `opts.dir` if one is there with the same config.
    pub fn new(opts: &Options, ds: &Dataset) -> Result<Trainer> {
        let device = Device::Cpu;
        let mut varmap = VarMap::new();
        let net = WalkNet::new(
            opts.config,
            crate::nets::seeded::var_builder(&varmap, opts.seed, &device),
        )?;
        let mut adam = super::common::adam_for(&varmap, opts.lr)?;
        let mut state = State {
            step: 0,
            config: opts.config,
            lr: opts.lr,
            batch: opts.batch,
            train_loss: f32::NAN,
            val_loss: None,
            best_val_loss: None,
            goals: "goal-ahead".into(),
            loss: "weighted".into(),
            rollout: opts.rollout,
            val_rollout_loss: None,
            foot_weight: opts.foot_weight,
            contact_weight: opts.contact_weight,
            val_planted_slide_cm: None,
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
                rollout: opts.rollout,
                foot_weight: opts.foot_weight,
                contact_weight: opts.contact_weight,
                ..saved
            };
            if state.goals != "goal-ahead" || state.loss != "weighted" {
                // Validation changes meaning with the goals and the loss; the old best is
                // not comparable.
                state.goals = "goal-ahead".into();
                state.loss = "weighted".into();
                state.best_val_loss = None;
            }
        }
        adam.lr = opts.lr;
        adam.max_grad_norm = opts.clip_grad_norm;
        let rng = opts.seed.max(1) ^ (state.step.wrapping_mul(0x9E37_79B9_7F4A_7C15)).max(1);
        let mut t = Trainer {
            net,
            varmap,
            adam,
            rng,
            state,
            device: device.clone(),
            input_noise: opts.input_noise,
            mean: vec![0.0; FEATURES],
            std: vec![1.0; FEATURES],
            weights: loss_weights(opts.config.frames, &device)?,
            feet: None,
        };
        match stats {
            Some(s) => {
                t.mean = s["mean"].to_vec1()?;
                t.std = s["std"].to_vec1()?;
            }
            None => t.measure_statistics(ds),
        }
        t.feet = Some(FootLoss::new(&t.mean, &t.std, opts.config.frames, &device)?);
        Ok(t)
    }

    /// Mean and standard deviation of every feature over 2,000 random training windows,
    /// sampled as training samples them. The rng is restored afterwards, so a run's batches do
    /// not depend on whether it measured.
    fn measure_statistics(&mut self, ds: &Dataset) {
        let saved = self.rng;
        let k = self.state.config.frames;
        let train: Vec<usize> =
            (0..ds.clips()).filter(|&c| !ds.validation[c] && ds.clip(c).len() > 2 * k).collect();
        if train.is_empty() {
            return;
        }
        let mut frames = Vec::new();
        for _ in 0..2000 {
            let c = train[(next(&mut self.rng) % train.len() as u64) as usize];
            let len = ds.clip(c).len();
            let start = (next(&mut self.rng) % (len - 2 * k) as u64) as usize;
            let goal = self.goal_for(start, len);
            frames.extend(self.canonical_window(ds, c, start, 2 * k, goal));
        }
        (self.mean, self.std) = crate::data::dataset::mean_and_std(&frames);
        self.rng = saved;
    }

    /// The normalized `len` frames from `start`, canonicalized so that frame `goal` of the
    /// clip stands at the origin facing +Z.
    fn window(
        &self,
        ds: &Dataset,
        clip: usize,
        (start, len): (usize, usize),
        goal: usize,
        out: &mut Vec<f32>,
    ) {
        for f in self.canonical_window(ds, clip, start, len, goal) {
            self.normalize_into(&f, out);
        }
    }

    fn normalize_into(&self, f: &[f32; FEATURES], out: &mut Vec<f32>) {
        out.extend((0..FEATURES).map(|k| (f[k] - self.mean[k]) / self.std[k]));
    }

    fn canonical_window(
        &self,
        ds: &Dataset,
        clip: usize,
        start: usize,
        len: usize,
        goal: usize,
    ) -> Vec<[f32; FEATURES]> {
        let frames = ds.clip(clip);
        let motion = decode(&frames[start..start + len], 30.0);
        let (root, rot) = decode_frame(&frames[goal]);
        let at_goal = Motion { fps: 30.0, root: vec![root], rotations: vec![rot] };
        encode(&Canonical::of_frame(&at_goal, 0).apply(&motion))
    }

    /// A goal frame for the window at `start` of a clip of `len` frames: uniform over
    /// [`GOAL_AHEAD`] past the input half, clipped to the clip's last frame.
    fn goal_for(&mut self, start: usize, len: usize) -> usize {
        let input_end = start + self.state.config.frames - 1;
        let ahead = GOAL_AHEAD.0
            + (next(&mut self.rng) % (GOAL_AHEAD.1 - GOAL_AHEAD.0 + 1) as u64) as usize;
        (input_end + ahead).min(len - 1)
    }

    fn gaussian(&mut self) -> f32 {
        // Box–Muller from two uniforms in (0, 1].
        let u = |r: &mut u64| ((next(r) >> 11) as f64 + 1.0) / (1u64 << 53) as f64;
        let (a, b) = (u(&mut self.rng), u(&mut self.rng));
        ((-2.0 * a.ln()).sqrt() * (std::f64::consts::TAU * b).cos()) as f32
    }

    /// A batch of random training windows: (input, target), each `[batch, K, 219]`, the
    /// input after `rollout` frames of the network's own (see [`Trainer::step`]).
    pub fn batch(
        &mut self,
        ds: &Dataset,
        batch: usize,
        rollout: usize,
    ) -> Result<(Tensor, Tensor)> {
        let b = self.batch_with_reference(ds, batch, rollout)?;
        Ok((b.input, b.target))
    }

    fn batch_with_reference(
        &mut self,
        ds: &Dataset,
        batch: usize,
        rollout: usize,
    ) -> Result<Batch> {
        let k = self.state.config.frames;
        let len = 2 * k + rollout;
        let train: Vec<usize> =
            (0..ds.clips()).filter(|&c| !ds.validation[c] && ds.clip(c).len() > len).collect();
        let total: usize = train.iter().map(|&c| ds.clip(c).len() - len).sum();
        let mut data = Vec::with_capacity(batch * len * FEATURES);
        for _ in 0..batch {
            // Uniform over all windows: pick a window index, find its clip.
            let mut w = (next(&mut self.rng) % total.max(1) as u64) as usize;
            for &c in &train {
                let n = ds.clip(c).len() - len;
                if w < n {
                    let goal = self.goal_for(w + rollout, ds.clip(c).len());
                    self.window(ds, c, (w, len), goal, &mut data);
                    break;
                }
                w -= n;
            }
        }
        let t = Tensor::from_vec(data, (batch, len, FEATURES), &self.device)?;
        let clean = t.narrow(1, 0, k)?;
        let mut input = clean.clone();
        if self.input_noise > 0.0 {
            let noise: Vec<f32> =
                (0..batch * k * FEATURES).map(|_| self.gaussian() * self.input_noise).collect();
            input = (input + Tensor::from_vec(noise, (batch, k, FEATURES), &self.device)?)?;
        }
        let input = self.roll_out(&input, rollout)?;
        // The frame the first prediction follows on screen: the network's own after a
        // rollout, else the data's (the noise only asks the network to pull back to it).
        let reference =
            if rollout > 0 { input.narrow(1, k - 1, 1)? } else { clean.narrow(1, k - 1, 1)? };
        Ok(Batch { input, reference, target: t.narrow(1, k + rollout, k)? })
    }

    /// `frames` steps of generation as the engine runs it: the network reads the last K
    /// frames, its first predicted frame is re-orthonormalized (decoded to rotations and
    /// encoded again) and appended. No gradient flows through the generated frames.
    fn roll_out(&self, input: &Tensor, frames: usize) -> Result<Tensor> {
        let k = self.state.config.frames;
        let mut x = input.clone();
        for _ in 0..frames {
            let first =
                self.net.forward(&x)?.detach().narrow(1, 0, 1)?.squeeze(1)?.to_vec2::<f32>()?;
            let mut data = Vec::with_capacity(first.len() * FEATURES);
            for row in &first {
                let f: Vec<f32> =
                    (0..FEATURES).map(|j| row[j] * self.std[j] + self.mean[j]).collect();
                let (root, rot) = decode_frame(&f);
                self.normalize_into(&encode_frame(root, &rot), &mut data);
            }
            let y = Tensor::from_vec(data, (first.len(), 1, FEATURES), &self.device)?;
            x = Tensor::cat(&[x.narrow(1, 1, k - 1)?, y], 1)?;
        }
        Ok(x)
    }

    /// Weighted L2 on normalized features (see [`loss_weights`]).
    pub fn loss(&self, input: &Tensor, target: &Tensor) -> Result<Tensor> {
        self.feature_loss(&self.net.forward(input)?, target)
    }

    fn feature_loss(&self, prediction: &Tensor, target: &Tensor) -> Result<Tensor> {
        (prediction - target)?.sqr()?.broadcast_mul(&self.weights)?.mean_all()
    }

    /// The training loss: the feature loss plus the weighted foot terms (see [`super::feet`]).
    fn total_loss(&self, b: &Batch) -> Result<Tensor> {
        let prediction = self.net.forward(&b.input)?;
        let mut loss = self.feature_loss(&prediction, &b.target)?;
        let (fw, cw) = (self.state.foot_weight, self.state.contact_weight);
        if fw > 0.0 || cw > 0.0 {
            let t = self.foot_loss().terms(&b.reference, &prediction, &b.target)?;
            loss = ((loss + (t.position * fw as f64)?)? + (t.contact * cw as f64)?)?;
        }
        Ok(loss)
    }

    fn foot_loss(&self) -> &FootLoss {
        self.feet.as_ref().expect("Trainer::new builds the foot loss")
    }

    /// One step; returns the loss and how many variables received a gradient.
    ///
    /// With `rollout` R > 0 each batch first lets the network generate r frames itself (r
    /// uniform in 0..=R, one r per batch) and is then judged against the data's frames after
    /// them: teacher forcing alone never shows the network its own slightly-off frames, and
    /// at run time their errors compound over a long walk.
    pub fn step(&mut self, ds: &Dataset) -> Result<(f32, usize)> {
        let r = if self.state.rollout == 0 {
            0
        } else {
            (next(&mut self.rng) % (self.state.rollout as u64 + 1)) as usize
        };
        let b = self.batch_with_reference(ds, self.state.batch, r)?;
        let loss = self.total_loss(&b)?;
        let touched = self.adam.backward_step(&loss)?;
        self.state.step = self.adam.step;
        let l = loss.to_scalar::<f32>()?;
        self.state.train_loss = l;
        Ok((l, touched))
    }

    /// Mean loss over fixed windows of the validation clips (one every K frames, each with its
    /// goal 35 frames past the input half, the middle of [`GOAL_AHEAD`]; no input noise).
    pub fn validate(&mut self, ds: &Dataset) -> Result<f32> {
        let v = self.validation_loss(ds, 0)?;
        self.state.val_loss = Some(v);
        if self.state.best_val_loss.is_none_or(|b| v < b) {
            self.state.best_val_loss = Some(v);
        }
        Ok(v)
    }

    /// The same windows, judged after the network generated [`VALIDATION_ROLLOUT`] frames
    /// itself: how well it carries on from its own output.
    pub fn validate_rollout(&mut self, ds: &Dataset) -> Result<f32> {
        let v = self.validation_loss(ds, VALIDATION_ROLLOUT)?;
        self.state.val_rollout_loss = Some(v);
        Ok(v)
    }

    /// How far the data's planted foot joints slide in the prediction on the validation
    /// windows (teacher forced): the root mean square of their step per frame, cm. Recorded in
    /// the state; the foot terms aim at it.
    pub fn validate_planted_slide(&mut self, ds: &Dataset) -> Result<f32> {
        let k = self.state.config.frames;
        let mut sum = 0.0f64;
        let mut n = 0usize;
        for chunk in self.validation_windows(ds, 0).chunks(64) {
            let mut data = Vec::new();
            for &(c, s, g) in chunk {
                self.window(ds, c, (s, 2 * k), g, &mut data);
            }
            let t = Tensor::from_vec(data, (chunk.len(), 2 * k, FEATURES), &self.device)?;
            let (x, y) = (t.narrow(1, 0, k)?, t.narrow(1, k, k)?);
            let terms = self.foot_loss().terms(&x, &self.net.forward(&x)?, &y)?;
            sum += terms.contact.to_scalar::<f32>()? as f64 * chunk.len() as f64;
            n += chunk.len();
        }
        let v = if n == 0 { f32::NAN } else { ((sum / n as f64).sqrt() * 100.0) as f32 };
        self.state.val_planted_slide_cm = Some(v);
        Ok(v)
    }

    /// Fixed validation windows (clip, start, goal frame): one every K frames of each
    /// validation clip, the goal 35 frames past the input half (the middle of [`GOAL_AHEAD`]).
    fn validation_windows(&self, ds: &Dataset, rollout: usize) -> Vec<(usize, usize, usize)> {
        let k = self.state.config.frames;
        let len = 2 * k + rollout;
        let mut windows = Vec::new();
        for c in (0..ds.clips()).filter(|&c| ds.validation[c]) {
            let n = ds.clip(c).len();
            let mut s = 0;
            while s + len <= n {
                windows.push((
                    c,
                    s,
                    (s + rollout + k - 1 + (GOAL_AHEAD.0 + GOAL_AHEAD.1) / 2).min(n - 1),
                ));
                s += k;
            }
        }
        windows
    }

    fn validation_loss(&self, ds: &Dataset, rollout: usize) -> Result<f32> {
        let k = self.state.config.frames;
        let len = 2 * k + rollout;
        let windows = self.validation_windows(ds, rollout);
        if windows.is_empty() {
            return Ok(f32::NAN);
        }
        let mut sum = 0.0;
        for chunk in windows.chunks(64) {
            let mut data = Vec::new();
            for &(c, s, g) in chunk {
                self.window(ds, c, (s, len), g, &mut data);
            }
            let t = Tensor::from_vec(data, (chunk.len(), len, FEATURES), &self.device)?;
            let x = self.roll_out(&t.narrow(1, 0, k)?, rollout)?;
            let l = self.loss(&x, &t.narrow(1, k + rollout, k)?)?.to_scalar::<f32>()?;
            sum += l * chunk.len() as f32;
        }
        Ok(sum / windows.len() as f32)
    }

    /// Weights, normalization statistics, Adam moments and state (see
    /// [`super::common::save_checkpoint`]).
    pub fn checkpoint(&self, dir: &Path) -> Result<()> {
        super::common::save_checkpoint(
            dir,
            &self.varmap,
            &self.adam,
            Some((&self.mean, &self.std)),
            &self.state,
        )
    }
}
