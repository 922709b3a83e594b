//! The `choreo` binary: exit codes, output streams and files, as scripts and editors see them.

use std::path::PathBuf;
use std::process::{Command, Output};

fn choreo(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_choreo"))
        .args(args)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .unwrap()
}

fn text(b: &[u8]) -> String {
    String::from_utf8_lossy(b).into_owned()
}

fn temp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("choreo-cli-{}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d.join(name)
}

#[test]
fn check_is_silent_and_succeeds_on_a_clean_script() {
    let out = choreo(&["check", "scripts/demo.choreo"]);
    assert!(out.status.success(), "{}", text(&out.stderr));
    assert!(out.stdout.is_empty());
}

#[test]
fn check_fails_with_the_diagnostic_on_a_bad_script() {
    let script = temp("bad.choreo");
    std::fs::write(&script, "walk_to shlef\n").unwrap();
    let out = choreo(&["check", script.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(1));
    let err = text(&out.stderr);
    assert!(
        err.contains("E0002")
            && err.contains("did you mean `shelf`")
            && err.contains("bad.choreo:1:9"),
        "{err}"
    );
}

#[test]
fn check_speaks_json_for_editors() {
    let script = temp("bad_json.choreo");
    std::fs::write(&script, "walk_to shelf\ngrab at 3s\n").unwrap();
    let out = choreo(&["check", script.to_str().unwrap(), "--format", "json"]);
    assert_eq!(out.status.code(), Some(1));
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).expect("JSON on stdout");
    let d = &v["diagnostics"][0];
    assert_eq!(d["code"], "E0005");
    assert_eq!(d["severity"], "error");
    assert_eq!(d["primary"]["line"], 2);
    assert_eq!(d["primary"]["column"], 9);
    assert!(d["help"].as_str().unwrap().contains("m, cm or mm"));
}

#[test]
fn plan_prints_ron_that_reads_back() {
    let out = choreo(&["plan", "scripts/demo.choreo"]);
    assert!(out.status.success(), "{}", text(&out.stderr));
    let plan = choreo::plan::Plan::from_ron(&text(&out.stdout)).expect("RON plan");
    assert!(plan.steps.len() >= 3);
}

#[test]
fn plan_to_a_file_writes_it_whole_and_not_at_all_on_errors() {
    let good = temp("plan.ron");
    let out = choreo(&["plan", "scripts/demo.choreo", "-o", good.to_str().unwrap()]);
    assert!(out.status.success());
    assert!(choreo::plan::Plan::from_ron(&std::fs::read_to_string(&good).unwrap()).is_ok());

    let script = temp("unreachable.choreo");
    std::fs::write(&script, "walk_to (-6, 5)\n").unwrap();
    let bad = temp("never.ron");
    let out = choreo(&["plan", script.to_str().unwrap(), "-o", bad.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(1));
    assert!(!bad.exists(), "no output file on errors");
}

#[test]
fn plan_reports_each_anchor_pose_and_how_close_it_comes_to_its_keypoints() {
    let out = choreo(&["plan", "scripts/demo.choreo"]);
    assert!(out.status.success(), "{}", text(&out.stderr));
    let err = text(&out.stderr);
    assert!(
        err.contains("line 4 `grab`: anchor pose within") && err.contains("right_hand"),
        "{err}"
    );
    assert!(err.contains("line 5 `sit on`: anchor pose within") && err.contains("pelvis"), "{err}");
    assert!(text(&out.stdout).contains("anchor: Some(Anchor("), "the RON carries the pose");
}

#[test]
fn keypoints_no_natural_pose_meets_stop_run_with_a_diagnostic_and_no_file() {
    let script = temp("reach_floor.choreo");
    std::fs::write(&script, "pose at (3.0, -0.5) {\n  pelvis: here + (0, 0.90, 0)\n  right_hand: here + (-0.1, 0, 0.3)\n  left_foot: here + (0.11, 0, 0)\n  right_foot: here + (-0.11, 0, 0)\n}\n").unwrap();
    let target = temp("reach_floor.usda");
    let out = choreo(&["run", script.to_str().unwrap(), "-o", target.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(1));
    let err = text(&out.stderr);
    assert!(
        err.contains("E0008")
            && err.contains("cannot be posed")
            && err.contains("reach_floor.choreo:1:1"),
        "{err}"
    );
    assert!(!target.exists());
}

#[test]
fn an_action_out_of_reach_stops_run_with_a_diagnostic_and_no_file() {
    let script = temp("too_high.choreo");
    std::fs::write(&script, "walk_to wardrobe\ngrab at 2.6m\n").unwrap();
    let target = temp("too_high.usda");
    let out = choreo(&["run", script.to_str().unwrap(), "-o", target.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(1));
    let err = text(&out.stderr);
    assert!(err.contains("E0007") && err.contains("too_high.choreo:2:1"), "{err}");
    assert!(!target.exists());
}

#[test]
fn scene_lists_objects_categories_and_what_they_afford() {
    let out = choreo(&["scene"]);
    assert!(out.status.success());
    let s = text(&out.stdout);
    assert!(
        s.contains("SofaC_01_001") && s.contains("sofa") && s.contains("sit at 0.49 m (backrest)"),
        "{s}"
    );
    assert!(s.contains("walkable floor"));
}

#[test]
fn a_missing_script_is_an_error_naming_it() {
    let out = choreo(&["check", "no/such/script.choreo"]);
    assert_eq!(out.status.code(), Some(1));
    assert!(text(&out.stderr).contains("no/such/script.choreo"));
}

#[test]
fn every_example_script_checks_clean_on_the_default_scene() {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("scripts");
    let mut n = 0;
    for entry in std::fs::read_dir(dir).unwrap() {
        let path = entry.unwrap().path();
        if path.extension().is_some_and(|e| e == "choreo") {
            let out = choreo(&["check", path.to_str().unwrap()]);
            assert!(out.status.success(), "{}: {}", path.display(), text(&out.stderr));
            assert!(
                out.stderr.is_empty(),
                "{}: no warnings either: {}",
                path.display(),
                text(&out.stderr)
            );
            n += 1;
        }
    }
    assert!(n >= 4);
}

#[test]
fn a_two_hundred_statement_script_compiles_clean() {
    let t = std::time::Instant::now();
    let out = choreo(&["plan", "tests/fixtures/two_hundred.choreo"]);
    assert!(out.status.success(), "{}", text(&out.stderr));
    // Measured ≈2.7 s (hyperfine, see the README; nearly all of it the anchor poses of its 138
    // actions); the bound only catches a regression by an order of magnitude on a loaded
    // machine running the other tests.
    let took = t.elapsed().as_secs_f64();
    assert!(took < 30.0, "{took:.1} s");
}

#[test]
fn bench_walknet_reports_time_per_frame_and_flops() {
    let out = choreo(&["bench", "walknet", "--size", "tiny", "--seconds", "1"]);
    assert!(out.status.success(), "{}", text(&out.stderr));
    let s = text(&out.stdout);
    assert!(
        s.contains("ms/frame") && s.contains("real-time") && s.contains("MFLOP per call"),
        "{s}"
    );
}

#[test]
fn eval_measures_a_clip_as_a_table_or_json() {
    let out = choreo(&[
        "eval",
        "tests/fixtures/mocap/bandai/dataset-2_walk_normal_013.bvh.gz",
        "--format",
        "json",
    ]);
    assert!(out.status.success(), "{}", text(&out.stderr));
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert!(v["foot_skate_vertex"].as_f64().unwrap() < 1.0);
    let out = choreo(&["eval", "no/such.usda"]);
    assert_eq!(out.status.code(), Some(1));
    assert!(text(&out.stderr).contains("no/such.usda"));
}

#[test]
fn eval_of_a_script_with_actions_measures_its_walks_and_its_transitions() {
    let script = temp("eval-act.choreo");
    std::fs::write(&script, "walk_to wardrobe\ngrab at 1.2m\nwalk_to fridge\n").unwrap();
    let out = choreo(&["eval", script.to_str().unwrap(), "--format", "json"]);
    assert!(out.status.success(), "{}", text(&out.stderr));
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let lines: Vec<u64> =
        v["walks"].as_array().unwrap().iter().map(|w| w["line"].as_u64().unwrap()).collect();
    assert_eq!(lines.first(), Some(&1), "{v}");
    assert_eq!(lines.last(), Some(&3), "{v}");
    // Into the grab, out of it into walking: two transitions of 59 infilled frames and more.
    assert!(v["transitions"]["frames"].as_u64().unwrap() >= 2 * 59, "{v}");
    assert!(v["transitions"]["foot_skate_joint"].as_f64().unwrap() < 1.1, "{v}");
    assert!(v["metrics"]["final_goal_error"].as_f64().unwrap() < 0.3, "{v}");
}

#[test]
fn eval_runs_a_walk_script_and_measures_it_against_its_plan() {
    let script = temp("eval-walk.choreo");
    std::fs::write(&script, "walk_to sofa\n").unwrap();
    let out = choreo(&["eval", script.to_str().unwrap(), "--format", "json"]);
    assert!(out.status.success(), "{}", text(&out.stderr));
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let walks = v["walks"].as_array().unwrap();
    assert_eq!(walks.len(), 1);
    assert_eq!(walks[0]["line"], 1);
    assert!(walks[0]["goal_error"].as_f64().unwrap() < 0.3, "{v}");
    assert!(v["metrics"]["path_deviation_mean"].as_f64().unwrap() < 0.3, "{v}");
    assert!(v["metrics"]["penetrating_frames"].is_u64());
    // The network's own frames, without the passes, are measured too.
    let raw = choreo(&["eval", script.to_str().unwrap(), "--no-foot-lock", "--smoothing", "0"]);
    assert!(raw.status.success(), "{}", text(&raw.stderr));
    assert!(text(&raw.stdout).contains("foot skate (toe vertex)"));
}

#[test]
fn check_without_anchors_skips_the_poses_and_plan_without_anchors_has_none() {
    // The same script as above: only the anchor stage refuses it.
    let script = temp("reach_floor_no_anchors.choreo");
    std::fs::write(&script, "pose at (3.0, -0.5) {\n  pelvis: here + (0, 0.90, 0)\n  right_hand: here + (-0.1, 0, 0.3)\n  left_foot: here + (0.11, 0, 0)\n  right_foot: here + (-0.11, 0, 0)\n}\n").unwrap();
    let with = choreo(&["check", script.to_str().unwrap()]);
    assert_eq!(with.status.code(), Some(1), "{}", text(&with.stderr));
    let without = choreo(&["check", "--no-anchors", script.to_str().unwrap()]);
    assert!(without.status.success(), "{}", text(&without.stderr));
    let plan = choreo(&["plan", "--no-anchors", "scripts/demo.choreo"]);
    assert!(plan.status.success(), "{}", text(&plan.stderr));
    let ron = text(&plan.stdout);
    assert!(ron.contains("keypoints") && !ron.contains("anchor"), "{ron}");
    let anchored = text(&choreo(&["plan", "scripts/demo.choreo"]).stdout);
    assert!(anchored.contains("anchor: Some"), "{anchored}");
}

#[test]
fn engine_prints_the_parameters_an_engine_file_and_flags_give() {
    let file = temp("engine.ron");
    std::fs::write(&file, "(passes: (sidestep: None), walk: (lookahead: 1.2))").unwrap();
    let out = choreo(&["engine", "--engine", file.to_str().unwrap(), "--no-swing-lift"]);
    assert!(out.status.success(), "{}", text(&out.stderr));
    let printed = text(&out.stdout);
    let params: choreo::engine::run::EngineParams = ron::from_str(&printed).unwrap();
    assert_eq!(params.walk.lookahead, 1.2);
    assert_eq!(params.passes.sidestep, None);
    assert!(!params.passes.foot_lock.unwrap().swing_lift);
    // What is not named keeps its default.
    let defaults = choreo::engine::run::EngineParams::default();
    assert_eq!(params.passes.smoothing, defaults.passes.smoothing);
    assert_eq!(params.walk.switch_radius, defaults.walk.switch_radius);
}

#[test]
fn a_misspelt_engine_file_is_an_error_naming_the_file_and_the_field_before_any_work() {
    let file = temp("misspelt.ron");
    std::fs::write(&file, "(passes: (sidstep: None))").unwrap();
    let target = temp("misspelt.usda");
    let out = choreo(&[
        "run",
        "scripts/demo.choreo",
        "--engine",
        file.to_str().unwrap(),
        "-o",
        target.to_str().unwrap(),
    ]);
    assert_eq!(out.status.code(), Some(1));
    let err = text(&out.stderr);
    assert!(err.contains("misspelt.ron") && err.contains("sidstep"), "{err}");
    assert!(!err.contains("compiled:"), "the script was compiled first: {err}");
    assert!(!target.exists());
}
