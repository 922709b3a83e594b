//! The walking engine's mechanics with an untrained tiny WalkNet: seeds are placed where the
//! path starts, every generated frame is a valid pose, goals are followed in order, and a goal
//! that is never reached ends the walk instead of looping forever.

use crate::usd;
use choreo::engine::walk::{WalkModel, WalkParams, follow, place_seed};
use choreo::nav::Goal;
use choreo::nets::walknet::WalkNetConfig;
use glam::Vec3;
use std::path::Path;

fn seed() -> choreo::motion::Motion {
    let clip = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/fixtures/mocap/bandai/dataset-2_walk_normal_013.bvh.gz");
    let m = choreo::data::load_motion(&clip, false).unwrap().motion;
    choreo::motion::Motion {
        fps: m.fps,
        root: m.root[..30].to_vec(),
        rotations: m.rotations[..30].to_vec(),
    }
}

#[test]
fn a_seed_is_placed_at_the_start_facing_the_path() {
    let s = place_seed(&seed(), Vec3::new(2.0, 0.0, -1.0), Vec3::X);
    let last = s.root[29];
    assert!((last.x - 2.0).abs() < 1e-4 && (last.z + 1.0).abs() < 1e-4);
    let f = (s.rotations[29][0] * Vec3::Z).with_y(0.0).normalize();
    assert!(f.dot(Vec3::X) > 0.999, "{f}");
}

#[test]
fn following_goals_yields_valid_poses_and_stops_on_a_goal_it_cannot_reach() {
    let model = WalkModel::untrained(WalkNetConfig::TINY).unwrap();
    let s = place_seed(&seed(), Vec3::ZERO, Vec3::Z);
    let goals = [
        Goal { position: Vec3::new(0.0, 0.0, 1.0), tangent: Vec3::Z },
        Goal { position: Vec3::new(0.0, 0.0, 2.0), tangent: Vec3::Z },
    ];
    let params = WalkParams { max_frames_per_goal: 20, ..WalkParams::default() };
    let (m, reached) = follow(&model, &s, &goals, params).unwrap();
    assert!(reached <= goals.len());
    assert!(!m.is_empty() && m.len() <= 20 * goals.len(), "{} frames", m.len());
    for (r, q) in m.root.iter().zip(&m.rotations) {
        assert!(r.is_finite());
        assert!(q.iter().all(|q| (q.length() - 1.0).abs() < 1e-4));
    }
}

fn tiny_checkpoint() -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("choreo-tiny-walknet-{}", std::process::id()));
    let data = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/fixtures/mocap/bandai");
    let (ds, _) = choreo::data::dataset::build(&data, |_, _| {}).unwrap();
    let opts = choreo::train::walknet::Options {
        config: WalkNetConfig::TINY,
        steps: 0,
        batch: 4,
        lr: 1e-3,
        dir: dir.clone(),
        checkpoint_every: 1,
        validate_every: 1,
        seed: 1,
        input_noise: 0.0,
        rollout: 0,
        foot_weight: 0.0,
        contact_weight: 0.0,
        clip_grad_norm: None,
    };
    let mut t = choreo::train::walknet::Trainer::new(&opts, &ds).unwrap();
    t.step(&ds).unwrap();
    t.checkpoint(&dir).unwrap();
    dir
}

#[test]
fn models_without_transnet_refuse_actions_before_any_work() {
    let out = crate::common::anchored(choreo::lang::compile::compile_source(
        "act.choreo",
        "walk_to shelf\ngrab at 1.4m\n".into(),
        None,
        &choreo::lang::compile::Options::default(),
    ));
    let plan = out.plan.expect("the script compiles");
    let models = choreo::engine::run::Models {
        walk: WalkModel::untrained(WalkNetConfig::TINY).unwrap(),
        trans: None,
    };
    match choreo::engine::run::run(&plan, &models, Default::default(), None) {
        Err(e @ choreo::engine::run::EngineError::NotBuilt { line: 2, .. }) => {
            assert!(e.to_string().contains("needs TransNet"), "{e}")
        }
        Err(e) => panic!("another error: {e}"),
        Ok(_) => panic!("ran an action without TransNet"),
    }
}

#[test]
fn run_with_weights_that_fail_writes_nothing() {
    let bin = env!("CARGO_BIN_EXE_choreo");
    let ckpt = tiny_checkpoint();
    let dir = ckpt.parent().unwrap().to_path_buf();
    let script = dir.join(format!("act-{}.choreo", std::process::id()));
    std::fs::write(&script, "walk_to shelf\ngrab at 1.4m\n").unwrap();
    let out = dir.join(format!("act-{}.usda", std::process::id()));
    for weights in [["--walknet", "/nonexistent"], ["--transnet", "/nonexistent"]] {
        let r = std::process::Command::new(bin)
            .args([
                "run",
                script.to_str().unwrap(),
                weights[0],
                weights[1],
                "-o",
                out.to_str().unwrap(),
            ])
            .output()
            .unwrap();
        assert_eq!(r.status.code(), Some(1));
        let err = String::from_utf8_lossy(&r.stderr);
        assert!(err.contains("weights in `/nonexistent`"), "{err}");
        assert!(!out.exists());
    }
    // The engine loads what training wrote.
    assert!(WalkModel::load(&ckpt).is_ok());
}

#[test]
fn the_shipped_walknet_walks_the_tour_into_usd_that_validates() {
    let bin = env!("CARGO_BIN_EXE_choreo");
    let dir = std::env::temp_dir().join(format!("choreo-shipped-walk-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    // The tour of every room of the house (scripts/tour.choreo): ten walks.
    let script = Path::new(env!("CARGO_MANIFEST_DIR")).join("scripts/tour.choreo");
    let out = dir.join("tour.usda");
    let r = std::process::Command::new(bin)
        .args(["run", script.to_str().unwrap(), "-o", out.to_str().unwrap()])
        .output()
        .unwrap();
    assert!(r.status.success(), "{}", String::from_utf8_lossy(&r.stderr));
    let (ok, report) = usd::validate(&out, None);
    assert!(ok, "{report}");
    // The file reads back as the motion that was generated, and it walked.
    let m = choreo::data::usda::load(&out).unwrap();
    let walked: f32 = m.root.windows(2).map(|w| w[0].with_y(0.0).distance(w[1].with_y(0.0))).sum();
    assert!(walked > 40.0, "walked {walked} m");
}
