//! Training the pose prior on the pose cache: a VAE loss of rotation-matrix L2, joint-position
//! L2 through forward kinematics (so that an error at the hip, which moves the whole leg, costs
//! more than one at the wrist) and β·KL, with Adam; validation on the held-out clips'
//! reconstructions from the latent means; a checkpoint every so many steps, resumed from.

use super::common::Rng;
use crate::body::Skeleton;
use crate::data::poses::{POSE_FEATURES, POSE_JOINTS, PoseSet};
use crate::nets::adam::Adam;
use crate::nets::fk::Fk;
use crate::nets::prior::{PosePrior, PriorConfig};
use crate::nets::rotation::matrices_from_6d;
use candle_core::{D, DType, Device, Result, Tensor};
use candle_nn::VarMap;
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};

/// Weight of the joint-position term (metres²) against the rotation term.
pub const POSITION_WEIGHT: f64 = 50.0;
/// Default weight of the KL term. VPoser's 5e-3 (against its own loss scale) left the
/// latent too loose here: 49% of poses decoded from N(0, I) broke the data's joint ranges at
/// step 4,000, and they spread 20 cm per joint against the data's 13 cm.
pub const KL_WEIGHT: f64 = 0.05;

fn default_kl() -> f64 {
    5e-3
}

#[derive(Clone, Debug)]
pub struct Options {
    pub config: PriorConfig,
    pub steps: u64,
    pub batch: usize,
    pub lr: f64,
    pub dir: PathBuf,
    pub checkpoint_every: u64,
    pub seed: u64,
    pub kl_weight: f64,
}

#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct State {
    pub step: u64,
    pub config: PriorConfig,
    pub lr: f64,
    pub batch: usize,
    pub train_loss: f32,
    pub validation: Option<Validation>,
    #[serde(default = "default_kl")]
    pub kl_weight: f64,
}

/// Held-out reconstruction from the latent means.
#[derive(Clone, Copy, Debug, Serialize, Deserialize, PartialEq)]
pub struct Validation {
    pub loss: f32,
    /// Mean joint position error, cm (root fixed at the origin, unrotated).
    pub joint_error_cm: f32,
    /// Mean angle between reconstructed and true local rotations, degrees.
    pub rotation_error_deg: f32,
    /// Mean KL divergence from N(0, I) per pose, nats.
    pub kl: f32,
}

pub struct Trainer {
    pub net: PosePrior,
    pub varmap: VarMap,
    pub adam: Adam,
    pub state: State,
    fk: Fk,
    rng: Rng,
    device: Device,
    train: Vec<usize>,
}

/// The terms of the loss for a batch of poses `[b, 126]`.
pub struct Terms {
    pub rotation: Tensor,
    pub position: Tensor,
    pub kl: Tensor,
    /// `[b, 24, 3]` each: reconstructed and true joint positions.
    pub positions: (Tensor, Tensor),
    /// `[b, 21, 3, 3]` each.
    pub rotations: (Tensor, Tensor),
    kl_weight: f64,
}

impl Terms {
    pub fn loss(&self) -> Result<Tensor> {
        (&self.rotation + (&self.position * POSITION_WEIGHT)?)? + (&self.kl * self.kl_weight)?
    }
}

impl Trainer {
    pub fn new(opts: &Options, set: &PoseSet) -> Result<Trainer> {
        let device = Device::Cpu;
        let mut varmap = VarMap::new();
        let net = PosePrior::new(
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
            validation: None,
            kl_weight: opts.kl_weight,
        };
        if let Some(saved) = super::common::saved_state::<State>(&opts.dir)? {
            if saved.config != opts.config || saved.kl_weight != opts.kl_weight {
                return Err(candle_core::Error::Msg(format!(
                    "{} holds a run with another config ({:?}, KL weight {}); use another --out",
                    opts.dir.display(),
                    saved.config,
                    saved.kl_weight
                )));
            }
            super::common::load_weights(&opts.dir, &mut varmap, &mut adam, saved.step)?;
            state = State { lr: opts.lr, batch: opts.batch, ..saved };
        }
        adam.lr = opts.lr;
        let rng = Rng::at_step(opts.seed, state.step);
        let train = (0..set.len()).filter(|&i| !set.is_validation(i)).collect();
        Ok(Trainer {
            net,
            varmap,
            adam,
            state,
            fk: Fk::new(Skeleton::get(), &device)?,
            rng,
            device,
            train,
        })
    }

    fn gaussians(&mut self, n: usize) -> Vec<f32> {
        (0..n).map(|_| self.rng.normal()).collect()
    }

    /// Loss terms for poses; `sample` draws z from the encoder's Gaussian, otherwise z = μ.
    pub fn terms(&mut self, poses: &Tensor, sample: bool) -> Result<Terms> {
        let b = poses.dim(0)?;
        let (mu, logvar) = self.net.encode(poses)?;
        let z = if sample {
            let eps = Tensor::from_vec(
                self.gaussians(b * self.state.config.latent),
                (b, self.state.config.latent),
                &self.device,
            )?;
            (&mu + (logvar.clone() * 0.5)?.exp()?.mul(&eps)?)?
        } else {
            mu.clone()
        };
        let rec = self.net.decode(&z)?;
        let truth = matrices_from_6d(&poses.reshape((b, POSE_JOINTS, 6))?)?;
        let eye = Tensor::eye(3, DType::F32, &self.device)?.unsqueeze(0)?.repeat((b, 1, 1))?;
        let origin = Tensor::zeros((b, 3), DType::F32, &self.device)?;
        let p_rec = self.fk.positions(&eye, &origin, &rec)?;
        let p_true = self.fk.positions(&eye, &origin, &truth)?;
        let rotation = ((&rec - &truth)?.sqr()?.sum_all()? / b as f64)?;
        let position = ((&p_rec - &p_true)?.sqr()?.sum_all()? / b as f64)?;
        let kl =
            ((((logvar.exp()? + mu.sqr()?)? - &logvar)? - 1.0)?.sum_all()? * (0.5 / b as f64))?;
        Ok(Terms {
            rotation,
            position,
            kl,
            positions: (p_rec, p_true),
            rotations: (rec, truth),
            kl_weight: self.state.kl_weight,
        })
    }

    fn batch(&mut self, set: &PoseSet, n: usize) -> Result<Tensor> {
        let mut data = Vec::with_capacity(n * POSE_FEATURES);
        for _ in 0..n {
            let i = self.train[self.rng.below(self.train.len())];
            data.extend_from_slice(set.pose(i));
        }
        Tensor::from_vec(data, (n, POSE_FEATURES), &self.device)
    }

    /// One step; returns the loss and how many variables received a gradient.
    pub fn step(&mut self, set: &PoseSet) -> Result<(f32, usize)> {
        if self.train.is_empty() {
            return Err(candle_core::Error::Msg("the pose cache has no training poses".into()));
        }
        let x = self.batch(set, self.state.batch)?;
        let loss = self.terms(&x, true)?.loss()?;
        let touched = self.adam.backward_step(&loss)?;
        self.state.step = self.adam.step;
        let l = loss.to_scalar::<f32>()?;
        self.state.train_loss = l;
        Ok((l, touched))
    }

    /// Reconstruction of every held-out pose (at most `limit`, evenly spaced) from its mean.
    pub fn validate(&mut self, set: &PoseSet, limit: usize) -> Result<Validation> {
        let held: Vec<usize> = (0..set.len()).filter(|&i| set.is_validation(i)).collect();
        let step = held.len().div_ceil(limit.max(1)).max(1);
        let held: Vec<usize> = held.into_iter().step_by(step).collect();
        let (mut loss, mut joint, mut angle, mut kl, mut n) = (0.0, 0.0, 0.0, 0.0, 0usize);
        for chunk in held.chunks(512) {
            let data: Vec<f32> = chunk.iter().flat_map(|&i| set.pose(i).to_vec()).collect();
            let x = Tensor::from_vec(data, (chunk.len(), POSE_FEATURES), &self.device)?;
            let t = self.terms(&x, false)?;
            let b = chunk.len() as f32;
            loss += t.loss()?.to_scalar::<f32>()? * b;
            kl += t.kl.to_scalar::<f32>()? * b;
            // Per joint distance, averaged over the 23 joints that move.
            let d = (&t.positions.0 - &t.positions.1)?.sqr()?.sum(D::Minus1)?.sqrt()?;
            joint += d.narrow(1, 1, 23)?.mean_all()?.to_scalar::<f32>()? * b;
            // Angle of R_rec^T R_true: trace = 1 + 2 cos θ.
            let rel = t.rotations.0.transpose(2, 3)?.matmul(&t.rotations.1)?;
            let tr = rel.flatten_from(2)?;
            let tr = ((tr.narrow(2, 0, 1)? + tr.narrow(2, 4, 1)?)? + tr.narrow(2, 8, 1)?)?;
            let cos = ((tr - 1.0)? * 0.5)?.clamp(-1.0, 1.0)?;
            let cos: Vec<f32> = cos.flatten_all()?.to_vec1()?;
            angle += cos.iter().map(|c| c.acos().to_degrees()).sum::<f32>() / POSE_JOINTS as f32;
            n += chunk.len();
        }
        let n = n.max(1) as f32;
        let v = Validation {
            loss: loss / n,
            joint_error_cm: 100.0 * joint / n,
            rotation_error_deg: angle / n,
            kl: kl / n,
        };
        self.state.validation = Some(v);
        Ok(v)
    }

    /// Weights, Adam moments and state (see [`super::common::save_checkpoint`]).
    pub fn checkpoint(&self, dir: &Path) -> Result<()> {
        super::common::save_checkpoint(dir, &self.varmap, &self.adam, None, &self.state)
    }
}
