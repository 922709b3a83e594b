//! How far the walking body reaches sideways and back from its root (developer probe): the
//! percentiles of every joint's offset across the heading, over the Bandai walking clips. The
//! reference for the walking grid's clearance. Also how fast the pelvis moves across its own
//! heading from one frame to the next: what a cap on the network's sideways jitter would rest on. `cargo run --release -p choreo-lab --bin body_extent`
//! (needs `../shared/mocap`).
fn main() {
    let dir = std::path::Path::new(choreo_lab::ROOT).join("../shared/mocap/bandai/dataset-2/data");
    let mut files: Vec<_> = std::fs::read_dir(&dir)
        .expect("../shared/mocap")
        .filter_map(|e| e.ok())
        .map(|e| e.path())
        .filter(|p| {
            p.to_string_lossy().contains("_walk_") && p.to_string_lossy().ends_with(".bvh.gz")
        })
        .collect();
    files.sort();
    let skel = choreo::body::Skeleton::get();
    let (mut side, mut back, mut sideways) = (Vec::new(), Vec::new(), Vec::new());
    for f in &files {
        let m = choreo::data::load_motion(f, false).unwrap().motion;
        for i in 0..m.len() {
            let p = m.pose(skel, i).positions;
            let fwd = (m.rotations[i][0] * glam::Vec3::Z).with_y(0.0).normalize();
            let right = glam::Vec3::Y.cross(fwd);
            let r = m.root[i].with_y(0.0);
            side.push(p.iter().map(|q| (q.with_y(0.0) - r).dot(right).abs()).fold(0.0, f32::max));
            back.push(p.iter().map(|q| -(q.with_y(0.0) - r).dot(fwd)).fold(0.0, f32::max));
            if i > 0 {
                sideways.push(((m.root[i] - m.root[i - 1]).with_y(0.0).dot(right) * m.fps).abs());
            }
        }
    }
    let pct = |v: &mut Vec<f32>, q: f32| {
        v.sort_by(f32::total_cmp);
        v[((v.len() - 1) as f32 * q) as usize]
    };
    for q in [0.5, 0.9, 0.99, 1.0] {
        println!(
            "{:>4.0}%: farthest joint across the heading {:.3} m, behind the root {:.3} m; pelvis across its heading {:.2} m/s",
            q * 100.0,
            pct(&mut side, q),
            pct(&mut back, q),
            pct(&mut sideways, q)
        );
    }
    println!("{} clips, {} frames", files.len(), side.len());
}
