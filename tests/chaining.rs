//! Chaining walks, transitions and holds (paper §3.7) with the shipped WalkNet and a tiny
//! untrained TransNet: the mechanics, not the quality. Every statement gets its frames in
//! order, each action holds its anchor pose for its hold time, a second action at the same
//! place follows the first directly, the script ends standing, and `choreo run --transnet`
//! writes USD that validates. Without TransNet weights actions are refused (tests/cli.rs).
//!
//! The script walks only before its actions: WalkNet cannot be expected to walk on from an
//! untrained network's transition (that is for the trained weights, `examples/chain_metrics`).

mod usd;
use choreo::engine::run::{run, EngineParams, Models};
use choreo::engine::transition::TransModel;
use choreo::engine::walk::WalkModel;
use choreo::lang::compile::{compile_source, Options};
use choreo::nets::transnet::TransNetConfig;
use choreo::plan::Step;
use glam::Vec3;
use std::path::Path;

const SCRIPT: &str = "walk_to shelf\ngrab at 1.0m\ngrab at 1.5m for 2s\n";

/// A tiny TransNet checkpoint after one training step, as `choreo train transnet --size tiny`
/// leaves one: untrained, but with the data's normalization, so that it puts out poses near
/// the data's mean rather than at zero.
fn tiny_transnet(dir: &Path) {
    let data = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/fixtures/mocap");
    let (ds, _) = choreo::data::dataset::build_all(&data, TransNetConfig::TINY.frames, |_, _| {}).unwrap();
    let opts = choreo::train::transnet::Options { config: TransNetConfig::TINY, steps: 0, batch: 4, lr: 1e-3, dir: dir.to_path_buf(), checkpoint_every: 1, seed: 1, curriculum: 10, input_noise: 0.0, velocity_weight: 1.0 };
    let mut t = choreo::train::transnet::Trainer::new(&opts, &ds).unwrap();
    t.step(&ds).unwrap();
    t.checkpoint(dir).unwrap();
}

#[test]
fn a_two_action_script_chains_walks_transitions_and_holds() {
    let plan = compile_source("two.choreo", SCRIPT.into(), None, &Options::default()).plan.expect("compiles");
    let dir = std::env::temp_dir().join(format!("choreo-chain-lib-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    tiny_transnet(&dir);
    let models = Models { walk: WalkModel::shipped().unwrap(), trans: Some(TransModel::load(&dir).unwrap()) };
    let p = run(&plan, &models, EngineParams::default()).unwrap();
    // One segment per step, in the plan's order, each after the last.
    assert_eq!(p.segments.len(), plan.steps.len());
    for (s, step) in p.segments.iter().zip(&plan.steps) {
        assert_eq!(s.line, step.line());
    }
    for w in p.segments.windows(2) {
        assert_eq!(w[0].frames.end, w[1].frames.start);
    }
    // Each action: a transition in (infilled frames + the anchor), the hold, a way out.
    let infilled = TransNetConfig::TINY.infilled().len();
    for (s, step) in p.segments.iter().zip(&plan.steps) {
        if let Step::Act(a) = step {
            let hold = (a.hold * 30.0).round() as usize;
            assert!(s.frames.len() >= infilled + 1 + hold, "line {}: {} frames", a.line, s.frames.len());
            // In the middle of the hold the pelvis is where the anchor puts it.
            let mid = s.frames.start + infilled + 1 + hold / 2;
            let anchor = Vec3::from_array(a.anchor.as_ref().unwrap().root);
            assert!(p.motion.root[mid].distance(anchor) < 0.05, "line {}: pelvis {} vs anchor {anchor}", a.line, p.motion.root[mid]);
        }
    }
    assert_eq!(p.segments.last().unwrap().frames.end, p.motion.len(), "the script ends standing: the last frames belong to the last action");
    for (r, q) in p.motion.root.iter().zip(&p.motion.rotations) {
        assert!(r.is_finite() && q.iter().all(|q| (q.length() - 1.0).abs() < 1e-3));
    }
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn choreo_run_with_a_transnet_checkpoint_writes_usd_that_validates() {
    let dir = std::env::temp_dir().join(format!("choreo-chain-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    tiny_transnet(&dir.join("transnet"));
    let script = dir.join("two.choreo");
    std::fs::write(&script, SCRIPT).unwrap();
    let out = dir.join("two.usda");
    let r = std::process::Command::new(env!("CARGO_BIN_EXE_choreo"))
        .args(["run", script.to_str().unwrap(), "--transnet", dir.join("transnet").to_str().unwrap(), "-o", out.to_str().unwrap()])
        .output()
        .unwrap();
    assert!(r.status.success(), "{}", String::from_utf8_lossy(&r.stderr));
    let (ok, report) = usd::validate(&out, None);
    assert!(ok, "{report}");
    let _ = std::fs::remove_dir_all(&dir);
}
