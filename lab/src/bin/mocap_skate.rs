//! What the skate metric gives on real walking (developer probe): the paper's foot skate of the
//! retargeted Bandai walking clips, raw, with the floor at the toe vertex's 5th-percentile height
//! (clips are not all at the same height). The reference for WalkNet's figure.
//! `cargo run --release -p choreo-lab --bin mocap_skate -- [STYLE_FILTER]` (needs `../shared/mocap`).
fn main() {
    let filter = std::env::args().nth(1).unwrap_or_else(|| "_walk_".into());
    let dir = std::path::Path::new(choreo_lab::ROOT).join("../shared/mocap/bandai/dataset-2/data");
    let mut files: Vec<_> = std::fs::read_dir(&dir)
        .expect("../shared/mocap")
        .filter_map(|e| e.ok())
        .map(|e| e.path())
        .filter(|p| {
            p.to_string_lossy().ends_with(".bvh.gz") && p.to_string_lossy().contains(&filter)
        })
        .collect();
    files.sort();
    let mesh = choreo::body::mesh::BodyMesh::get();
    let skel = choreo::body::Skeleton::get();
    let v = choreo::eval::right_toe_vertex(mesh);
    let (mut sv, mut sj, mut n) = (0.0, 0.0, 0.0);
    for f in &files {
        let m = choreo::data::load_motion(f, false).unwrap().motion;
        let track = choreo::eval::vertex_track(&m, mesh, skel, v);
        let mut h: Vec<f32> = track.iter().map(|p| p.y).collect();
        h.sort_by(f32::total_cmp);
        let floor = h[(h.len() - 1) / 20];
        let vertex = choreo::eval::skate::foot_skate(&track, floor);
        let joint = choreo::eval::skate::joint_skate(
            &(0..m.len()).map(|i| m.pose(skel, i).positions[11]).collect::<Vec<_>>(),
        );
        let w = m.len() as f32;
        sv += vertex * w;
        sj += joint * w;
        n += w;
        println!(
            "{:50} {:5} frames  toe vertex {vertex:.2}  toe joint {joint:.2}",
            f.file_name().unwrap().to_string_lossy(),
            m.len()
        );
    }
    println!(
        "\n{} clips, {:.1} min: frame-weighted skate {:.2} (toe vertex) / {:.2} (toe joint) cm/frame",
        files.len(),
        n / 30.0 / 60.0,
        sv / n,
        sj / n
    );
}
