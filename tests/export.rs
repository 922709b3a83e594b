//! Motion out: USD that usd-core validates and whose joints sit where choreo's FK puts them,
//! BVH that choreo's own importer reads back to the same joint positions, and clear errors
//! for bad clips. The fixtures are real clips (tests/fixtures/mocap, with their licences).

use crate::usd;
use choreo::body::Skeleton;
use choreo::body::mesh::BodyMesh;
use choreo::export::{self, Take};
use std::path::{Path, PathBuf};
use std::process::Command;
use usd::validate;

fn fixture(p: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/fixtures/mocap").join(p)
}

fn temp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("choreo-export-{}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d.join(name)
}

fn joints_json(motion: &choreo::motion::Motion, path: &Path) {
    let skel = Skeleton::get();
    let frames: Vec<Vec<[f32; 3]>> =
        motion.positions(skel).iter().map(|f| f.iter().map(|p| p.to_array()).collect()).collect();
    std::fs::write(path, serde_json::json!({ "positions": frames }).to_string()).unwrap();
}

#[test]
fn a_bandai_walk_converts_to_usd_that_validates_with_joints_where_our_fk_puts_them() {
    let r = choreo::data::load_motion(&fixture("bandai/dataset-2_walk_normal_013.bvh.gz"), false)
        .unwrap();
    assert_eq!(r.motion.fps, 30.0);
    let usd = temp("walk.usda");
    let take =
        Take { motion: &r.motion, mesh: Some(BodyMesh::get()), scene: None, doc: "test".into() };
    std::fs::write(&usd, export::usd::write(&take)).unwrap();
    let j = temp("walk_joints.json");
    joints_json(&r.motion, &j);
    let (ok, msg) = validate(&usd, Some(&j));
    assert!(ok, "{msg}");
}

#[test]
fn usd_with_a_scene_carries_the_scene_geometry_and_still_validates() {
    let r = choreo::data::load_motion(&fixture("cmu/69_73_30fps.bvh.gz"), false).unwrap();
    let scene = choreo::scene::embedded::small_house(None).unwrap();
    let usd = temp("cmu_in_house.usda");
    let take = Take {
        motion: &r.motion,
        mesh: Some(BodyMesh::get()),
        scene: Some(&scene),
        doc: "test".into(),
    };
    let text = export::usd::write(&take);
    assert!(text.contains("def Xform \"Scene\"") && text.contains("def Mesh \"SofaC_01_001\""));
    std::fs::write(&usd, text).unwrap();
    let (ok, msg) = validate(&usd, None);
    assert!(ok, "{msg}");
}

#[test]
fn the_validator_catches_what_usd_validators_miss() {
    let r = choreo::data::load_motion(&fixture("bandai/dataset-2_walk_normal_013.bvh.gz"), false)
        .unwrap();
    let take =
        Take { motion: &r.motion, mesh: Some(BodyMesh::get()), scene: None, doc: "test".into() };
    let good = export::usd::write(&take);
    let broken = [
        good.replace("quatf[] rotations", "float4[] rotations"),
        good.replacen(
            "int[] primvars:skel:jointIndices = [",
            "int[] primvars:skel:jointIndices = [31, ",
            1,
        )
        .replacen(", 0, ", ", ", 1),
        good.replace("upAxis = \"Y\"", "upAxis = \"Z\""),
    ];
    for (k, text) in broken.iter().enumerate() {
        let p = temp(&format!("broken{k}.usda"));
        std::fs::write(&p, text).unwrap();
        assert!(!validate(&p, None).0, "broken file {k} passed validation");
    }
}

#[test]
fn bvh_export_reads_back_to_the_same_joint_positions() {
    let skel = Skeleton::get();
    for clip in [
        "bandai/dataset-2_walk_normal_013.bvh.gz",
        "cmu/69_73_30fps.bvh.gz",
        "hdm05/HDM_mm_grabHighR_018_120.amc.gz",
    ] {
        let r = choreo::data::load_motion(&fixture(clip), false).unwrap();
        let take = Take { motion: &r.motion, mesh: None, scene: None, doc: String::new() };
        let text = export::bvh::write(&take);
        let back = choreo::data::bvh::Bvh::parse("export.bvh", &text).unwrap();
        assert_eq!(back.frames.len(), r.motion.len());
        assert!((back.fps() - 30.0).abs() < 1e-3);
        let order = export::bvh::depth_first();
        let mut worst: f32 = 0.0;
        for f in 0..r.motion.len() {
            let ours = r.motion.pose(skel, f).positions;
            let (theirs, _) = back.world(f);
            for (k, &j) in order.iter().enumerate() {
                worst = worst.max(ours[j].distance(theirs[k]));
            }
        }
        assert!(worst < 1e-3, "{clip}: BVH round trip differs by {:.3} mm", worst * 1e3);
    }
}

#[test]
fn convert_writes_usd_and_bvh_and_nothing_on_bad_input() {
    let bin = env!("CARGO_BIN_EXE_choreo");
    let clip = fixture("bandai/dataset-2_walk_normal_013.bvh.gz");
    for ext in ["usda", "bvh"] {
        let out = temp(&format!("converted.{ext}"));
        let r = Command::new(bin)
            .args(["convert", clip.to_str().unwrap(), "-o", out.to_str().unwrap()])
            .output()
            .unwrap();
        assert!(r.status.success(), "{}", String::from_utf8_lossy(&r.stderr));
        assert!(out.exists());
    }
    let text = choreo::data::read::text(&clip).unwrap();
    let lines: Vec<&str> = text.lines().collect();
    let motion_at = lines.iter().position(|l| l.starts_with("MOTION")).unwrap();
    let cases = [
        ("truncated", lines[..lines.len() - 5].join("\n"), "truncated"),
        (
            "channels",
            {
                let mut v: Vec<String> = lines.iter().map(|s| s.to_string()).collect();
                v[motion_at + 5] = lines[motion_at + 5].rsplit_once(' ').unwrap().0.to_string();
                v.join("\n")
            },
            "channels",
        ),
        (
            "nan",
            {
                let mut v: Vec<String> = lines.iter().map(|s| s.to_string()).collect();
                v[motion_at + 4] = v[motion_at + 4].replacen(' ', " nan ", 1);
                v.join("\n")
            },
            "not a finite number",
        ),
        (
            "empty",
            {
                let mut v: Vec<String> =
                    lines[..motion_at + 3].iter().map(|s| s.to_string()).collect();
                v[motion_at + 1] = "Frames: 0".into();
                v.join("\n")
            },
            "at least one",
        ),
        (
            "unknown joints",
            text.replace("Hips", "Pelvis_Bone").replace("UpperLeg_L", "Thigh_Left"),
            "no joint map fits",
        ),
    ];
    for (what, body, expect) in cases {
        let bad = temp(&format!("bad_{}.bvh", what.replace(' ', "_")));
        std::fs::write(&bad, body).unwrap();
        let out = temp(&format!("bad_{}.usda", what.replace(' ', "_")));
        let r = Command::new(bin)
            .args(["convert", bad.to_str().unwrap(), "-o", out.to_str().unwrap()])
            .output()
            .unwrap();
        let err = String::from_utf8_lossy(&r.stderr);
        assert_eq!(r.status.code(), Some(1), "{what}: {err}");
        assert!(
            err.contains(bad.file_name().unwrap().to_str().unwrap()) && err.contains(expect),
            "{what}: {err}"
        );
        assert!(!out.exists(), "{what}: no output on errors");
    }
}

#[test]
fn an_hdm05_grab_high_clip_converts_from_asf_amc_and_reaches_up() {
    let r = choreo::data::load_motion(&fixture("hdm05/HDM_mm_grabHighR_018_120.amc.gz"), false)
        .unwrap();
    assert_eq!(r.motion.fps, 30.0, "120 fps resampled to 30");
    let skel = Skeleton::get();
    let pos = r.motion.positions(skel);
    let top = pos.iter().map(|p| p[23].y).fold(0.0, f32::max);
    let start = pos[0][23].y;
    assert!(top > start + 0.5, "the right hand rises to grab high: {start:.2} → {top:.2} m");
    let toes = pos.iter().map(|p| p[10].y.min(p[11].y)).fold(f32::MAX, f32::min);
    assert!((-0.02..0.06).contains(&toes), "feet on the floor: lowest toe {toes:.3} m");
    let usd = temp("grab.usda");
    std::fs::write(
        &usd,
        export::usd::write(&Take {
            motion: &r.motion,
            mesh: Some(BodyMesh::get()),
            scene: None,
            doc: "grab".into(),
        }),
    )
    .unwrap();
    let j = temp("grab_joints.json");
    joints_json(&r.motion, &j);
    let (ok, msg) = validate(&usd, Some(&j));
    assert!(ok, "{msg}");
}

#[test]
fn a_walk_faces_the_way_it_goes_and_keeps_its_feet_on_the_floor() {
    let skel = Skeleton::get();
    for clip in ["bandai/dataset-2_walk_normal_013.bvh.gz", "cmu/69_73_30fps.bvh.gz"] {
        let r = choreo::data::load_motion(&fixture(clip), false).unwrap();
        let m = &r.motion;
        let (a, b) = (m.root[0], m.root[m.len() / 3]);
        let travel = (b - a).with_y(0.0).normalize();
        let facing = (m.rotations[0][0] * glam::Vec3::Z).with_y(0.0).normalize();
        assert!(travel.dot(facing) > 0.7, "{clip}: walks where it faces ({travel} vs {facing})");
        // Left joints are on the body's left: +X when facing +Z, i.e. facing × up points right.
        let p = m.pose(skel, 0).positions;
        let right = facing.cross(glam::Vec3::Y);
        assert!((p[2] - p[1]).dot(right) > 0.1, "{clip}: the right hip is on the right");
        let lowest =
            m.positions(skel).iter().map(|q| q[10].y.min(q[11].y)).fold(f32::MAX, f32::min);
        assert!((-0.02..0.06).contains(&lowest), "{clip}: lowest toe {lowest:.3} m");
    }
}

#[test]
fn smpl_npz_export_reads_back_to_the_same_joint_positions() {
    let skel = Skeleton::get();
    let r = choreo::data::load_motion(&fixture("bandai/dataset-2_walk_normal_013.bvh.gz"), false)
        .unwrap();
    let p = temp("walk.npz");
    std::fs::write(
        &p,
        export::smpl::write(&Take {
            motion: &r.motion,
            mesh: None,
            scene: None,
            doc: String::new(),
        }),
    )
    .unwrap();
    let entries = choreo::npz::read(&std::fs::read(&p).unwrap()).unwrap();
    for key in ["poses", "trans", "betas", "gender", "mocap_framerate"] {
        assert!(entries.contains_key(key), "{key}");
    }
    let back = choreo::data::load_motion(&p, false).unwrap().motion;
    assert_eq!(back.len(), r.motion.len());
    let worst = (0..back.len())
        .flat_map(|f| {
            let (a, b) = (r.motion.pose(skel, f).positions, back.pose(skel, f).positions);
            (0..24).map(move |j| a[j].distance(b[j]))
        })
        .fold(0.0, f32::max);
    assert!(worst < 1e-3, "{:.3} mm", worst * 1e3);
}

#[test]
fn an_amass_style_smplh_npz_in_z_up_loads_upright_on_the_floor_at_30_fps() {
    use choreo::npz::{Array, Entry};
    // 2 s at 120 fps: SMPL-H width (156), Z up, the pelvis 0.95 m up, a slow turn.
    let n = 240;
    let mut poses = vec![0.0f64; n * 156];
    let mut trans = vec![0.0f64; n * 3];
    for i in 0..n {
        let t = i as f64 / 120.0;
        // Root: stand up in Z-up (+90° about X), turning slowly about the vertical.
        let q = glam::Quat::from_rotation_z(0.3 * t as f32)
            * glam::Quat::from_rotation_x(std::f32::consts::FRAC_PI_2);
        let aa = q.to_scaled_axis();
        poses[i * 156..i * 156 + 3].copy_from_slice(&[aa.x as f64, aa.y as f64, aa.z as f64]);
        poses[i * 156 + 4 * 3] = 0.3 * (t * 3.0).sin(); // left knee swings
        trans[i * 3..i * 3 + 3].copy_from_slice(&[0.1 * t, 0.0, 0.95]);
    }
    let bytes = choreo::npz::write(&[
        ("poses", Entry::Array(Array::new(vec![n, 156], poses))),
        ("trans", Entry::Array(Array::new(vec![n, 3], trans))),
        ("mocap_framerate", Entry::Array(Array::new(vec![], vec![120.0]))),
        ("gender", Entry::Text("female".into())),
    ]);
    let p = temp("amass.npz");
    std::fs::write(&p, bytes).unwrap();
    let m = choreo::data::load_motion(&p, true).unwrap().motion;
    assert_eq!(m.fps, 30.0);
    assert_eq!(m.len(), 60);
    let skel = Skeleton::get();
    let pos = m.positions(skel);
    assert!(pos.iter().all(|p| p[15].y > p[0].y + 0.4), "upright: head above pelvis");
    let lowest = pos.iter().map(|p| p[10].y.min(p[11].y)).fold(f32::MAX, f32::min);
    assert!((lowest - skel.rest[10].y).abs() < 1e-4, "set on the floor");
}

#[test]
fn a_bad_npz_is_an_error_naming_what_is_missing() {
    use choreo::npz::{Array, Entry};
    let p = temp("no_trans.npz");
    std::fs::write(
        &p,
        choreo::npz::write(&[("poses", Entry::Array(Array::new(vec![1, 72], vec![0.0; 72])))]),
    )
    .unwrap();
    let e = choreo::data::load_motion(&p, false).err().unwrap().to_string();
    assert!(e.contains("no_trans.npz") && e.contains("trans"), "{e}");
}
