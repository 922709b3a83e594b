//! `choreo bench walknet`: time per generated frame and real-time factor of a 60 s walk, next
//! to the FLOP count of one WalkNet call: the engine's whole walk (network, smoothing, foot
//! contacts). The shipped weights by default; `--size` times random weights of a size.

use crate::cli::args::Size;
use crate::engine::walk::{WalkModel, follow, place_seed};
use crate::nav::Goal;
use crate::nets::walknet::WalkNetConfig;
use glam::Vec3;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

#[derive(clap::Subcommand)]
pub enum Command {
    /// Inverse kinematics: time to solve one anchor pose.
    Ik {
        /// Solves of each of the four anchors.
        #[arg(long, default_value_t = 5)]
        runs: usize,
    },
    /// WalkNet: time per generated frame and real-time factor of a walk.
    Walknet {
        /// A training checkpoint folder (default: the shipped weights).
        #[arg(long)]
        checkpoint: Option<PathBuf>,
        /// Random weights of a size instead.
        #[arg(long, value_enum)]
        size: Option<Size>,
        #[arg(long, default_value_t = 60.0)]
        seconds: f32,
    },
}

pub fn run(c: Command) -> ExitCode {
    match c {
        Command::Ik { runs } => ik(runs),
        Command::Walknet { checkpoint, size, seconds } => {
            walknet(checkpoint.as_deref(), size, seconds)
        }
    }
}

fn walknet(checkpoint: Option<&Path>, size: Option<Size>, seconds: f32) -> ExitCode {
    let model = match (checkpoint, size) {
        (Some(dir), _) => WalkModel::load(dir),
        (None, Some(size)) => WalkModel::untrained(match size {
            Size::Tiny => WalkNetConfig::TINY,
            Size::Paper => WalkNetConfig::PAPER,
            Size::Small => WalkNetConfig::SMALL,
        }),
        (None, None) => WalkModel::shipped(),
    };
    let model = match model {
        Ok(m) => m,
        Err(e) => {
            eprintln!("error: {e}");
            return ExitCode::from(1);
        }
    };
    // A straight walk of goals 1 m apart, long enough for `seconds` at a brisk pace; an
    // untrained model stalls at its first goal after `max_frames_per_goal` frames, which
    // times the same.
    let seed = place_seed(&crate::engine::walk::seed_walk(), Vec3::ZERO, Vec3::Z);
    let goals: Vec<Goal> = (1..=(seconds * 1.5).ceil().max(1.0) as usize)
        .map(|i| Goal { position: Vec3::new(0.0, 0.0, i as f32), tangent: Vec3::Z })
        .collect();
    let params = crate::engine::run::EngineParams::default();
    let mut runs = Vec::new();
    for _ in 0..3 {
        let t = std::time::Instant::now();
        let (m, _) = match follow(&model, &seed, &goals, params.walk) {
            Ok(r) => r,
            Err(e) => {
                eprintln!("error: {e}");
                return ExitCode::from(1);
            }
        };
        let net = t.elapsed().as_secs_f64();
        let cx = crate::engine::passes::Context {
            lead_in: &seed,
            floor: 0.0,
            obstacles: None,
            held: &[],
            engine_placed: &[],
        };
        let _ = crate::engine::passes::apply(m.clone(), &cx, &params.passes);
        runs.push((t.elapsed().as_secs_f64(), net, m.len()));
    }
    runs.sort_by(|a, b| a.0.total_cmp(&b.0));
    let (total, net, frames) = runs[1];
    let per = total / frames as f64;
    let flops = model.net.config.flops();
    outln!(
        "WalkNet {:?}: {frames} frames ({:.1} s of motion) in {total:.2} s (median of 3; the network {net:.2} s, the passes the rest): {:.2} ms/frame, real-time ×{:.1}; {:.1} MFLOP per call ({:.2} GFLOP/s)",
        model.net.config,
        frames as f64 / 30.0,
        per * 1e3,
        (1.0 / 30.0) / per,
        flops as f64 / 1e6,
        flops as f64 / (net / frames as f64) / 1e9
    );
    ExitCode::SUCCESS
}

/// `choreo bench ik`: the time to solve one anchor pose, median over `runs` solves of each of
/// four stdlib anchors on the embedded house (grab at 1.0 m and 1.8 m, sit on the couch, lean on
/// the kitchen table), with the shipped prior.
fn ik(runs: usize) -> ExitCode {
    use crate::body::joints::joint_index;
    let prior = match crate::ik::Prior::shipped() {
        Ok(p) => p,
        Err(e) => {
            eprintln!("error: {e}");
            return ExitCode::from(1);
        }
    };
    let opts = crate::lang::compile::Options::default();
    let mut problems = Vec::new();
    for script in [
        "walk_to wardrobe\ngrab at 1.0m",
        "walk_to wardrobe\ngrab at 1.8m",
        "sit on couch",
        "lean on kitchen_table",
    ] {
        let out = crate::lang::compile::compile_source("bench.choreo", script.into(), None, &opts);
        let Some(act) = out.plan.as_ref().and_then(|p| {
            p.steps.iter().rev().find_map(|s| {
                if let crate::plan::Step::Act(a) = s { Some(a.clone()) } else { None }
            })
        }) else {
            eprintln!("error: `{script}` did not compile on the embedded house");
            return ExitCode::from(1);
        };
        let kps: Vec<(usize, Vec3)> = act
            .keypoints
            .iter()
            .filter_map(|(j, p)| joint_index(j).map(|i| (i, Vec3::from_array(*p))))
            .collect();
        problems.push((
            script.replace('\n', "; "),
            crate::ik::Problem {
                seat: crate::ik::seat_of(&kps, 0.0),
                keypoints: kps,
                facing: Vec3::from_array(act.facing),
                floor: 0.0,
                seed: None,
            },
        ));
    }
    let o = crate::ik::Options::default();
    let mut all = Vec::new();
    for (name, p) in &problems {
        let mut times = Vec::new();
        for _ in 0..runs.max(1) {
            let t = std::time::Instant::now();
            if let Err(e) = crate::ik::solve(prior, p, &o) {
                eprintln!("error: {e}");
                return ExitCode::from(1);
            }
            times.push(t.elapsed().as_secs_f64());
        }
        times.sort_by(f64::total_cmp);
        outln!(
            "{name}: median {:.3} s (min {:.3}, max {:.3})",
            times[times.len() / 2],
            times[0],
            times[times.len() - 1]
        );
        all.extend(times);
    }
    all.sort_by(f64::total_cmp);
    outln!(
        "IK, {} candidates × {} steps: median {:.3} s per anchor over {} solves; decoder {:.2} MFLOP per candidate and step",
        o.candidates,
        o.iterations,
        all[all.len() / 2],
        all.len(),
        prior.net.decode_flops() as f64 / 1e6
    );
    ExitCode::SUCCESS
}
