//! How high real toes are when they move fast, against WalkNet's (developer probe): per band of
//! horizontal toe-tip speed, the toe tip's height over the floor (percentiles) and its share of
//! the foot skate, over the retargeted Bandai walking clips and over 60 s of WalkNet walking
//! round a 4 m circle, smoothed and foot-locked as the engine does.
//! `cargo run --release -p choreo-lab --bin probe_toe_clearance -- [STYLE_FILTER]` (needs `../shared/mocap`).
use choreo::engine::walk::{WalkModel, WalkParams, follow, place_seed, seed_walk};
use choreo::nav::Goal;
use glam::Vec3;

const BANDS: [f32; 9] = [0.0, 0.5, 1.0, 2.0, 3.0, 4.0, 6.0, 10.0, 1e9];

fn table(name: &str, tracks: &[(Vec<Vec3>, f32)]) {
    let mut by_band: Vec<Vec<f32>> = vec![Vec::new(); BANDS.len() - 1];
    let mut skate = vec![0.0f32; BANDS.len() - 1];
    let mut frames = 0.0;
    for (t, floor) in tracks {
        for w in t.windows(2) {
            let v = (w[1] - w[0]).with_y(0.0).length() * 100.0;
            let h = (w[1].y - floor) * 100.0;
            let b = BANDS.windows(2).position(|b| v >= b[0] && v < b[1]).unwrap();
            by_band[b].push(h);
            skate[b] += choreo::eval::skate::step_skate(w[0], w[1], *floor);
            frames += 1.0;
        }
    }
    println!("\n{name}: {frames} frames, skate {:.2} cm/frame", skate.iter().sum::<f32>() / frames);
    println!(
        "| toe speed cm/frame | share of frames | height cm p2 / p10 / p50 | within 2.5 cm | skate part |"
    );
    for (b, hs) in by_band.iter_mut().enumerate() {
        hs.sort_by(f32::total_cmp);
        let p = |q: f32| {
            if hs.is_empty() { f32::NAN } else { hs[((hs.len() - 1) as f32 * q) as usize] }
        };
        let low = hs.iter().filter(|h| **h <= 2.5).count() as f32 / hs.len().max(1) as f32;
        println!(
            "| {}–{} | {:.3} | {:.1} / {:.1} / {:.1} | {:.2} | {:.3} |",
            BANDS[b],
            BANDS[b + 1],
            hs.len() as f32 / frames,
            p(0.02),
            p(0.1),
            p(0.5),
            low,
            skate[b] / frames
        );
    }
}

fn main() {
    let filter = std::env::args().nth(1).unwrap_or_else(|| "_walk_".into());
    let mesh = choreo::body::mesh::BodyMesh::get();
    let skel = choreo::body::Skeleton::get();
    let v = choreo::eval::right_toe_vertex(mesh);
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
    let real: Vec<(Vec<Vec3>, f32)> = files
        .iter()
        .map(|f| {
            let m = choreo::data::load_motion(f, false).unwrap().motion;
            let track = choreo::eval::vertex_track(&m, mesh, skel, v);
            let mut h: Vec<f32> = track.iter().map(|p| p.y).collect();
            h.sort_by(f32::total_cmp);
            let floor = h[(h.len() - 1) / 20];
            (track, floor)
        })
        .collect();
    table(&format!("Bandai clips matching {filter} ({})", files.len()), &real);
    // The toe joint, over its own 5th-percentile height (as `eval::skate::joint_skate`).
    let joint = |m: &choreo::motion::Motion| {
        let t: Vec<Vec3> = m.positions(skel).iter().map(|p| p[11]).collect();
        let mut h: Vec<f32> = t.iter().map(|p| p.y).collect();
        h.sort_by(f32::total_cmp);
        let floor = h[(h.len() - 1) / 20];
        (t, floor)
    };
    if std::env::var("JOINT").is_ok() {
        let real_joint: Vec<(Vec<Vec3>, f32)> = files
            .iter()
            .map(|f| joint(&choreo::data::load_motion(f, false).unwrap().motion))
            .collect();
        table("the toe joint, same clips", &real_joint);
    }
    let model = WalkModel::shipped().unwrap();
    let goals: Vec<Goal> = (0..60)
        .map(|i| {
            let a = i as f32 * 0.25;
            Goal {
                position: Vec3::new(4.0 * a.cos(), 0.0, 4.0 * a.sin()),
                tangent: Vec3::new(-a.sin(), 0.0, a.cos()),
            }
        })
        .collect();
    let seed = place_seed(&seed_walk(), Vec3::new(4.0, 0.0, -1.0), Vec3::Z);
    let (m, _) = follow(&model, &seed, &goals, WalkParams::default()).unwrap();
    let mut all = seed.clone();
    all.root.extend(&m.root);
    all.rotations.extend(&m.rotations);
    let all = choreo::engine::smooth::smooth(&all, choreo::engine::passes::DEFAULT_SMOOTHING);
    let k = seed.len();
    let smoothed = choreo::motion::Motion {
        fps: all.fps,
        root: all.root[k..].to_vec(),
        rotations: all.rotations[k..].to_vec(),
    };
    let locked = choreo::engine::contact::lock_feet(&smoothed, 0.0, Default::default());
    table(
        &format!("WalkNet, {:.0} s round a circle, smoothed", smoothed.duration()),
        &[(choreo::eval::vertex_track(&smoothed, mesh, skel, v), 0.0)],
    );
    let unlifted = choreo::engine::contact::lock_feet(
        &smoothed,
        0.0,
        choreo::engine::contact::FootLock { swing_lift: false, ..Default::default() },
    );
    table(
        "the same, foot-locked without the swing lift",
        &[(choreo::eval::vertex_track(&unlifted, mesh, skel, v), 0.0)],
    );
    table(
        "the same, foot-locked (the engine's output)",
        &[(choreo::eval::vertex_track(&locked, mesh, skel, v), 0.0)],
    );
    if std::env::var("JOINT").is_ok() {
        table("the toe joint, foot-locked without the swing lift", &[joint(&unlifted)]);
        table("the toe joint, foot-locked (the engine's output)", &[joint(&locked)]);
    }
    // How far the lift moves the feet: the toe tips' rise over the unlifted contact pass.
    for leg in [10, 11] {
        let tip = mesh.toe_tip(leg);
        let (a, b) = (
            choreo::eval::vertex_track(&unlifted, mesh, skel, tip),
            choreo::eval::vertex_track(&locked, mesh, skel, tip),
        );
        let rise: Vec<f32> = a.iter().zip(&b).map(|(p, q)| 100.0 * (q.y - p.y)).collect();
        let lifted: Vec<f32> = rise.iter().copied().filter(|r| *r > 0.01).collect();
        println!(
            "toe tip {leg}: lifted in {:.0} % of frames, by {:.1} cm on average there, at most {:.1} cm; horizontally moved at most {:.2} cm",
            100.0 * lifted.len() as f32 / rise.len() as f32,
            lifted.iter().sum::<f32>() / lifted.len().max(1) as f32,
            lifted.iter().copied().fold(0.0, f32::max),
            a.iter()
                .zip(&b)
                .map(|(p, q)| 100.0 * p.with_y(0.0).distance(q.with_y(0.0)))
                .fold(0.0, f32::max)
        );
    }
}
