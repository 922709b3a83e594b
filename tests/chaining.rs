//! Chaining walks, transitions and holds (paper §3.7) with the shipped WalkNet and a tiny
//! untrained TransNet: the mechanics, not the quality. Every statement gets its frames in
//! order, each action holds its anchor pose for its hold time, a second action at the same
//! place follows the first directly, the script ends standing, and `choreo run --transnet`
//! writes USD that validates. Without TransNet weights actions are refused (tests/cli.rs).
//!
//! A walk after an action starts from a second of real walking (the transition out ends in its
//! first frame), so WalkNet walks on at its pace even after an untrained transition, and so
//! does a walk after a wait; a short walk from a standstill is a TransNet step instead.

use crate::usd;
use choreo::engine::run::{EngineParams, Models, PhaseKind, run};
use choreo::engine::transition::TransModel;
use choreo::engine::walk::WalkModel;
use choreo::lang::compile::{Options, compile_source};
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
    let (ds, _) =
        choreo::data::dataset::build_all(&data, TransNetConfig::TINY.frames, |_, _| {}).unwrap();
    let opts = choreo::train::transnet::Options {
        config: TransNetConfig::TINY,
        steps: 0,
        batch: 4,
        lr: 1e-3,
        dir: dir.to_path_buf(),
        checkpoint_every: 1,
        seed: 1,
        curriculum: 10,
        input_noise: 0.0,
        velocity_weight: 1.0,
        foot_weight: 0.0,
        contact_weight: 0.0,
    };
    let mut t = choreo::train::transnet::Trainer::new(&opts, &ds).unwrap();
    t.step(&ds).unwrap();
    t.checkpoint(dir).unwrap();
}

/// `script` compiled on the small house and run with the shipped WalkNet and a tiny TransNet.
fn run_with_tiny_transnet(
    name: &str,
    script: &str,
) -> (choreo::plan::Plan, choreo::engine::run::Performance) {
    let plan = crate::common::anchored(compile_source(
        &format!("{name}.choreo"),
        script.into(),
        None,
        &Options::default(),
    ))
    .plan
    .expect("compiles");
    let dir = std::env::temp_dir().join(format!("choreo-chain-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    tiny_transnet(&dir);
    let models = Models {
        walk: WalkModel::shipped().unwrap(),
        trans: Some(TransModel::load(&dir).unwrap()),
    };
    let grid = choreo::nav::Grid::build(
        &choreo::scene::embedded::small_house(None).unwrap(),
        choreo::nav::NavConfig::default(),
    );
    let p = run(&plan, &models, EngineParams::default(), Some(&grid)).unwrap();
    let _ = std::fs::remove_dir_all(&dir);
    (plan, p)
}

/// `plan` run with the shipped networks, its arms kept clear of `scene`; and the scene's grid.
fn run_shipped(
    plan: &choreo::plan::Plan,
    scene: &choreo::scene::Scene,
) -> (choreo::engine::run::Performance, choreo::nav::Grid) {
    let grid = choreo::nav::Grid::build(scene, choreo::nav::NavConfig::default());
    let models =
        Models { walk: WalkModel::shipped().unwrap(), trans: Some(TransModel::shipped().unwrap()) };
    (run(plan, &models, EngineParams::default(), Some(&grid)).unwrap(), grid)
}

#[test]
fn a_two_action_script_chains_walks_transitions_and_holds() {
    let (plan, p) = run_with_tiny_transnet("lib", SCRIPT);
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
            assert!(
                s.frames.len() >= infilled + 1 + hold,
                "line {}: {} frames",
                a.line,
                s.frames.len()
            );
            // In the middle of the hold the pelvis is where the anchor puts it.
            let mid = s.frames.start + infilled + 1 + hold / 2;
            let anchor = Vec3::from_array(a.anchor.as_ref().unwrap().root);
            assert!(
                p.motion.root[mid].distance(anchor) < 0.05,
                "line {}: pelvis {} vs anchor {anchor}",
                a.line,
                p.motion.root[mid]
            );
        }
    }
    assert_eq!(
        p.segments.last().unwrap().frames.end,
        p.motion.len(),
        "the script ends standing: the last frames belong to the last action"
    );
    for (r, q) in p.motion.root.iter().zip(&p.motion.rotations) {
        assert!(r.is_finite() && q.iter().all(|q| (q.length() - 1.0).abs() < 1e-3));
    }
}

#[test]
fn after_an_action_walknet_walks_on_at_its_pace_and_a_short_walk_is_a_step() {
    // The wardrobe, 11 m across the house to the fridge, then a step towards the kitchen table.
    let script =
        "walk_to wardrobe\ngrab at 1.0m\nwalk_to fridge\ngrab at 1.2m\nwalk_to (6.9, -0.05)\n";
    let (plan, p) = run_with_tiny_transnet("walks", script);
    let walks: Vec<&choreo::plan::Walk> = plan
        .steps
        .iter()
        .filter_map(|s| if let Step::Walk(w) = s { Some(w) } else { None })
        .collect();
    let phase = |line: usize| {
        p.phases
            .iter()
            .find(|ph| ph.line == line && matches!(ph.kind, PhaseKind::Walk | PhaseKind::Step))
            .expect("each walk has its frames")
    };
    let long = walks.iter().find(|w| w.length > 8.0).expect("the walk across the house");
    let frames = phase(long.line).frames.clone();
    let speed = long.length / (frames.len() as f32 / 30.0);
    assert!(
        speed > 0.9,
        "line {}: {:.1} m in {} frames ({speed:.2} m/s)",
        long.line,
        long.length,
        frames.len()
    );
    let short = walks.last().unwrap();
    assert!(short.length < choreo::engine::run::SHORT_WALK, "{} m", short.length);
    assert_eq!(phase(short.line).kind, PhaseKind::Step);
    let end = p.motion.root.last().unwrap().with_y(0.0);
    assert!(
        end.distance(Vec3::from_array(short.to).with_y(0.0)) < 0.05,
        "ends where the short walk ends: {end}"
    );
}

#[test]
fn after_a_wait_a_long_walk_starts_walking_and_a_script_ends_standing_at_its_goal() {
    // Wait at the start, then 11 m across the house: from a standstill, as after an action,
    // a transition into real walking comes first, and WalkNet walks on from it.
    let script = "walk_to wardrobe\nwait 1s\nwalk_to fridge\n";
    let (plan, p) = run_with_tiny_transnet("wait", script);
    let Some(Step::Walk(long)) = plan.steps.last() else { panic!("the script ends walking") };
    assert!(long.length > 8.0, "{} m", long.length);
    let kinds: Vec<PhaseKind> =
        p.phases.iter().filter(|ph| ph.line == long.line).map(|ph| ph.kind).collect();
    assert_eq!(&kinds[..2], &[PhaseKind::Out, PhaseKind::Walk], "{kinds:?}");
    let walking = p
        .phases
        .iter()
        .find(|ph| ph.line == long.line && ph.kind == PhaseKind::Walk)
        .unwrap()
        .frames
        .clone();
    let covered = p.motion.root[walking.start]
        .with_y(0.0)
        .distance(p.motion.root[walking.end - 1].with_y(0.0));
    let speed = covered / (walking.len() as f32 / 30.0);
    assert!(speed > 0.9, "{covered:.1} m in {} frames ({speed:.2} m/s)", walking.len());
    // The script ends standing where its last walk was going.
    let end = p.motion.root.last().unwrap().with_y(0.0);
    assert!(
        end.distance(Vec3::from_array(long.to).with_y(0.0)) < 0.05,
        "ends {end}, the walk went to {:?}",
        long.to
    );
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
        .args([
            "run",
            script.to_str().unwrap(),
            "--transnet",
            dir.join("transnet").to_str().unwrap(),
            "-o",
            out.to_str().unwrap(),
        ])
        .output()
        .unwrap();
    assert!(r.status.success(), "{}", String::from_utf8_lossy(&r.stderr));
    let (ok, report) = usd::validate(&out, None);
    assert!(ok, "{report}");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_walk_that_sets_off_back_the_way_the_body_came_starts_with_a_turn_on_the_spot() {
    // From the kitchen table, which the first walk reaches heading south, back north round it
    // to the fridge (the walk of `scripts/tour.choreo` that looped into the kitchen chairs).
    let script = "start at (3.0, -0.5) facing (0, 1)\nwalk_to KitchenTable_01_001 via (5.5, -0.5)\nwalk_to Refrigerator_01_001\n";
    let plan = crate::common::anchored(compile_source(
        "turn.choreo",
        script.into(),
        None,
        &Options::default(),
    ))
    .plan
    .expect("compiles");
    let scene = choreo::scene::embedded::small_house(None).unwrap();
    let (p, grid) = run_shipped(&plan, &scene);
    let Some(Step::Walk(back)) = plan.steps.last() else { panic!("the script ends walking") };
    let kinds: Vec<PhaseKind> =
        p.phases.iter().filter(|ph| ph.line == back.line).map(|ph| ph.kind).collect();
    assert_eq!(&kinds[..2], &[PhaseKind::Turn, PhaseKind::Walk], "{kinds:?}");
    // The turn and the walk after it keep to the planned walk's length, and out of the chairs.
    let frames = p
        .phases
        .iter()
        .filter(|ph| ph.line == back.line && matches!(ph.kind, PhaseKind::Turn | PhaseKind::Walk))
        .fold((usize::MAX, 0), |(start, end), ph| {
            (start.min(ph.frames.start), end.max(ph.frames.end))
        });
    let frames = frames.0..frames.1;
    let covered: f32 = p.motion.root[frames.clone()]
        .windows(2)
        .map(|w| w[0].with_y(0.0).distance(w[1].with_y(0.0)))
        .sum();
    assert!(covered < 1.5 * back.length, "{covered:.1} m covered for a {:.1} m walk", back.length);
    let skel = choreo::body::Skeleton::get();
    let inside = frames
        .filter(|&f| p.motion.pose(skel, f).positions.iter().any(|j| grid.is_inside(*j)))
        .count();
    assert_eq!(inside, 0, "frames with a joint in furniture");

    // The turn goes round smoothly, through a standing pose (a single transition straight into
    // walking snapped round by up to 40° in a frame).
    let turn = p
        .phases
        .iter()
        .find(|ph| ph.line == back.line && ph.kind == PhaseKind::Turn)
        .unwrap()
        .frames
        .clone();
    let heading = |f: usize| (p.motion.rotations[f][0] * Vec3::Z).with_y(0.0).normalize();
    let fastest = (turn.start + 1..turn.end)
        .map(|f| heading(f).angle_between(heading(f - 1)))
        .fold(0.0, f32::max);
    assert!(fastest < 10f32.to_radians(), "turns {:.1}° in one frame", fastest.to_degrees());

    // The first walk, which the seed walks straight into, has no turn.
    let first = p.phases.iter().find(|ph| ph.line != back.line).unwrap();
    assert_eq!(first.kind, PhaseKind::Walk);
}

#[test]
fn a_short_walk_back_the_way_the_body_came_is_a_step_into_a_standing_pose() {
    // From the kitchen table, reached heading south, 0.6 m back north.
    let script = "start at (3.0, -0.5) facing (0, 1)\nwalk_to KitchenTable_01_001 via (5.5, -0.5)\nwalk_to (5.5, -0.6)\n";
    let (plan, p) = run_with_tiny_transnet("step_back", script);
    let Some(Step::Walk(back)) = plan.steps.last() else { panic!("the script ends walking") };
    assert!(back.length < choreo::engine::run::SHORT_WALK, "{} m", back.length);
    let kinds: Vec<PhaseKind> =
        p.phases.iter().filter(|ph| ph.line == back.line).map(|ph| ph.kind).collect();
    assert_eq!(kinds, [PhaseKind::Step], "{kinds:?}");
    let end = p.motion.root.last().unwrap().with_y(0.0);
    assert!(
        end.distance(Vec3::from_array(back.to).with_y(0.0)) < 0.05,
        "ends where the short walk ends: {end}"
    );
}

#[test]
fn a_first_walk_that_sets_off_behind_the_start_facing_starts_with_a_turn_on_the_spot() {
    // Facing south at the start, the kitchen is to the north-east.
    let script = "start at (3.0, -0.5) facing (0, 1)\nwalk_to (3.0, -4.0)\n";
    let (plan, p) = run_with_tiny_transnet("turn_at_start", script);
    let Some(Step::Walk(w)) = plan.steps.first() else { panic!("the script walks") };
    let kinds: Vec<PhaseKind> =
        p.phases.iter().filter(|ph| ph.line == w.line).map(|ph| ph.kind).collect();
    assert_eq!(&kinds[..2], &[PhaseKind::Turn, PhaseKind::Walk], "{kinds:?}");
}

#[test]
fn after_an_action_a_walk_that_sets_off_behind_it_starts_with_a_smooth_turn_on_the_spot() {
    // `scripts/demo.choreo`: after the grab at the shelf, the walk to the couch sets off back
    // the way the body came (183°); in one transition TransNet turned it by 24° in a frame.
    let out = crate::common::anchored(choreo::lang::compile::compile_path(
        &Path::new(env!("CARGO_MANIFEST_DIR")).join("scripts/demo.choreo"),
        &Options::default(),
    ));
    let plan = out.plan.expect("the demo compiles");
    let (p, _) = run_shipped(&plan, out.scene.as_ref().unwrap());
    let heading = |f: usize| (p.motion.rotations[f][0] * Vec3::Z).with_y(0.0).normalize();
    let outs: Vec<_> = p.phases.iter().filter(|ph| ph.kind == PhaseKind::Out).collect();
    let turned = |r: &std::ops::Range<usize>| {
        (r.start + 1..r.end).map(|f| heading(f).angle_between(heading(f - 1))).sum::<f32>()
    };
    let big = outs
        .iter()
        .find(|ph| turned(&ph.frames) > 150f32.to_radians())
        .expect("the demo turns round after its grab");
    let fastest = (big.frames.start + 1..big.frames.end)
        .map(|f| heading(f).angle_between(heading(f - 1)))
        .fold(0.0, f32::max);
    assert!(fastest < 5f32.to_radians(), "turns {:.1}° in one frame", fastest.to_degrees());
}
