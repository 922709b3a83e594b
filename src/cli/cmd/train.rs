//! `choreo train walknet|prior|transnet`: progress bars, logs and checkpoints around the
//! library's trainers. Every trainer runs through one loop ([`drive`]): step, validate and
//! checkpoint every so many steps, append a line to `log.csv`, and checkpoint once more at the
//! end.

use super::fail;
use crate::cli::args::Size;
use crate::data::dataset::Dataset;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

#[derive(clap::Subcommand)]
pub enum Command {
    /// TransNet on the transitions cache (`choreo data transitions`).
    Transnet(TransNetArgs),
    /// The pose prior on the pose cache (`choreo data poses`).
    Prior(PriorArgs),
    /// WalkNet on the walking cache (`choreo data build`).
    Walknet(WalkNetArgs),
}

pub fn run(c: Command) -> ExitCode {
    match c {
        Command::Transnet(a) => transnet(&a),
        Command::Prior(a) => prior(&a),
        Command::Walknet(a) => walknet(&a),
    }
}

/// What every training run takes: how long, how, and where its checkpoints go.
#[derive(clap::Args)]
pub struct RunArgs {
    /// Train until this step (counting steps done before a resume).
    #[arg(long, default_value_t = 20000)]
    pub steps: u64,
    /// Adam's learning rate [default: 3e-4; the prior 1e-3].
    #[arg(long)]
    pub lr: Option<f64>,
    /// Sequences (poses, for the prior) per step [default: WalkNet 32, TransNet 16, the prior 256].
    #[arg(long)]
    pub batch: Option<usize>,
    /// Checkpoint folder (weights, Adam moments, statistics, state.json, log.csv)
    /// [default: checkpoints/<network>].
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Steps between checkpoints and validations [default: 250; the prior 500].
    #[arg(long)]
    pub checkpoint_every: Option<u64>,
}

#[derive(clap::Args)]
pub struct TransNetArgs {
    #[arg(long, default_value = "data/transitions.safetensors")]
    pub data: PathBuf,
    /// Network size: tiny (tests), small (this machine: M = 90, width 256), paper (M = 120, width 512).
    #[arg(long, value_enum, default_value = "small")]
    pub size: Size,
    #[command(flatten)]
    pub run: RunArgs,
    /// Steps until the mask covers every frame between the seed and the anchor.
    #[arg(long, default_value_t = 4000)]
    pub curriculum: u64,
    #[arg(long, default_value_t = 0.01)]
    pub input_noise: f32,
    /// Weight of the loss on the infilled frames' velocities (0: per-frame L2 only).
    #[arg(long, default_value_t = 1.0)]
    pub velocity_weight: f32,
    /// Weight of the infilled foot joints' positions (m², by forward kinematics).
    #[arg(long, default_value_t = 0.0)]
    pub foot_weight: f32,
    /// Weight of the planted feet's slide over the infilled frames (m² per frame).
    #[arg(long, default_value_t = 0.0)]
    pub contact_weight: f32,
}

/// The pose prior's sizes.
#[derive(Clone, Copy, Debug, clap::ValueEnum, PartialEq, Eq)]
pub enum PriorSize {
    /// 32 latents, 512 hidden: VPoser's.
    Standard,
    /// For tests.
    Tiny,
}

#[derive(clap::Args)]
pub struct PriorArgs {
    #[arg(long, default_value = "data/poses.safetensors")]
    pub data: PathBuf,
    #[arg(long, value_enum, default_value = "standard")]
    pub size: PriorSize,
    #[command(flatten)]
    pub run: RunArgs,
    /// Weight of the KL term of the VAE loss.
    #[arg(long, default_value_t = crate::train::prior::KL_WEIGHT)]
    pub kl: f64,
}

#[derive(clap::Args)]
pub struct WalkNetArgs {
    #[arg(long, default_value = "data/walk.safetensors")]
    pub data: PathBuf,
    /// Network size: tiny (tests), small (this machine), paper (3 × 512).
    #[arg(long, value_enum, default_value = "small")]
    pub size: Size,
    #[command(flatten)]
    pub run: RunArgs,
    /// Gaussian noise (in standard deviations of each feature) added to the input frames.
    #[arg(long, default_value_t = 0.01)]
    pub input_noise: f32,
    /// Let the network generate up to this many frames itself before each batch's loss
    /// (0: teacher forcing only, as the paper).
    #[arg(long, default_value_t = 0)]
    pub rollout: usize,
    /// Weight of the foot joints' positions (m², by forward kinematics) in the loss.
    #[arg(long, default_value_t = 0.0)]
    pub foot_weight: f32,
    /// Weight of the planted feet's slide (m² per frame) in the loss.
    #[arg(long, default_value_t = 0.0)]
    pub contact_weight: f32,
    /// Predict each frame as a change from the last input frame (default: absolute
    /// canonical frames, as the paper).
    #[arg(long)]
    pub residual: bool,
    /// With --residual, also extrapolate the root by its last velocity.
    #[arg(long)]
    pub extrapolate_root: bool,
    /// Predict the root's horizontal position as per-frame steps from the last input frame
    /// (WalkNetConfig::root_velocity); not with --residual.
    #[arg(long, conflicts_with = "residual")]
    pub root_velocity: bool,
    /// Scale each step's gradients down to this global norm where they exceed it (default: no
    /// clipping).
    #[arg(long)]
    pub clip_grad_norm: Option<f64>,
}

/// What the training loop needs of a trainer (bound to its data).
trait Training {
    fn step_count(&self) -> u64;
    /// One step: the training loss.
    fn step(&mut self) -> candle_core::Result<f32>;
    /// A progress-bar message after a step.
    fn message(&self, loss: f32) -> String {
        format!("loss {loss:.4}")
    }
    /// Validation: the log's columns after step and train loss, and a line for the user.
    fn validate(&mut self) -> candle_core::Result<(String, String)>;
    fn checkpoint(&self, dir: &Path) -> candle_core::Result<()>;
}

fn drive(t: &mut impl Training, steps: u64, every: u64, out: &Path) -> ExitCode {
    let mut run = || -> candle_core::Result<()> {
        if t.step_count() > 0 {
            eprintln!("resuming {} at step {}", out.display(), t.step_count());
        }
        std::fs::create_dir_all(out)?;
        let mut log =
            std::fs::OpenOptions::new().create(true).append(true).open(out.join("log.csv"))?;
        let bar = indicatif::ProgressBar::new(steps);
        bar.set_style(
            indicatif::ProgressStyle::with_template(
                "{bar:40} {pos}/{len} {per_sec} eta {eta} {msg}",
            )
            .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
        );
        bar.set_position(t.step_count());
        let started = std::time::Instant::now();
        while t.step_count() < steps {
            let loss = t.step()?;
            bar.set_position(t.step_count());
            bar.set_message(t.message(loss));
            if t.step_count().is_multiple_of(every.max(1)) || t.step_count() == steps {
                let (columns, line) = t.validate()?;
                writeln!(
                    log,
                    "{},{loss},{columns},{:.1}",
                    t.step_count(),
                    started.elapsed().as_secs_f64()
                )?;
                t.checkpoint(out)?;
                bar.println(format!("step {} train {loss:.4} {line}", t.step_count()));
            }
        }
        bar.finish();
        // Also when there was nothing left to do: the state is always current.
        t.checkpoint(out)
    };
    match run() {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => fail(e),
    }
}

struct WalkNetRun<'a>(crate::train::walknet::Trainer, &'a Dataset);

impl Training for WalkNetRun<'_> {
    fn step_count(&self) -> u64 {
        self.0.state.step
    }
    fn step(&mut self) -> candle_core::Result<f32> {
        Ok(self.0.step(self.1)?.0)
    }
    fn validate(&mut self) -> candle_core::Result<(String, String)> {
        let v = self.0.validate(self.1)?;
        let r = self.0.validate_rollout(self.1)?;
        let s = self.0.validate_planted_slide(self.1)?;
        Ok((
            format!("{v},{r},{s}"),
            format!(
                "validation {v:.4}, after {} own frames {r:.4}, planted feet slide {s:.2} cm",
                crate::train::walknet::VALIDATION_ROLLOUT
            ),
        ))
    }
    fn checkpoint(&self, dir: &Path) -> candle_core::Result<()> {
        self.0.checkpoint(dir)
    }
}

fn walknet(a: &WalkNetArgs) -> ExitCode {
    use crate::nets::walknet::WalkNetConfig;
    use crate::train::walknet::{Options, Trainer};
    let config = match a.size {
        Size::Tiny => WalkNetConfig::TINY,
        Size::Small => WalkNetConfig::SMALL,
        Size::Paper => WalkNetConfig::PAPER,
    };
    let config = WalkNetConfig {
        residual: a.residual,
        extrapolate_root: a.residual && a.extrapolate_root,
        root_velocity: a.root_velocity,
        ..config
    };
    let (steps, batch, lr) = (a.run.steps, a.run.batch.unwrap_or(32), a.run.lr.unwrap_or(3e-4));
    let (out, checkpoint_every) = (
        a.run.out.clone().unwrap_or_else(|| "checkpoints/walknet".into()),
        a.run.checkpoint_every.unwrap_or(250),
    );
    let (input_noise, rollout, foot_weight, contact_weight) =
        (a.input_noise, a.rollout, a.foot_weight, a.contact_weight);
    let out = out.as_path();
    let ds = match Dataset::load(&a.data) {
        Ok(d) => d,
        Err(e) => return fail(e),
    };
    let opts = Options {
        config,
        steps,
        batch,
        lr,
        dir: out.to_path_buf(),
        checkpoint_every,
        validate_every: checkpoint_every,
        seed: 7,
        input_noise,
        rollout,
        foot_weight,
        contact_weight,
        clip_grad_norm: a.clip_grad_norm,
    };
    match Trainer::new(&opts, &ds) {
        Ok(t) => drive(&mut WalkNetRun(t, &ds), steps, checkpoint_every, out),
        Err(e) => fail(e),
    }
}

struct PriorRun<'a>(crate::train::prior::Trainer, &'a crate::data::poses::PoseSet);

impl Training for PriorRun<'_> {
    fn step_count(&self) -> u64 {
        self.0.state.step
    }
    fn step(&mut self) -> candle_core::Result<f32> {
        Ok(self.0.step(self.1)?.0)
    }
    fn validate(&mut self) -> candle_core::Result<(String, String)> {
        let v = self.0.validate(self.1, 20_000)?;
        Ok((
            format!("{},{},{},{}", v.loss, v.joint_error_cm, v.rotation_error_deg, v.kl),
            format!(
                "validation {:.4}: joints {:.2} cm, rotations {:.2}°, KL {:.1}",
                v.loss, v.joint_error_cm, v.rotation_error_deg, v.kl
            ),
        ))
    }
    fn checkpoint(&self, dir: &Path) -> candle_core::Result<()> {
        self.0.checkpoint(dir)
    }
}

fn prior(a: &PriorArgs) -> ExitCode {
    use crate::nets::prior::PriorConfig;
    use crate::train::prior::{Options, Trainer};
    let config = match a.size {
        PriorSize::Standard => PriorConfig::STANDARD,
        PriorSize::Tiny => PriorConfig::TINY,
    };
    let (steps, batch, lr, kl_weight) =
        (a.run.steps, a.run.batch.unwrap_or(256), a.run.lr.unwrap_or(1e-3), a.kl);
    let (out, checkpoint_every) = (
        a.run.out.clone().unwrap_or_else(|| "checkpoints/prior".into()),
        a.run.checkpoint_every.unwrap_or(500),
    );
    let out = out.as_path();
    let set = match crate::data::poses::PoseSet::load(&a.data) {
        Ok(d) => d,
        Err(e) => return fail(e),
    };
    let opts = Options {
        config,
        steps,
        batch,
        lr,
        dir: out.to_path_buf(),
        checkpoint_every,
        seed: 11,
        kl_weight,
    };
    match Trainer::new(&opts, &set) {
        Ok(t) => drive(&mut PriorRun(t, &set), steps, checkpoint_every, out),
        Err(e) => fail(e),
    }
}

struct TransNetRun<'a>(crate::train::transnet::Trainer, &'a Dataset);

impl Training for TransNetRun<'_> {
    fn step_count(&self) -> u64 {
        self.0.state.step
    }
    fn step(&mut self) -> candle_core::Result<f32> {
        Ok(self.0.step(self.1)?.0)
    }
    fn message(&self, loss: f32) -> String {
        format!("loss {loss:.4}, {} frames masked", self.0.masked_at(self.0.state.step))
    }
    fn validate(&mut self) -> candle_core::Result<(String, String)> {
        let v = self.0.validate(self.1)?;
        let masked = self.0.masked_at(self.0.state.step);
        let slide = v.planted_slide_cm.unwrap_or(f32::NAN);
        Ok((
            format!("{masked},{},{},{slide}", v.loss, v.interpolation_loss),
            format!(
                "({masked} masked); validation {:.4}, linear interpolation {:.4}, planted feet slide {slide:.2} cm",
                v.loss, v.interpolation_loss
            ),
        ))
    }
    fn checkpoint(&self, dir: &Path) -> candle_core::Result<()> {
        self.0.checkpoint(dir)
    }
}

fn transnet(a: &TransNetArgs) -> ExitCode {
    use crate::nets::transnet::TransNetConfig;
    use crate::train::transnet::{Options, Trainer};
    let config = match a.size {
        Size::Tiny => TransNetConfig::TINY,
        Size::Small => TransNetConfig::SMALL,
        Size::Paper => TransNetConfig::PAPER,
    };
    let (steps, batch, lr, curriculum) =
        (a.run.steps, a.run.batch.unwrap_or(16), a.run.lr.unwrap_or(3e-4), a.curriculum);
    let (input_noise, velocity_weight, foot_weight, contact_weight) =
        (a.input_noise, a.velocity_weight, a.foot_weight, a.contact_weight);
    let (out, checkpoint_every) = (
        a.run.out.clone().unwrap_or_else(|| "checkpoints/transnet".into()),
        a.run.checkpoint_every.unwrap_or(250),
    );
    let out = out.as_path();
    let ds = match Dataset::load(&a.data) {
        Ok(d) => d,
        Err(e) => return fail(e),
    };
    let opts = Options {
        config,
        steps,
        batch,
        lr,
        dir: out.to_path_buf(),
        checkpoint_every,
        seed: 13,
        curriculum,
        input_noise,
        velocity_weight,
        foot_weight,
        contact_weight,
    };
    match Trainer::new(&opts, &ds) {
        Ok(t) => drive(&mut TransNetRun(t, &ds), steps, checkpoint_every, out),
        Err(e) => fail(e),
    }
}
