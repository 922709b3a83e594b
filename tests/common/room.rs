//! Rooms furnished with the Kenney furniture kit (`tests/fixtures/kenney`, CC0), written as
//! OBJ + sidecar: a small fixed one for the navigation tests and a large generated one, on
//! which the walking metrics are measured on paths nobody tuned on.
#![allow(dead_code)]

use glam::Vec3;
use std::path::{Path, PathBuf};

/// Builds one OBJ from named parts (kit units, Y up).
#[derive(Default)]
pub struct ObjWriter {
    text: String,
    base: usize,
}

impl ObjWriter {
    /// Add a part: the `v` and `f` lines of `obj`, moved by `offset`, turned 90° if `turn`.
    pub fn add(&mut self, name: &str, obj: &str, offset: Vec3, turn: bool) {
        self.text.push_str(&format!("o {name}\n"));
        let mut n = 0;
        for line in obj.lines() {
            if let Some(rest) = line.strip_prefix("v ") {
                let c: Vec<f32> =
                    rest.split_whitespace().take(3).map(|x| x.parse().unwrap()).collect();
                let (x, z) = if turn { (c[2], -c[0]) } else { (c[0], c[2]) };
                self.text.push_str(&format!(
                    "v {} {} {}\n",
                    x + offset.x,
                    c[1] + offset.y,
                    z + offset.z
                ));
                n += 1;
            } else if let Some(rest) = line.strip_prefix("f ") {
                let idx: Vec<String> = rest
                    .split_whitespace()
                    .map(|t| {
                        (t.split('/').next().unwrap().parse::<usize>().unwrap() + self.base)
                            .to_string()
                    })
                    .collect();
                self.text.push_str(&format!("f {}\n", idx.join(" ")));
            }
        }
        self.base += n;
    }

    /// A box wall from (x0, z0) to (x1, z1), 1.4 kit units high.
    pub fn wall(&mut self, name: &str, x0: f32, z0: f32, x1: f32, z1: f32) {
        let mut t = String::new();
        for (x, y, z) in [
            (x0, 0.0, z0),
            (x1, 0.0, z0),
            (x1, 0.0, z1),
            (x0, 0.0, z1),
            (x0, 1.4, z0),
            (x1, 1.4, z0),
            (x1, 1.4, z1),
            (x0, 1.4, z1),
        ] {
            t.push_str(&format!("v {x} {y} {z}\n"));
        }
        for f in ["1 2 3 4", "5 8 7 6", "1 5 6 2", "2 6 7 3", "3 7 8 4", "4 8 5 1"] {
            t.push_str(&format!("f {f}\n"));
        }
        self.add(name, &t, Vec3::ZERO, false);
    }

    /// A floor and four walls around [−w/2, w/2] × [−d/2, d/2].
    pub fn walled_floor(&mut self, w: f32, d: f32) {
        let (x, z) = (w / 2.0, d / 2.0);
        self.add(
            "Floor_01",
            &format!("v {} 0 {}\nv {x} 0 {}\nv {x} 0 {z}\nv {} 0 {z}\nf 1 4 3 2\n", -x, -z, -z, -x),
            Vec3::ZERO,
            false,
        );
        self.wall("Wall_01", -x - 0.05, -z - 0.05, x + 0.05, -z);
        self.wall("Wall_02", -x - 0.05, z, x + 0.05, z + 0.05);
        self.wall("Wall_03", -x - 0.05, -z, -x, z);
        self.wall("Wall_04", x, -z, x + 0.05, z);
    }

    /// Write `name.obj` and its sidecar (Y up, ×2: the kit's unit is half a metre).
    pub fn write(&self, dir: &Path, name: &str) -> PathBuf {
        let path = dir.join(format!("{name}.obj"));
        std::fs::write(&path, &self.text).unwrap();
        std::fs::write(dir.join(format!("{name}.ron")), "(up: Some(Y), scale: Some(2.0))").unwrap();
        path
    }
}

fn kit(file: &str) -> String {
    // Built into the tests (the crate's root) and into `lab/` (one folder down).
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let dir = [root.join("tests/fixtures/kenney"), root.join("../tests/fixtures/kenney")]
        .into_iter()
        .find(|d| d.is_dir())
        .expect("tests/fixtures/kenney");
    std::fs::read_to_string(dir.join(file)).unwrap()
}

/// An 8 × 6 m room with a partition and a doorway, a dining set, a sofa, a bookcase, a
/// fridge and a desk.
pub fn kenney_room(dir: &Path) -> PathBuf {
    let mut o = ObjWriter::default();
    o.walled_floor(4.0, 3.0);
    o.wall("Wall_05", 0.4, -1.5, 0.45, 0.5);
    o.add("Table_01", &kit("table.obj"), Vec3::new(-0.9, 0.0, 0.0), false);
    o.add("Chair_01", &kit("chair.obj"), Vec3::new(-0.9, 0.0, -0.45), false);
    o.add("Chair_02", &kit("chair.obj"), Vec3::new(-0.9, 0.0, 0.45), false);
    o.add("LoungeSofa_01", &kit("loungeSofa.obj"), Vec3::new(1.2, 0.0, 1.25), false);
    o.add("BookcaseClosed_01", &kit("bookcaseClosed.obj"), Vec3::new(1.2, 0.0, -1.35), false);
    o.add("KitchenFridge_01", &kit("kitchenFridge.obj"), Vec3::new(-1.8, 0.0, -1.25), true);
    o.add("Desk_01", &kit("desk.obj"), Vec3::new(1.6, 0.0, -0.2), true);
    o.write(dir, "kenney_room")
}

/// A 20 × 14 m hall with furniture on a jittered 5 × 3 grid of 4 × 4.7 m cells, chosen, moved
/// and turned by `seed` (an xorshift stream, so the same seed gives the same hall).
pub fn large_room(dir: &Path, seed: u64) -> PathBuf {
    let mut rng = seed.max(1);
    let mut uniform = move || {
        rng ^= rng << 13;
        rng ^= rng >> 7;
        rng ^= rng << 17;
        (rng >> 11) as f32 / (1u64 << 53) as f32
    };
    let pieces = [
        ("Table", "table.obj"),
        ("Chair", "chair.obj"),
        ("LoungeSofa", "loungeSofa.obj"),
        ("BookcaseClosed", "bookcaseClosed.obj"),
        ("KitchenFridge", "kitchenFridge.obj"),
        ("Desk", "desk.obj"),
    ];
    let mut o = ObjWriter::default();
    o.walled_floor(10.0, 7.0);
    let mut count = [0usize; 6];
    for row in 0..3 {
        for col in 0..5 {
            let k = (uniform() * pieces.len() as f32) as usize % pieces.len();
            count[k] += 1;
            let centre = Vec3::new(
                -4.0 + 2.0 * col as f32 + (uniform() - 0.5) * 0.6,
                0.0,
                -2.33 + 2.33 * row as f32 + (uniform() - 0.5) * 0.6,
            );
            o.add(
                &format!("{}_{:02}", pieces[k].0, count[k]),
                &kit(pieces[k].1),
                centre,
                uniform() < 0.5,
            );
        }
    }
    o.write(dir, "large_room")
}
