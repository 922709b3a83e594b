//! The anchor-pose figures: anchor poses for the stdlib's keypoints on the embedded small house —
//! `sit on` every object that can be sat on, `grab at` 0.3–1.9 m in 0.1 m steps, `lean on`
//! every object that can be leaned on — with keypoint errors, floor, seat, joint ranges and the
//! time per solve; then an impossible configuration.
//! `cargo run --release -p choreo-lab --bin ik_metrics [-- --json]`
use choreo::body::joints::{JOINT_NAMES, joint_index};
use choreo::ik::{self, Problem, Verdict};
use choreo::lang::compile::{Options, compile_source};
use choreo::plan::Step;
use glam::Vec3;
use std::time::Instant;

struct Row {
    case: String,
    mean_cm: f32,
    max_cm: f32,
    worst: &'static str,
    below_cm: f32,
    mesh_low_cm: f32,
    pelvis_over_seat_cm: Option<f32>,
    violations: usize,
    verdict: String,
    seconds: f64,
}

fn main() {
    let json = std::env::args().any(|a| a == "--json");
    let prior = ik::Prior::shipped().unwrap_or_else(|e| panic!("{e}"));
    let scene = choreo::scene::embedded::small_house(None).unwrap();
    let opts = Options::default();
    let mut cases: Vec<(String, String, Option<f32>)> = Vec::new();
    use choreo::scene::surfaces;
    for (i, o) in scene.objects.iter().enumerate() {
        let c = o.aabb.center().with_y(scene.floor_height);
        if let Some(seat) = surfaces::seat(&scene, i, c) {
            cases.push((
                format!("sit on {}", o.instance),
                format!("sit on {}", o.instance),
                Some(seat.height + scene.floor_height),
            ));
        }
    }
    for k in 3..=19 {
        let h = k as f32 / 10.0;
        cases.push((
            format!("grab Wardrobe_01_001 at {h:.1}m"),
            format!("grab Wardrobe_01_001 at {h:.1}m"),
            None,
        ));
    }
    for (i, o) in scene.objects.iter().enumerate() {
        if surfaces::top_surface(&scene, i).is_some_and(|t| (0.5..=1.3).contains(&t.height))
            && ["table", "desk", "cabinet", "bench", "stand"].iter().any(|c| o.category.contains(c))
        {
            cases.push((
                format!("lean on {}", o.instance),
                format!("lean on {}", o.instance),
                None,
            ));
        }
    }
    let mut ik_opts = ik::Options::default();
    if let Ok(v) = std::env::var("LATENT") {
        ik_opts.latent_weight = v.parse().unwrap();
    }
    if let Ok(v) = std::env::var("LR") {
        ik_opts.learning_rate = v.parse().unwrap();
    }
    if let Ok(v) = std::env::var("CANDIDATES") {
        ik_opts.candidates = v.parse().unwrap();
    }
    if let Ok(v) = std::env::var("FLOOR") {
        ik_opts.latent_floor = v.parse().unwrap();
    }
    if let Ok(v) = std::env::var("ITERS") {
        ik_opts.iterations = v.parse().unwrap();
    }
    let mut rows = Vec::new();
    for (case, script, seat) in &cases {
        let out = compile_source("case.choreo", script.clone(), None, &opts);
        let Some(plan) = out.plan else {
            let first = out.diagnostics.first().map(|d| d.message.clone()).unwrap_or_default();
            eprintln!("{case}: rejected before IK: {first}");
            continue;
        };
        let Some(Step::Act(act)) = plan.steps.iter().rev().find(|s| matches!(s, Step::Act(_)))
        else {
            continue;
        };
        let problem = Problem {
            keypoints: act
                .keypoints
                .iter()
                .map(|(j, p)| (joint_index(j).unwrap(), Vec3::from_array(*p)))
                .collect(),
            facing: Vec3::from_array(act.facing),
            floor: scene.floor_height,
            seat: ik::seat_of(
                &act.keypoints
                    .iter()
                    .map(|(j, p)| (joint_index(j).unwrap(), Vec3::from_array(*p)))
                    .collect::<Vec<_>>(),
                scene.floor_height,
            ),
            seed: None,
        };
        let t = Instant::now();
        let s = ik::solve(prior, &problem, &ik_opts).unwrap();
        let seconds = t.elapsed().as_secs_f64();
        let errs: Vec<f32> = s.errors.iter().map(|e| e.1).collect();
        let worst = s
            .errors
            .iter()
            .max_by(|a, b| a.1.total_cmp(&b.1))
            .map(|e| JOINT_NAMES[e.0])
            .unwrap_or("-");
        let world = choreo::body::Skeleton::get().fk(s.root, &s.rotations);
        let pelvis = world.positions[0];
        let mesh = choreo::body::mesh::skin(
            choreo::body::mesh::BodyMesh::get(),
            choreo::body::Skeleton::get(),
            &world,
        );
        let mesh_low_cm =
            100.0 * (mesh.iter().map(|v| v.y).fold(f32::MAX, f32::min) - scene.floor_height);
        rows.push(Row {
            case: case.clone(),
            mean_cm: 100.0 * errs.iter().sum::<f32>() / errs.len().max(1) as f32,
            max_cm: 100.0 * errs.iter().copied().fold(0.0, f32::max),
            worst,
            below_cm: 100.0 * s.below_floor,
            mesh_low_cm,
            pelvis_over_seat_cm: seat.map(|h| 100.0 * (pelvis.y - h)),
            violations: s.violations.len(),
            verdict: match &s.verdict {
                Verdict::Met => "met".into(),
                v => format!("{v:?}"),
            },
            seconds,
        });
    }
    // The impossible one: a hand 2.6 m high with the feet 1.5 m apart.
    let impossible = Problem {
        keypoints: vec![
            (23, Vec3::new(0.0, 2.6, 0.4)),
            (10, Vec3::new(0.75, 0.0, 0.0)),
            (11, Vec3::new(-0.75, 0.0, 0.0)),
        ],
        facing: Vec3::Z,
        floor: 0.0,
        seat: None,
        seed: None,
    };
    let s = ik::solve(prior, &impossible, &ik::Options::default()).unwrap();

    if json {
        let v: Vec<_> = rows.iter().map(|r| serde_json::json!({"case": r.case, "mean_cm": r.mean_cm, "max_cm": r.max_cm, "worst": r.worst, "below_floor_cm": r.below_cm, "lowest_mesh_point_cm": r.mesh_low_cm, "pelvis_over_seat_cm": r.pelvis_over_seat_cm, "violations": r.violations, "verdict": r.verdict, "seconds": r.seconds})).collect();
        println!(
            "{}",
            serde_json::to_string_pretty(
                &serde_json::json!({"cases": v, "impossible": format!("{:?}", s.verdict)})
            )
            .unwrap()
        );
        return;
    }
    println!(
        "| case | mean (cm) | max (cm) | worst joint | foot joint below standing height (cm) | lowest mesh point (cm) | pelvis over seat (cm) | range violations | verdict | solve (s) |"
    );
    println!("|---|---|---|---|---|---|---|---|---|---|");
    for r in &rows {
        println!(
            "| {} | {:.2} | {:.2} | {} | {:.2} | {:.1} | {} | {} | {} | {:.3} |",
            r.case,
            r.mean_cm,
            r.max_cm,
            r.worst,
            r.below_cm,
            r.mesh_low_cm,
            r.pelvis_over_seat_cm.map_or("-".into(), |p| format!("{p:.1}")),
            r.violations,
            r.verdict,
            r.seconds
        );
    }
    let all: Vec<&Row> = rows.iter().collect();
    let mut times: Vec<f64> = all.iter().map(|r| r.seconds).collect();
    times.sort_by(f64::total_cmp);
    println!(
        "\n{} anchors: mean keypoint error {:.2} cm (mean of the per-anchor means), worst {:.2} cm; {} met; {} with range violations; solve median {:.3} s, max {:.3} s",
        all.len(),
        all.iter().map(|r| r.mean_cm).sum::<f32>() / all.len().max(1) as f32,
        all.iter().map(|r| r.max_cm).fold(0.0, f32::max),
        all.iter().filter(|r| r.verdict == "met").count(),
        all.iter().filter(|r| r.violations > 0).count(),
        times.get(times.len() / 2).copied().unwrap_or(0.0),
        times.last().copied().unwrap_or(0.0)
    );
    println!(
        "impossible (hand 2.6 m high, feet 1.5 m apart): {:?}; errors {:?}",
        s.verdict,
        s.errors
            .iter()
            .map(|e| (JOINT_NAMES[e.0], (e.1 * 100.0).round() / 100.0))
            .collect::<Vec<_>>()
    );
}
