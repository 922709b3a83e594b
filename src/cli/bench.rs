//! `choreo bench walknet`: time per generated frame and real-time factor of a 60 s walk, next
//! to the FLOP count of one WalkNet call. With no checkpoint the weights are random, which
//! costs the same.

use crate::engine::walk::{place_seed, WalkModel};
use crate::nav::Goal;
use crate::nets::walknet::WalkNetConfig;
use glam::{Quat, Vec3};
use std::path::Path;
use std::process::ExitCode;

pub fn walknet(checkpoint: Option<&Path>, size: &str, seconds: f32) -> ExitCode {
    let model = match checkpoint {
        Some(dir) => WalkModel::load(dir),
        None => WalkModel::untrained(match size {
            "tiny" => WalkNetConfig::TINY,
            "paper" => WalkNetConfig::PAPER,
            _ => WalkNetConfig::SMALL,
        }),
    };
    let model = match model {
        Ok(m) => m,
        Err(e) => {
            eprintln!("error: {e}");
            return ExitCode::from(1);
        }
    };
    let skel = crate::body::Skeleton::get();
    let k = model.net.config.frames;
    // A standing seed: the rest pose with arms down is irrelevant to timing.
    let mut seed = crate::motion::Motion::new(30.0);
    for i in 0..k {
        seed.push(Vec3::new(0.0, skel.rest[0].y, i as f32 * 0.04), [Quat::IDENTITY; crate::body::JOINTS]);
    }
    let seed = place_seed(&seed, Vec3::ZERO, Vec3::Z);
    let frames = (seconds * 30.0) as usize;
    let goal = Goal { position: Vec3::new(0.0, 0.0, 1000.0), tangent: Vec3::Z };
    let mut times = Vec::new();
    for _ in 0..3 {
        let mut m = seed.clone();
        let t = std::time::Instant::now();
        for _ in 0..frames {
            match model.next_frame(&m, &goal) {
                Ok((r, q)) => m.push(r, q),
                Err(e) => {
                    eprintln!("error: {e}");
                    return ExitCode::from(1);
                }
            }
        }
        times.push(t.elapsed().as_secs_f64());
    }
    times.sort_by(f64::total_cmp);
    let median = times[1];
    let per = median / frames as f64;
    let flops = model.net.config.flops();
    outln!(
        "WalkNet {:?}: {frames} frames ({seconds} s of motion) in {median:.2} s (median of 3): {:.2} ms/frame, real-time ×{:.1}; {:.1} MFLOP per call ({:.2} GFLOP/s)",
        model.net.config, per * 1e3, (1.0 / 30.0) / per, flops as f64 / 1e6, flops as f64 / per / 1e9
    );
    ExitCode::SUCCESS
}
