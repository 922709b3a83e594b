//! Scripts that name their scene, `use` other files, define aliases and actions, and scene
//! sidecars that rename, relabel and exclude objects.

use crate::common;
use common::*;
use std::path::PathBuf;

fn dir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("choreo-files-{}-{name}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn house_obj() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("assets/scenes/small_house/small_house.obj")
}

#[test]
fn a_scene_statement_loads_the_file_relative_to_the_script_with_its_up_axis() {
    let d = dir("scene");
    std::fs::copy(house_obj(), d.join("flat.obj")).unwrap();
    let script = d.join("s.choreo");
    std::fs::write(&script, "scene \"flat.obj\" up z\nwalk_to sofa\n").unwrap();
    let out = compile_at(&script);
    assert!(!out.has_errors(), "{:?}", out.diagnostics);
    let plan = out.plan.unwrap();
    assert_eq!(plan.scene.up, "z");
    assert!(plan.scene.name.ends_with("flat.obj"));
    assert_eq!(walks(&plan)[0].target.as_deref(), Some("SofaC_01_001"));
}

#[test]
fn the_command_line_scene_and_up_axis_override_the_script() {
    let d = dir("override");
    std::fs::copy(house_obj(), d.join("house.obj")).unwrap();
    let script = d.join("s.choreo");
    std::fs::write(&script, "scene \"missing.obj\" up y\nwalk_to sofa\n").unwrap();
    let opts = choreo::lang::Options {
        scene: Some(d.join("house.obj")),
        up: Some(choreo::scene::UpAxis::Z),
        ..Default::default()
    };
    let out = common::anchored(choreo::lang::compile_path(&script, &opts));
    assert!(!out.has_errors(), "{:?}", out.diagnostics);
}

#[test]
fn a_missing_scene_file_is_an_error_naming_it() {
    let d = dir("missing");
    let script = d.join("s.choreo");
    std::fs::write(&script, "scene \"nowhere.obj\"\nwalk_to sofa\n").unwrap();
    let out = compile_at(&script);
    let e = &errors(&out)[0];
    assert_eq!(e.code, "E0015");
    assert!(e.message.contains("nowhere.obj"), "{}", e.message);
    assert_eq!(out.sources.slice(e.primary.as_ref().unwrap().span), "scene \"nowhere.obj\"");
}

#[test]
fn used_files_add_actions_and_aliases_that_scripts_call() {
    let d = dir("use");
    std::fs::write(
        d.join("my_actions.choreo"),
        "alias telly = tv\n\
         # Wave at something: the right hand up beside the head.\n\
         action wave at <target: object> {\n  face toward(target.center)\n  right_hand: here + (0.25, 1.75, 0.1)\n  left_foot: here + (-0.1, 0, 0)\n  right_foot: here + (0.1, 0, 0)\n  hold 1.5s\n}\n",
    )
    .unwrap();
    let script = d.join("s.choreo");
    std::fs::write(&script, "use \"my_actions.choreo\"\nwave at telly\n").unwrap();
    let out = compile_at(&script);
    assert!(
        !out.has_errors(),
        "{:?}",
        out.diagnostics.iter().map(|d| d.render(&out.sources, false)).collect::<Vec<_>>()
    );
    let plan = out.plan.unwrap();
    let a = acts(&plan)[0];
    assert_eq!(a.action, "wave at");
    assert!(a.object.as_deref().unwrap().starts_with("TV_"));
    assert_eq!(a.hold, 1.5);
    assert!((a.keypoints["right_hand"][1] - 1.75).abs() < 1e-3);
}

#[test]
fn a_users_action_overrides_the_standard_librarys() {
    let script = "action sit on <seat: object> {\n  pelvis: seat.seat + up * 0.05m\n  left_foot: on_floor(seat.seat_front)\n  right_foot: on_floor(seat.seat_front) + right * 0.2m\n}\nsit on couch";
    let (plan, _) = compile_plan(script);
    let a = acts(&plan)[0];
    assert!((a.keypoints["pelvis"][1] - 0.54).abs() < 0.02, "{:?}", a.keypoints);
}

#[test]
fn a_used_file_with_motion_statements_is_refused() {
    let d = dir("use-motion");
    std::fs::write(d.join("lib.choreo"), "walk_to sofa\n").unwrap();
    let script = d.join("s.choreo");
    std::fs::write(&script, "use \"lib.choreo\"\nwait 1s\n").unwrap();
    let out = compile_at(&script);
    assert_eq!(errors(&out)[0].code, "E0017");
}

#[test]
fn a_use_cycle_is_reported_once() {
    let d = dir("cycle");
    std::fs::write(d.join("a.choreo"), "use \"b.choreo\"\n").unwrap();
    std::fs::write(d.join("b.choreo"), "use \"a.choreo\"\n").unwrap();
    let script = d.join("s.choreo");
    std::fs::write(&script, "use \"a.choreo\"\nwait 1s\n").unwrap();
    let out = compile_at(&script);
    let e = errors(&out);
    assert_eq!(e.len(), 1);
    assert!(e[0].message.contains("uses itself"));
}

#[test]
fn a_sidecar_renames_relabels_and_excludes_objects() {
    let d = dir("sidecar");
    std::fs::copy(house_obj(), d.join("house.obj")).unwrap();
    std::fs::write(
        d.join("house.ron"),
        "(up: Some(Z), rename: {\"SofaC_01_001\": \"big_sofa\"}, relabel: {\"Wardrobe_01_001\": \"shelf\"}, exclude: [\"ShoeRack_*\", \"Carpet_*\"])",
    )
    .unwrap();
    let scene = choreo::scene::load::load_path(&d.join("house.obj"), None).unwrap();
    assert!(scene.object("big_sofa").is_some() && scene.object("SofaC_01_001").is_none());
    assert_eq!(scene.objects[scene.object("Wardrobe_01_001").unwrap()].category, "shelf");
    assert!(scene.object("ShoeRack_01_001").is_none());
    let script = d.join("s.choreo");
    std::fs::write(&script, "scene \"house.obj\"\nwalk_to shelf\nsit on big_sofa\n").unwrap();
    let out = compile_at(&script);
    let plan = out.plan.unwrap();
    assert_eq!(walks(&plan)[0].target.as_deref(), Some("Wardrobe_01_001"));
    assert_eq!(acts(&plan)[0].object.as_deref(), Some("big_sofa"));
}

#[test]
fn a_broken_sidecar_is_an_error_naming_the_file() {
    let d = dir("bad-sidecar");
    std::fs::copy(house_obj(), d.join("house.obj")).unwrap();
    std::fs::write(d.join("house.ron"), "(up: Some(W))").unwrap();
    let err = choreo::scene::load::load_path(&d.join("house.obj"), None).unwrap_err().to_string();
    assert!(err.contains("house.ron"), "{err}");
}

#[test]
fn y_up_scenes_need_no_conversion() {
    // The same house rotated into Y-up by hand: (x, y, z) → (x, z, -y).
    let d = dir("yup");
    let text = std::fs::read_to_string(house_obj()).unwrap();
    let rotated: String = text
        .lines()
        .map(|l| match l.strip_prefix("v ") {
            Some(rest) => {
                let c: Vec<f32> = rest.split_whitespace().map(|x| x.parse().unwrap()).collect();
                format!("v {} {} {}\n", c[0], c[2], -c[1])
            }
            None => format!("{l}\n"),
        })
        .collect();
    std::fs::write(d.join("house_y.obj"), rotated).unwrap();
    let script = d.join("s.choreo");
    std::fs::write(&script, "scene \"house_y.obj\"\nstart at (3, 0.5)\nsit on couch\n").unwrap();
    let out = compile_at(&script);
    assert!(
        out.diagnostics.iter().all(|d| d.code != "W0001"),
        "a Y-up file read as Y-up gets no warning"
    );
    let y = out.plan.unwrap();
    let (z, _) = compile_plan("start at (3, -0.5)\nsit on couch");
    assert_eq!(acts(&y)[0].keypoints, acts(&z)[0].keypoints, "the same motion either way");
}
