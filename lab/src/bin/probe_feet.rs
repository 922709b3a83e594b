//! Foot contact diagnostics of a walk (developer probe): toe-vertex height and horizontal
//! speed per frame, summarized by height band. `cargo run --release -p choreo-lab --bin probe_feet CLIP|CHECKPOINT`.
use choreo::engine::walk::{WalkModel, WalkParams, follow, place_seed};
use choreo::nav::Goal;
use glam::Vec3;

fn bands(name: &str, track: &[Vec3]) {
    let mut b = [(0usize, 0.0f32); 6];
    for w in track.windows(2) {
        let h = w[1].y * 100.0;
        let v = (w[1] - w[0]).with_y(0.0).length() * 100.0;
        let i = if h < -1.0 {
            0
        } else if h < 0.0 {
            1
        } else if h < 1.0 {
            2
        } else if h < 2.5 {
            3
        } else if h < 5.0 {
            4
        } else {
            5
        };
        b[i].0 += 1;
        b[i].1 += v;
    }
    let n = (track.len() - 1) as f32;
    print!("{name}: ");
    for (label, (c, v)) in ["<-1cm", "-1..0", "0..1", "1..2.5", "2.5..5", ">5"].iter().zip(b) {
        print!(
            "{label}: {:.0}% v̄ {:.2}  ",
            100.0 * c as f32 / n,
            if c > 0 { v / c as f32 } else { 0.0 }
        );
    }
    let min = track.iter().map(|p| p.y).fold(f32::MAX, f32::min);
    println!("min {:.1} cm", min * 100.0);
}

fn main() {
    let dir = std::env::args().nth(1).expect("checkpoint dir");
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
    let goals: Vec<Goal> = (1..=12)
        .map(|i| Goal { position: Vec3::new(0.0, 0.0, i as f32), tangent: Vec3::Z })
        .collect();
    let (w, _) = follow(&model, &s, &goals, WalkParams::default()).unwrap();
    let mesh = choreo::body::mesh::BodyMesh::get();
    let skel = choreo::body::Skeleton::get();
    let v = choreo::eval::right_toe_vertex(mesh);
    bands("mocap  ", &choreo::eval::vertex_track(&m, mesh, skel, v));
    bands("walknet", &choreo::eval::vertex_track(&w, mesh, skel, v));
    // Teacher forcing: real windows of the clip, the goal 35 frames past each window's end.
    let mut errs = Vec::new();
    for s0 in (0..m.len().saturating_sub(30 + 36)).step_by(10) {
        let window = choreo::motion::Motion {
            fps: 30.0,
            root: m.root[s0..s0 + 30].to_vec(),
            rotations: m.rotations[s0..s0 + 30].to_vec(),
        };
        let g = s0 + 29 + 35;
        let goal = Goal { position: m.root[g].with_y(0.0), tangent: m.rotations[g][0] * Vec3::Z };
        let f = model.forecast(&window, &goal, 1).unwrap();
        let (root, rot) = choreo::motion::features::decode_frame(&f[0]);
        let truth = m.pose(skel, s0 + 30);
        let pred = skel.fk(root, &rot);
        errs.push((
            root.distance(m.root[s0 + 30]),
            pred.positions[11].distance(truth.positions[11]),
            m.root[s0 + 30].distance(m.root[s0 + 29]),
        ));
    }
    let n = errs.len() as f32;
    println!(
        "teacher-forced next frame over {} windows: root error {:.3} m, right toe joint error {:.3} m (true root step {:.3} m)",
        errs.len(),
        errs.iter().map(|e| e.0).sum::<f32>() / n,
        errs.iter().map(|e| e.1).sum::<f32>() / n,
        errs.iter().map(|e| e.2).sum::<f32>() / n
    );
    let pelvis =
        |m: &choreo::motion::Motion| m.root.iter().map(|r| r.y).sum::<f32>() / m.len() as f32;
    println!("mean pelvis height: mocap {:.3} walknet {:.3}", pelvis(&m), pelvis(&w));
    let speed = |m: &choreo::motion::Motion| {
        m.root.first().unwrap().with_y(0.0).distance(m.root.last().unwrap().with_y(0.0))
            / m.duration()
    };
    let t = choreo::eval::vertex_track(&w, mesh, skel, v);
    if std::env::var("FRAMES").is_ok() {
        for i in 1..60 {
            let d = w.root[i] - w.root[i - 1];
            println!(
                "{i:3} root step ({:+.3} {:+.3} {:+.3}) toe y {:.3} toe step {:.3} root yaw {:.1}°",
                d.x,
                d.y,
                d.z,
                t[i].y,
                (t[i] - t[i - 1]).with_y(0.0).length(),
                choreo::motion::canonical::yaw_of(w.rotations[i][0]).to_degrees()
            );
        }
    }
    println!("speed: mocap {:.2} walknet {:.2} m/s", speed(&m), speed(&w));
}
