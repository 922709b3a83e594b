//! `choreo data build|poses|transitions` and `choreo train walknet|prior|transnet`: progress
//! bars, logs and checkpoints around the library's caches and trainers. Every trainer runs
//! through one loop ([`drive`]): step, validate and checkpoint every so many steps, append a
//! line to `log.csv`, and checkpoint once more at the end.

use crate::data::dataset::{self, Dataset};
use crate::data::DataError;
use std::io::Write;
use std::path::Path;
use std::process::ExitCode;

fn fail(e: impl std::fmt::Display) -> ExitCode {
    eprintln!("error: {e}");
    ExitCode::from(1)
}

/// A cache build behind a progress bar.
fn with_progress<T>(build: impl FnOnce(&(dyn Fn(usize, usize) + Sync)) -> Result<T, DataError>) -> Result<T, DataError> {
    let bar = indicatif::ProgressBar::new(0);
    let progress = |i: usize, n: usize| {
        bar.set_length(n as u64);
        bar.set_position(i as u64);
    };
    let r = build(&progress);
    bar.finish_and_clear();
    r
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
        let mut log = std::fs::OpenOptions::new().create(true).append(true).open(out.join("log.csv"))?;
        let bar = indicatif::ProgressBar::new(steps);
        bar.set_style(indicatif::ProgressStyle::with_template("{bar:40} {pos}/{len} {per_sec} eta {eta} {msg}").unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()));
        bar.set_position(t.step_count());
        let started = std::time::Instant::now();
        while t.step_count() < steps {
            let loss = t.step()?;
            bar.set_position(t.step_count());
            bar.set_message(t.message(loss));
            if t.step_count() % every.max(1) == 0 || t.step_count() == steps {
                let (columns, line) = t.validate()?;
                writeln!(log, "{},{loss},{columns},{:.1}", t.step_count(), started.elapsed().as_secs_f64())?;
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

pub fn build(dir: &Path, output: &Path) -> ExitCode {
    let (ds, s) = match with_progress(|p| dataset::build(dir, p)) {
        Ok(r) => r,
        Err(e) => return fail(e),
    };
    if let Err(e) = ds.save(output) {
        return fail(e);
    }
    outln!(
        "{}: {} clips ({} train, {} validation; ×2 mirrored), {:.1} min, {} frames; speed {:.2}–{:.2} m/s; turning {:.0} to {:.0} °/s",
        output.display(), s.clips, s.train_clips, s.validation_clips, s.minutes, ds.frames.len(), s.speed_range.0, s.speed_range.1, s.turn_range_deg_per_s.0, s.turn_range_deg_per_s.1
    );
    ExitCode::SUCCESS
}

pub fn poses(dir: &Path, output: &Path) -> ExitCode {
    let (set, s) = match with_progress(|p| crate::data::poses::build(dir, p)) {
        Ok(r) => r,
        Err(e) => return fail(e),
    };
    if let Err(e) = set.save(output) {
        return fail(e);
    }
    outln!(
        "{}: {} clips ({} walking, one pose in {}; the rest one in {}; ×2 mirrored), {:.1} min, {} training and {} validation poses",
        output.display(), s.clips, s.walking_clips, crate::data::poses::WALK_STRIDE, crate::data::poses::OTHER_STRIDE, s.minutes, s.train_poses, s.validation_poses
    );
    ExitCode::SUCCESS
}

pub fn transitions(dir: &Path, output: &Path) -> ExitCode {
    let min = crate::nets::transnet::TransNetConfig::TINY.frames;
    let (ds, s) = match with_progress(|p| dataset::build_all(dir, min, p)) {
        Ok(r) => r,
        Err(e) => return fail(e),
    };
    if let Err(e) = ds.save(output) {
        return fail(e);
    }
    let sitting = ds.names.iter().filter(|n| dataset::is_sitting(n)).count() / 2;
    outln!(
        "{}: {} clips of at least {min} frames ({} train, {} validation; ×2 mirrored; {sitting} sit clips), {:.1} min, {} frames",
        output.display(), s.clips, s.train_clips, s.validation_clips, s.minutes, ds.frames.len()
    );
    ExitCode::SUCCESS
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
        Ok((format!("{v},{r},{s}"), format!("validation {v:.4}, after {} own frames {r:.4}, planted feet slide {s:.2} cm", crate::train::walknet::VALIDATION_ROLLOUT)))
    }
    fn checkpoint(&self, dir: &Path) -> candle_core::Result<()> {
        self.0.checkpoint(dir)
    }
}

#[allow(clippy::too_many_arguments)]
pub fn walknet(data: &Path, size: &str, (residual, extrapolate_root): (bool, bool), steps: u64, batch: usize, lr: f64, out: &Path, checkpoint_every: u64, (input_noise, rollout, foot_weight, contact_weight): (f32, usize, f32, f32)) -> ExitCode {
    use crate::nets::walknet::WalkNetConfig;
    use crate::train::walknet::{Options, Trainer};
    let config = match size {
        "tiny" => WalkNetConfig::TINY,
        "small" => WalkNetConfig::SMALL,
        "paper" => WalkNetConfig::PAPER,
        other => return fail(format!("--size is tiny, small or paper, not `{other}`")),
    };
    let config = WalkNetConfig { residual, extrapolate_root: residual && extrapolate_root, ..config };
    let ds = match Dataset::load(data) {
        Ok(d) => d,
        Err(e) => return fail(e),
    };
    let opts = Options { config, steps, batch, lr, dir: out.to_path_buf(), checkpoint_every, validate_every: checkpoint_every, seed: 7, input_noise, rollout, foot_weight, contact_weight };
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
            format!("validation {:.4}: joints {:.2} cm, rotations {:.2}°, KL {:.1}", v.loss, v.joint_error_cm, v.rotation_error_deg, v.kl),
        ))
    }
    fn checkpoint(&self, dir: &Path) -> candle_core::Result<()> {
        self.0.checkpoint(dir)
    }
}

pub fn prior(data: &Path, size: &str, (steps, batch, lr, kl_weight): (u64, usize, f64, f64), out: &Path, checkpoint_every: u64) -> ExitCode {
    use crate::nets::prior::PriorConfig;
    use crate::train::prior::{Options, Trainer};
    let config = match size {
        "standard" => PriorConfig::STANDARD,
        "tiny" => PriorConfig::TINY,
        other => return fail(format!("--size is standard or tiny, not `{other}`")),
    };
    let set = match crate::data::poses::PoseSet::load(data) {
        Ok(d) => d,
        Err(e) => return fail(e),
    };
    let opts = Options { config, steps, batch, lr, dir: out.to_path_buf(), checkpoint_every, seed: 11, kl_weight };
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
        Ok((format!("{masked},{},{},{slide}", v.loss, v.interpolation_loss), format!("({masked} masked); validation {:.4}, linear interpolation {:.4}, planted feet slide {slide:.2} cm", v.loss, v.interpolation_loss)))
    }
    fn checkpoint(&self, dir: &Path) -> candle_core::Result<()> {
        self.0.checkpoint(dir)
    }
}

pub fn transnet(data: &Path, size: &str, (steps, batch, lr, curriculum, input_noise, velocity_weight): (u64, usize, f64, u64, f32, f32), (foot_weight, contact_weight): (f32, f32), out: &Path, checkpoint_every: u64) -> ExitCode {
    use crate::nets::transnet::TransNetConfig;
    use crate::train::transnet::{Options, Trainer};
    let config = match size {
        "tiny" => TransNetConfig::TINY,
        "small" => TransNetConfig::SMALL,
        "paper" => TransNetConfig::PAPER,
        other => return fail(format!("--size is tiny, small or paper, not `{other}`")),
    };
    let ds = match Dataset::load(data) {
        Ok(d) => d,
        Err(e) => return fail(e),
    };
    let opts = Options { config, steps, batch, lr, dir: out.to_path_buf(), checkpoint_every, seed: 13, curriculum, input_noise, velocity_weight, foot_weight, contact_weight };
    match Trainer::new(&opts, &ds) {
        Ok(t) => drive(&mut TransNetRun(t, &ds), steps, checkpoint_every, out),
        Err(e) => fail(e),
    }
}
