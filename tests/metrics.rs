//! The motion metrics on real mocap: a real walk has little foot skate on the toe vertex and
//! on the toe joint, the toe vertex touches the floor, and a body pushed through furniture is
//! counted as inside it.

use choreo::eval::{evaluate, right_toe_vertex, vertex_track};
use glam::Vec3;
use std::path::Path;

fn walk() -> choreo::motion::Motion {
    let clip = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/fixtures/mocap/bandai/dataset-2_walk_normal_013.bvh.gz");
    choreo::data::load_motion(&clip, false).unwrap().motion
}

#[test]
fn a_real_walk_scores_like_real_mocap() {
    let m = walk();
    let mesh = choreo::body::mesh::BodyMesh::get();
    let skel = choreo::body::Skeleton::get();
    let toe = vertex_track(&m, mesh, skel, right_toe_vertex(mesh));
    let lowest = toe.iter().map(|p| p.y).fold(f32::MAX, f32::min);
    assert!((-0.03..0.03).contains(&lowest), "the toe vertex reaches the floor: {lowest:.3} m");
    let metrics = evaluate(
        &m,
        0.0,
        Some(&[m.root[0], *m.root.last().unwrap()]),
        Some(*m.root.last().unwrap()),
        None,
    );
    assert!(
        metrics.foot_skate_vertex < 1.0 && metrics.foot_skate_joint < 1.0,
        "{}",
        metrics.table()
    );
    assert_eq!(metrics.final_goal_error, Some(0.0));
    assert!(
        metrics.path_deviation_max.unwrap() < 0.5,
        "walks roughly straight: {}",
        metrics.table()
    );
    assert!(metrics.jitter > 0.0 && metrics.jitter < 200.0, "{}", metrics.table());
}

#[test]
fn a_body_inside_furniture_is_counted() {
    let scene = choreo::scene::embedded::small_house(None).unwrap();
    let grid = choreo::nav::Grid::build(&scene, choreo::nav::NavConfig::default());
    let mut m = walk();
    m.root.truncate(10);
    m.rotations.truncate(10);
    // Put the walk in the middle of the kitchen table.
    let table = scene.objects[scene.object("KitchenTable_01_001").unwrap()].aabb.center();
    let offset = Vec3::new(table.x, 0.0, table.z) - m.root[0].with_y(0.0);
    for r in &mut m.root {
        *r += offset;
    }
    let metrics = evaluate(&m, 0.0, None, None, Some(&grid));
    assert_eq!(metrics.penetrating_frames, Some(10), "{}", metrics.table());
}

#[test]
fn a_usd_file_choreo_wrote_reads_back_to_the_same_motion() {
    let m = walk();
    let take = choreo::export::Take {
        motion: &m,
        mesh: Some(choreo::body::mesh::BodyMesh::get()),
        scene: None,
        doc: String::new(),
    };
    let p = std::env::temp_dir().join(format!("choreo-metrics-{}.usda", std::process::id()));
    std::fs::write(&p, choreo::export::usd::write(&take)).unwrap();
    let back = choreo::data::usda::load(&p).unwrap();
    assert_eq!(back.len(), m.len());
    assert_eq!(back.fps, 30.0);
    let skel = choreo::body::Skeleton::get();
    for f in [0, m.len() / 2, m.len() - 1] {
        let (a, b) = (m.pose(skel, f).positions, back.pose(skel, f).positions);
        for j in 0..24 {
            assert!(a[j].distance(b[j]) < 1e-4);
        }
    }
    let not_ours = p.with_extension("other.usda");
    std::fs::write(&not_ours, "#usda 1.0\ndef Xform \"World\" {}\n").unwrap();
    assert!(
        choreo::data::usda::load(&not_ours)
            .unwrap_err()
            .to_string()
            .contains("not a choreo USD file")
    );
}
