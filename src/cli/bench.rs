//! `choreo bench walknet`: time per generated frame and real-time factor of a 60 s walk, next
//! to the FLOP count of one WalkNet call: the engine's whole walk (network, smoothing, foot
//! contacts). The shipped weights by default; `--size` times random weights of a size.

use crate::engine::walk::{follow, place_seed, WalkModel};
use crate::nav::Goal;
use crate::nets::walknet::WalkNetConfig;
use glam::Vec3;
use std::path::Path;
use std::process::ExitCode;

pub fn walknet(checkpoint: Option<&Path>, size: Option<&str>, seconds: f32) -> ExitCode {
    let model = match (checkpoint, size) {
        (Some(dir), _) => WalkModel::load(dir),
        (None, Some(size)) => WalkModel::untrained(match size {
            "tiny" => WalkNetConfig::TINY,
            "paper" => WalkNetConfig::PAPER,
            _ => WalkNetConfig::SMALL,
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
    let seed = place_seed(&crate::engine::run::seed_walk(), Vec3::ZERO, Vec3::Z);
    let goals: Vec<Goal> = (1..=(seconds * 1.5).ceil().max(1.0) as usize).map(|i| Goal { position: Vec3::new(0.0, 0.0, i as f32), tangent: Vec3::Z }).collect();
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
        let smoothed = crate::engine::smooth::smooth(&m, params.smoothing);
        let _ = params.foot_lock.map(|lock| crate::engine::contact::lock_feet(&smoothed, 0.0, lock));
        runs.push((t.elapsed().as_secs_f64(), net, m.len()));
    }
    runs.sort_by(|a, b| a.0.total_cmp(&b.0));
    let (total, net, frames) = runs[1];
    let per = total / frames as f64;
    let flops = model.net.config.flops();
    outln!(
        "WalkNet {:?}: {frames} frames ({:.1} s of motion) in {total:.2} s (median of 3; the network {net:.2} s, smoothing and foot contacts the rest): {:.2} ms/frame, real-time ×{:.1}; {:.1} MFLOP per call ({:.2} GFLOP/s)",
        model.net.config, frames as f64 / 30.0, per * 1e3, (1.0 / 30.0) / per, flops as f64 / 1e6, flops as f64 / (net / frames as f64) / 1e9
    );
    ExitCode::SUCCESS
}
