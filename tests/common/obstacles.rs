//! A real walk and a floor with one obstacle on it, for the tests of the clearance passes.

use choreo::body::Skeleton;
use choreo::engine::walk::place_seed;
use choreo::motion::Motion;
use choreo::nav::{Grid, NavConfig};
use glam::Vec3;
use std::path::Path;

/// The walking grid of a 12 × 12 m floor with one block on it, `height` tall, over the
/// quadrilateral `base` (on the floor, corners in order).
pub fn floor_with_block(base: [Vec3; 4], height: f32) -> Grid {
    let mut obj = String::from(
        "o floor\nv -6 0 -6\nv 6 0 -6\nv 6 0 6\nv -6 0 6\nf 1 3 2\nf 1 4 3\no block\n",
    );
    for y in [0.0, height] {
        for v in base {
            obj += &format!("v {} {} {}\n", v.x, y, v.z);
        }
    }
    obj += "f 5 6 7\nf 5 7 8\nf 9 11 10\nf 9 12 11\nf 5 9 10\nf 5 10 6\nf 6 10 11\nf 6 11 7\nf 7 11 12\nf 7 12 8\nf 8 12 9\nf 8 9 5\n";
    let scene = choreo::scene::load::load_bytes("block.obj", obj.as_bytes(), None, None).unwrap();
    Grid::build(&scene, NavConfig::default())
}

/// Four seconds of real walking (the Bandai fixture), ending at z = 4 facing +Z.
pub fn four_seconds_of_walking() -> Motion {
    let clip = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/fixtures/mocap/bandai/dataset-2_walk_normal_013.bvh.gz");
    let m = choreo::data::load_motion(&clip, false).unwrap().motion;
    let n = m.len().min(120);
    let m = Motion { fps: m.fps, root: m.root[..n].to_vec(), rotations: m.rotations[..n].to_vec() };
    place_seed(&m, Vec3::new(0.0, 0.0, 4.0), Vec3::Z)
}

/// Frames with any joint of the body inside the grid's geometry.
pub fn frames_inside(m: &Motion, grid: &Grid) -> usize {
    m.positions(Skeleton::get()).iter().filter(|p| p.iter().any(|j| grid.is_inside(*j))).count()
}
