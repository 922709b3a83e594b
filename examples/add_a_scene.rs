//! Bring your own scene: an OBJ file in metres with one `o` per object, its objects named as
//! the file names them. Here a 6 × 6 m room with a sofa and a bookcase, written as OBJ text,
//! loaded Y-up, listed, and a script compiled against it.
//!
//! `cargo run --release --example add_a_scene`

use choreo::lang::{self, Options};
use choreo::scene::UpAxis;
use std::fmt::Write;

/// An axis-aligned box as OBJ vertices and faces, its vertices numbered from `base`.
fn cuboid(obj: &mut String, name: &str, min: [f32; 3], max: [f32; 3], base: usize) -> usize {
    let _ = writeln!(obj, "o {name}");
    for i in 0..8 {
        let p = [
            if i & 1 == 0 { min[0] } else { max[0] },
            if i & 2 == 0 { min[1] } else { max[1] },
            if i & 4 == 0 { min[2] } else { max[2] },
        ];
        let _ = writeln!(obj, "v {} {} {}", p[0], p[1], p[2]);
    }
    for f in [[0, 2, 3, 1], [4, 5, 7, 6], [0, 1, 5, 4], [2, 6, 7, 3], [0, 4, 6, 2], [1, 3, 7, 5]] {
        let _ = writeln!(obj, "f {} {} {} {}", base + f[0], base + f[1], base + f[2], base + f[3]);
    }
    base + 8
}

fn main() {
    let dir = std::env::temp_dir().join(format!("choreo-add-a-scene-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("a temporary folder");
    let mut obj = String::new();
    let mut next = 1;
    next = cuboid(&mut obj, "floor", [-3.0, -0.02, -3.0], [3.0, 0.0, 3.0], next);
    next = cuboid(&mut obj, "SM_Sofa_01", [-1.0, 0.0, 1.8], [1.0, 0.45, 2.7], next);
    cuboid(&mut obj, "bookcase_tall", [1.8, 0.0, -2.9], [2.8, 1.9, -2.5], next);
    let path = dir.join("room.obj");
    std::fs::write(&path, obj).expect("the scene file");

    // What a script can name there (`choreo scene room.obj --up y`).
    let scene =
        choreo::scene::load::load_path(&path, Some(UpAxis::Y)).unwrap_or_else(|e| panic!("{e}"));
    for o in &scene.objects {
        println!("{:<16} {:<10} {:?}", o.instance, o.category, o.aabb);
    }

    let script = "walk_to bookcase\nwalk_to sofa\n";
    let opts = Options { scene: Some(path), up: Some(UpAxis::Y), ..Default::default() };
    let out = lang::compile_source("room.choreo", script.to_string(), None, &opts);
    eprint!("{}", out.render_report(false));
    if let Some(plan) = &out.plan {
        println!("{}", plan.summary());
    }
    let _ = std::fs::remove_dir_all(&dir);
}
