//! The naturalness figures of real walking (`eval::naturalness`), the reference for the engine's
//! and the networks' own: 60 retargeted Bandai walking clips, every 12th `*_walk*` file of both
//! datasets (all styles, turns included).
//! `cargo run --release -p choreo-lab --bin mocap_naturalness -- [STEP]` (needs `../shared/mocap`).

use choreo::eval::naturalness::naturalness;

fn quantiles(mut v: Vec<f32>) -> String {
    v.sort_by(f32::total_cmp);
    let q = |p: f32| v[((v.len() - 1) as f32 * p).round() as usize];
    format!(
        "smallest {:.2}, median {:.2}, p90 {:.2}, largest {:.2}",
        q(0.0),
        q(0.5),
        q(0.9),
        q(1.0)
    )
}

fn main() {
    let step: usize = std::env::args().nth(1).and_then(|s| s.parse().ok()).unwrap_or(12);
    let root = std::path::Path::new(choreo_lab::ROOT).join("../shared/mocap/bandai");
    let mut files: Vec<std::path::PathBuf> = ["dataset-1", "dataset-2"]
        .iter()
        .flat_map(|d| std::fs::read_dir(root.join(d).join("data")).expect("../shared/mocap/bandai"))
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| {
            let name = p.file_name().unwrap().to_string_lossy();
            name.contains("_walk") && name.ends_with(".bvh.gz")
        })
        .collect();
    files.sort();
    let picked: Vec<_> = files.iter().step_by(step.max(1)).collect();
    let (mut surge, mut fastest, mut p99, mut jerk) =
        (Vec::new(), Vec::new(), Vec::new(), Vec::new());
    let mut over = 0;
    for f in &picked {
        let m = choreo::data::load_motion(f, false).unwrap_or_else(|e| panic!("{e}")).motion;
        let n = naturalness(&m);
        println!(
            "{:45} surge {:>5}  fastest {:.2} (p99 {:.2}, {} over 7 m/s)  jerk {:.0} / p95 {:.0}",
            f.file_name().unwrap().to_string_lossy(),
            n.pelvis_surge.map_or("—".into(), |s| format!("{s:.2}")),
            n.fastest_joint,
            n.fastest_joint_p99,
            n.frames_over_pop_speed,
            n.jerk_mean,
            n.jerk_p95
        );
        surge.extend(n.pelvis_surge);
        fastest.push(n.fastest_joint);
        p99.push(n.fastest_joint_p99);
        jerk.push(n.jerk_mean);
        over += n.frames_over_pop_speed;
    }
    println!("\n{} clips of {} walking files (every {step}th):", picked.len(), files.len());
    println!("pelvis surge ({} clips that walk): {}", surge.len(), quantiles(surge));
    println!("fastest joint of a clip (m/s): {}", quantiles(fastest));
    println!("99th percentile of a clip's per-frame fastest joint (m/s): {}", quantiles(p99));
    println!("frames with a joint over 7 m/s: {over}");
    println!("mean jerk of a clip (m/s³): {}", quantiles(jerk));
}
