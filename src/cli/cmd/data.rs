//! `choreo data report|build|poses|transitions|body`: the motion data, retargeted and measured,
//! and the training caches built from it, behind progress bars.

use super::fail;
use crate::data::DataError;
use crate::data::dataset;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

#[derive(clap::Subcommand)]
pub enum Command {
    /// Retarget every BVH clip under DIR and report foot skate (source vs retargeted) and the
    /// bone-direction error per joint.
    Report {
        /// Folder of motion files (searched recursively).
        #[arg(default_value = "../shared/mocap")]
        dir: PathBuf,
    },
    /// Build the WalkNet training cache from the walking clips under DIR.
    Build {
        #[arg(default_value = "../shared/mocap")]
        dir: PathBuf,
        #[arg(short, long, default_value = "data/walk.safetensors")]
        output: PathBuf,
    },
    /// Build the pose-prior cache from every clip under DIR.
    Poses {
        #[arg(default_value = "../shared/mocap")]
        dir: PathBuf,
        #[arg(short, long, default_value = "data/poses.safetensors")]
        output: PathBuf,
    },
    /// Build the TransNet cache from every clip under DIR.
    Transitions {
        #[arg(default_value = "../shared/mocap")]
        dir: PathBuf,
        #[arg(short, long, default_value = "data/transitions.safetensors")]
        output: PathBuf,
    },
    /// Rebuild the shipped body mesh from the MakeHuman GLB (developers).
    Body {
        #[arg(long, default_value = "../shared/body/makehuman/mh_hm08_game_engine.glb")]
        glb: PathBuf,
        #[arg(long, default_value = "../shared/body/makehuman/smpl_to_game_engine.json")]
        map: PathBuf,
        #[arg(short, long, default_value = "assets/body/body.safetensors")]
        output: PathBuf,
    },
}

pub fn run(c: Command) -> ExitCode {
    match c {
        Command::Report { dir } => report(&dir),
        Command::Build { dir, output } => build(&dir, &output),
        Command::Poses { dir, output } => poses(&dir, &output),
        Command::Transitions { dir, output } => transitions(&dir, &output),
        Command::Body { glb, map, output } => body(&glb, &map, &output),
    }
}

fn report(dir: &Path) -> ExitCode {
    let files = crate::data::report::motion_files(dir);
    if files.is_empty() {
        return fail(format!("no .bvh or .bvh.gz files under `{}`", dir.display()));
    }
    let (mut ok, mut errors) = (Vec::new(), Vec::new());
    for f in &files {
        match crate::data::report::report_clip(f) {
            Ok(r) => ok.push(r),
            Err(e) => errors.push(e),
        }
    }
    out!("{}", crate::data::report::render(&ok, &errors));
    if errors.is_empty() { ExitCode::SUCCESS } else { ExitCode::from(1) }
}

fn body(glb: &Path, map: &Path, output: &Path) -> ExitCode {
    let bones: std::collections::HashMap<String, String> = match std::fs::read_to_string(map)
        .map_err(|e| e.to_string())
        .and_then(|t| serde_json::from_str::<serde_json::Value>(&t).map_err(|e| e.to_string()))
        .and_then(|v| serde_json::from_value(v["map"].clone()).map_err(|e| e.to_string()))
    {
        Ok(m) => m,
        Err(e) => return fail(format!("{}: {e}", map.display())),
    };
    match crate::body::mesh::BodyMesh::from_glb(glb, &bones) {
        Ok(mesh) => {
            if let Err(e) = crate::files::write_atomically(output, &mesh.to_safetensors()) {
                return fail(format!("cannot write `{}`: {e}", output.display()));
            }
            eprintln!(
                "{}: {} vertices, {} triangles",
                output.display(),
                mesh.positions.len(),
                mesh.triangles.len()
            );
            ExitCode::SUCCESS
        }
        Err(e) => fail(e),
    }
}

/// A cache build behind a progress bar.
fn with_progress<T>(
    build: impl FnOnce(&(dyn Fn(usize, usize) + Sync)) -> Result<T, DataError>,
) -> Result<T, DataError> {
    let bar = indicatif::ProgressBar::new(0);
    let progress = |i: usize, n: usize| {
        bar.set_length(n as u64);
        bar.set_position(i as u64);
    };
    let r = build(&progress);
    bar.finish_and_clear();
    r
}

fn build(dir: &Path, output: &Path) -> ExitCode {
    let (ds, s) = match with_progress(|p| dataset::build(dir, p)) {
        Ok(r) => r,
        Err(e) => return fail(e),
    };
    if let Err(e) = ds.save(output) {
        return fail(e);
    }
    outln!(
        "{}: {} clips ({} train, {} validation; ×2 mirrored), {:.1} min, {} frames; speed {:.2}–{:.2} m/s; turning {:.0} to {:.0} °/s",
        output.display(),
        s.clips,
        s.train_clips,
        s.validation_clips,
        s.minutes,
        ds.frames.len(),
        s.speed_range.0,
        s.speed_range.1,
        s.turn_range_deg_per_s.0,
        s.turn_range_deg_per_s.1
    );
    ExitCode::SUCCESS
}

fn poses(dir: &Path, output: &Path) -> ExitCode {
    let (set, s) = match with_progress(|p| crate::data::poses::build(dir, p)) {
        Ok(r) => r,
        Err(e) => return fail(e),
    };
    if let Err(e) = set.save(output) {
        return fail(e);
    }
    outln!(
        "{}: {} clips ({} walking, one pose in {}; the rest one in {}; ×2 mirrored), {:.1} min, {} training and {} validation poses",
        output.display(),
        s.clips,
        s.walking_clips,
        crate::data::poses::WALK_STRIDE,
        crate::data::poses::OTHER_STRIDE,
        s.minutes,
        s.train_poses,
        s.validation_poses
    );
    ExitCode::SUCCESS
}

fn transitions(dir: &Path, output: &Path) -> ExitCode {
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
        output.display(),
        s.clips,
        s.train_clips,
        s.validation_clips,
        s.minutes,
        ds.frames.len()
    );
    ExitCode::SUCCESS
}
