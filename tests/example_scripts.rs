//! The example choreographies in `scripts/` run with the shipped models, as a user runs them
//! (`choreo run SCRIPT -o OUT.usda`), into USD that validates; and in what comes back from the
//! file, every action reaches its keypoints: there is a frame where each keypoint of its anchor
//! is within 5 cm (a seated pelvis within 10 cm). `scripts/tour.choreo`, walks only, is
//! tests/walk_engine.rs's.

use crate::usd;
use choreo::body::Skeleton;
use choreo::ik::standing_height;
use choreo::lang::compile::{Options, compile_path};
use choreo::plan::Step;
use glam::Vec3;
use std::path::Path;

fn runs_and_reaches_every_action(name: &str) {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let script = root.join("scripts").join(format!("{name}.choreo"));
    let dir = std::env::temp_dir().join(format!("choreo-examples-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let out = dir.join(format!("{name}.usda"));
    let r = std::process::Command::new(env!("CARGO_BIN_EXE_choreo"))
        .args(["run", script.to_str().unwrap(), "-o", out.to_str().unwrap()])
        .output()
        .unwrap();
    assert!(r.status.success(), "{name}: {}", String::from_utf8_lossy(&r.stderr));
    let (ok, report) = usd::validate(&out, None);
    assert!(ok, "{name}: {report}");

    let plan = crate::common::anchored(compile_path(&script, &Options::default()))
        .plan
        .expect("the script compiles");
    let m = choreo::data::usda::load(&out).unwrap();
    let positions = m.positions(Skeleton::get());
    for step in &plan.steps {
        let Step::Act(a) = step else { continue };
        let limit =
            |joint: &str| if joint == "pelvis" && a.action == "sit on" { 0.10 } else { 0.05 };
        let worst = |f: usize| {
            a.keypoints
                .iter()
                .map(|(joint, kp)| {
                    let j = choreo::body::joints::joint_index(joint).unwrap();
                    let want = Vec3::from_array(*kp) + Vec3::Y * standing_height(j);
                    positions[f][j].distance(want) / limit(joint)
                })
                .fold(0.0, f32::max)
        };
        let best = (0..positions.len()).map(worst).fold(f32::MAX, f32::min);
        assert!(
            best <= 1.0,
            "{name} line {} `{}`: no frame reaches its keypoints (closest at {best:.2}× the limit)",
            a.line,
            a.action
        );
    }
    let _ = std::fs::remove_file(&out);
}

#[test]
fn the_demo_walks_to_the_shelf_grabs_and_sits_on_the_couch() {
    runs_and_reaches_every_action("demo");
}

#[test]
fn grabbing_at_three_heights_chains_the_grabs_at_one_place() {
    runs_and_reaches_every_action("grab_three_heights");
}

#[test]
fn the_long_chain_of_actions_across_the_house_runs_through() {
    runs_and_reaches_every_action("long_chain");
}

#[test]
fn the_three_minute_afternoon_runs_through() {
    runs_and_reaches_every_action("afternoon");
}
