//! `choreo data build` and `choreo train walknet`: progress bars, logs and checkpoints around
//! the library's dataset and trainer.

use crate::data::dataset::{self, Dataset};
use crate::nets::walknet::WalkNetConfig;
use crate::train::walknet::{Options, Trainer};
use std::io::Write;
use std::path::Path;
use std::process::ExitCode;

pub fn build(dir: &Path, output: &Path) -> ExitCode {
    let bar = indicatif::ProgressBar::new(0);
    let result = dataset::build(dir, |i, n| {
        bar.set_length(n as u64);
        bar.set_position(i as u64);
    });
    bar.finish_and_clear();
    let (ds, s) = match result {
        Ok(r) => r,
        Err(e) => {
            eprintln!("error: {e}");
            return ExitCode::from(1);
        }
    };
    if let Err(e) = ds.save(output) {
        eprintln!("error: {e}");
        return ExitCode::from(1);
    }
    outln!(
        "{}: {} clips ({} train, {} validation; ×2 mirrored), {:.1} min, {} frames; speed {:.2}–{:.2} m/s; turning {:.0} to {:.0} °/s",
        output.display(), s.clips, s.train_clips, s.validation_clips, s.minutes, ds.frames.len(), s.speed_range.0, s.speed_range.1, s.turn_range_deg_per_s.0, s.turn_range_deg_per_s.1
    );
    ExitCode::SUCCESS
}

#[allow(clippy::too_many_arguments)]
pub fn walknet(data: &Path, size: &str, (residual, extrapolate_root): (bool, bool), steps: u64, batch: usize, lr: f64, out: &Path, checkpoint_every: u64, input_noise: f32) -> ExitCode {
    let config = match size {
        "tiny" => WalkNetConfig::TINY,
        "small" => WalkNetConfig::SMALL,
        "paper" => WalkNetConfig::PAPER,
        other => {
            eprintln!("error: --size is tiny, small or paper, not `{other}`");
            return ExitCode::from(1);
        }
    };
    let config = WalkNetConfig { residual, extrapolate_root: residual && extrapolate_root, ..config };
    let ds = match Dataset::load(data) {
        Ok(d) => d,
        Err(e) => {
            eprintln!("error: {e}");
            return ExitCode::from(1);
        }
    };
    let opts = Options { config, steps, batch, lr, dir: out.to_path_buf(), checkpoint_every, validate_every: checkpoint_every, seed: 7, input_noise };
    let run = || -> candle_core::Result<()> {
        let mut t = Trainer::new(&opts, &ds)?;
        if t.state.step > 0 {
            eprintln!("resuming {} at step {}", out.display(), t.state.step);
        }
        std::fs::create_dir_all(out)?;
        let mut log = std::fs::OpenOptions::new().create(true).append(true).open(out.join("log.csv"))?;
        let bar = indicatif::ProgressBar::new(steps);
        bar.set_style(indicatif::ProgressStyle::with_template("{bar:40} {pos}/{len} {per_sec} eta {eta} {msg}").unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()));
        bar.set_position(t.state.step);
        let started = std::time::Instant::now();
        while t.state.step < steps {
            let (loss, _) = t.step(&ds)?;
            bar.set_position(t.state.step);
            bar.set_message(format!("loss {loss:.4}"));
            if t.state.step % opts.validate_every == 0 || t.state.step == steps {
                let v = t.validate(&ds)?;
                writeln!(log, "{},{loss},{v},{:.1}", t.state.step, started.elapsed().as_secs_f64())?;
                t.checkpoint(out)?;
                bar.println(format!("step {} train {loss:.4} validation {v:.4}", t.state.step));
            }
        }
        bar.finish();
        // Also when there was nothing left to do: the stats and state are always current.
        t.checkpoint(out)?;
        Ok(())
    };
    match run() {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::from(1)
        }
    }
}

pub fn poses(dir: &Path, output: &Path) -> ExitCode {
    let bar = indicatif::ProgressBar::new(0);
    let result = crate::data::poses::build(dir, |i, n| {
        bar.set_length(n as u64);
        bar.set_position(i as u64);
    });
    bar.finish_and_clear();
    let (set, s) = match result {
        Ok(r) => r,
        Err(e) => {
            eprintln!("error: {e}");
            return ExitCode::from(1);
        }
    };
    if let Err(e) = set.save(output) {
        eprintln!("error: {e}");
        return ExitCode::from(1);
    }
    outln!(
        "{}: {} clips ({} walking, one pose in {}; the rest one in {}; ×2 mirrored), {:.1} min, {} training and {} validation poses",
        output.display(), s.clips, s.walking_clips, crate::data::poses::WALK_STRIDE, crate::data::poses::OTHER_STRIDE, s.minutes, s.train_poses, s.validation_poses
    );
    ExitCode::SUCCESS
}

pub fn prior(data: &Path, size: &str, (steps, batch, lr, kl_weight): (u64, usize, f64, f64), out: &Path, checkpoint_every: u64) -> ExitCode {
    use crate::nets::prior::PriorConfig;
    use crate::train::prior::{Options, Trainer};
    let config = match size {
        "standard" => PriorConfig::STANDARD,
        "tiny" => PriorConfig::TINY,
        other => {
            eprintln!("error: --size is standard or tiny, not `{other}`");
            return ExitCode::from(1);
        }
    };
    let set = match crate::data::poses::PoseSet::load(data) {
        Ok(d) => d,
        Err(e) => {
            eprintln!("error: {e}");
            return ExitCode::from(1);
        }
    };
    let opts = Options { config, steps, batch, lr, dir: out.to_path_buf(), checkpoint_every, seed: 11, kl_weight };
    let run = || -> candle_core::Result<()> {
        let mut t = Trainer::new(&opts, &set)?;
        if t.state.step > 0 {
            eprintln!("resuming {} at step {}", out.display(), t.state.step);
        }
        std::fs::create_dir_all(out)?;
        let mut log = std::fs::OpenOptions::new().create(true).append(true).open(out.join("log.csv"))?;
        let bar = indicatif::ProgressBar::new(steps);
        bar.set_style(indicatif::ProgressStyle::with_template("{bar:40} {pos}/{len} {per_sec} eta {eta} {msg}").unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()));
        bar.set_position(t.state.step);
        let started = std::time::Instant::now();
        while t.state.step < steps {
            let (loss, _) = t.step(&set)?;
            bar.set_position(t.state.step);
            bar.set_message(format!("loss {loss:.4}"));
            if t.state.step % checkpoint_every == 0 || t.state.step == steps {
                let v = t.validate(&set, 20_000)?;
                writeln!(log, "{},{loss},{},{},{},{},{:.1}", t.state.step, v.loss, v.joint_error_cm, v.rotation_error_deg, v.kl, started.elapsed().as_secs_f64())?;
                t.checkpoint(out)?;
                bar.println(format!("step {} train {loss:.4} validation {:.4}: joints {:.2} cm, rotations {:.2}°, KL {:.1}", t.state.step, v.loss, v.joint_error_cm, v.rotation_error_deg, v.kl));
            }
        }
        bar.finish();
        t.checkpoint(out)?;
        Ok(())
    };
    match run() {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::from(1)
        }
    }
}

pub fn transitions(dir: &Path, output: &Path) -> ExitCode {
    let bar = indicatif::ProgressBar::new(0);
    let min = crate::nets::transnet::TransNetConfig::TINY.frames;
    let result = dataset::build_all(dir, min, |i, n| {
        bar.set_length(n as u64);
        bar.set_position(i as u64);
    });
    bar.finish_and_clear();
    let (ds, s) = match result {
        Ok(r) => r,
        Err(e) => {
            eprintln!("error: {e}");
            return ExitCode::from(1);
        }
    };
    if let Err(e) = ds.save(output) {
        eprintln!("error: {e}");
        return ExitCode::from(1);
    }
    let sitting = ds.names.iter().filter(|n| dataset::is_sitting(n)).count() / 2;
    outln!(
        "{}: {} clips of at least {min} frames ({} train, {} validation; ×2 mirrored; {sitting} sit clips), {:.1} min, {} frames",
        output.display(), s.clips, s.train_clips, s.validation_clips, s.minutes, ds.frames.len()
    );
    ExitCode::SUCCESS
}

pub fn transnet(data: &Path, size: &str, (steps, batch, lr, curriculum, input_noise): (u64, usize, f64, u64, f32), out: &Path, checkpoint_every: u64) -> ExitCode {
    use crate::nets::transnet::TransNetConfig;
    use crate::train::transnet::{Options, Trainer};
    let config = match size {
        "tiny" => TransNetConfig::TINY,
        "small" => TransNetConfig::SMALL,
        "paper" => TransNetConfig::PAPER,
        other => {
            eprintln!("error: --size is tiny, small or paper, not `{other}`");
            return ExitCode::from(1);
        }
    };
    let ds = match Dataset::load(data) {
        Ok(d) => d,
        Err(e) => {
            eprintln!("error: {e}");
            return ExitCode::from(1);
        }
    };
    let opts = Options { config, steps, batch, lr, dir: out.to_path_buf(), checkpoint_every, seed: 13, curriculum, input_noise };
    let run = || -> candle_core::Result<()> {
        let mut t = Trainer::new(&opts, &ds)?;
        if t.state.step > 0 {
            eprintln!("resuming {} at step {}", out.display(), t.state.step);
        }
        std::fs::create_dir_all(out)?;
        let mut log = std::fs::OpenOptions::new().create(true).append(true).open(out.join("log.csv"))?;
        let bar = indicatif::ProgressBar::new(steps);
        bar.set_style(indicatif::ProgressStyle::with_template("{bar:40} {pos}/{len} {per_sec} eta {eta} {msg}").unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()));
        bar.set_position(t.state.step);
        let started = std::time::Instant::now();
        while t.state.step < steps {
            let (loss, _) = t.step(&ds)?;
            bar.set_position(t.state.step);
            bar.set_message(format!("loss {loss:.4}, {} frames masked", t.masked_at(t.state.step)));
            if t.state.step % checkpoint_every == 0 || t.state.step == steps {
                let v = t.validate(&ds)?;
                writeln!(log, "{},{loss},{},{},{},{:.1}", t.state.step, t.masked_at(t.state.step), v.loss, v.interpolation_loss, started.elapsed().as_secs_f64())?;
                t.checkpoint(out)?;
                bar.println(format!("step {} train {loss:.4} ({} masked); validation {:.4}, linear interpolation {:.4}", t.state.step, t.masked_at(t.state.step), v.loss, v.interpolation_loss));
            }
        }
        bar.finish();
        t.checkpoint(out)?;
        Ok(())
    };
    match run() {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::from(1)
        }
    }
}
