//! Walk a path with a WalkNet checkpoint and measure it (developer probe):
//! `cargo run --release -p choreo-lab --bin probe_walk CHECKPOINT_DIR [OUT.html]`.
use choreo::engine::walk::{WalkModel, WalkParams, follow, place_seed};
use choreo::nav::Goal;
use glam::Vec3;

fn main() {
    let mut args = std::env::args().skip(1);
    let dir = args.next().expect("checkpoint dir");
    let out = args.next();
    let model = WalkModel::load(std::path::Path::new(&dir)).unwrap();
    let clip = std::path::Path::new(choreo_lab::ROOT)
        .join("tests/fixtures/mocap/bandai/dataset-2_walk_normal_013.bvh.gz");
    let m = choreo::data::load_motion(&clip, false).unwrap().motion;
    let seed = choreo::motion::Motion {
        fps: 30.0,
        root: m.root[..30].to_vec(),
        rotations: m.rotations[..30].to_vec(),
    };
    let s = place_seed(&seed, Vec3::ZERO, Vec3::Z);
    // An L: 5 m ahead, then 4 m to the right.
    let mut goals: Vec<Goal> = (1..=5)
        .map(|i| Goal { position: Vec3::new(0.0, 0.0, i as f32), tangent: Vec3::Z })
        .collect();
    goals.extend(
        (1..=4).map(|i| Goal { position: Vec3::new(-(i as f32), 0.0, 5.0), tangent: -Vec3::X }),
    );
    let t = std::time::Instant::now();
    let radius: f32 = std::env::var("SWITCH").ok().and_then(|v| v.parse().ok()).unwrap_or(0.5);
    let blend: f32 = std::env::var("BLEND").ok().and_then(|v| v.parse().ok()).unwrap_or(0.0);
    let (w, reached) = follow(
        &model,
        &s,
        &goals,
        WalkParams { switch_radius: radius, blend, ..WalkParams::default() },
    )
    .unwrap();
    let per = t.elapsed().as_secs_f64() / w.len().max(1) as f64;
    let skel = choreo::body::Skeleton::get();
    let toe: Vec<Vec3> = w.positions(skel).iter().map(|p| p[11]).collect();
    let end = w.root.last().copied().unwrap_or(Vec3::ZERO);
    println!(
        "{} frames ({:.1} s), goals reached {reached}/{}, final goal error {:.2} m, toe-joint skate {:.2} cm/frame, {:.1} ms/frame (real-time ×{:.1})",
        w.len(),
        w.duration(),
        goals.len(),
        end.with_y(0.0).distance(goals.last().unwrap().position),
        choreo::eval::skate::joint_skate(&toe),
        per * 1e3,
        (1.0 / 30.0) / per
    );
    let path: Vec<Vec3> =
        std::iter::once(Vec3::ZERO).chain(goals.iter().map(|g| g.position)).collect();
    print!(
        "WalkNet walk:\n{}",
        choreo::eval::evaluate(&w, 0.0, Some(&path), Some(goals.last().unwrap().position), None)
            .table()
    );
    print!("the mocap clip itself:\n{}", choreo::eval::evaluate(&m, 0.0, None, None, None).table());
    if let Some(out) = out {
        let mut all = s.clone();
        all.root.extend(w.root.iter());
        all.rotations.extend(w.rotations.iter());
        let take = choreo::export::Take {
            motion: &all,
            mesh: Some(choreo::body::mesh::BodyMesh::get()),
            scene: None,
            doc: "probe".into(),
        };
        std::fs::write(&out, choreo::export::html::write(&take)).unwrap();
    }
}
