//! How the walks after actions start (developers): for each walk phase of a script, the angle
//! between the body's heading and the path over its first second, and its pace.
//! `cargo run --release -p choreo-lab --bin probe_walk_out -- SCRIPT`
use choreo::engine::run::PhaseKind;
use choreo::lang::compile::{Options, compile_source};
use choreo_lab::anchored;

fn main() {
    let path = std::env::args().nth(1).expect("a script");
    let src = std::fs::read_to_string(&path).unwrap();
    let out = anchored(compile_source(&path, src, None, &Options::default()));
    let plan = out.plan.expect("compiles");
    let models = choreo::engine::run::Models {
        walk: choreo::engine::walk::WalkModel::shipped().unwrap(),
        trans: Some(choreo::engine::transition::TransModel::shipped().unwrap()),
    };
    // `ENGINE=FILE.ron`: other engine parameters (`lab/engines/`).
    let params = choreo_lab::engine();
    let scene = choreo::scene::embedded::small_house(None).unwrap();
    let grid = choreo::nav::Grid::build(&scene, choreo::nav::NavConfig::default());
    let p = choreo::engine::run::run(&plan, &models, params, Some(&grid)).unwrap();
    let m = &p.motion;
    let positions = m.positions(choreo::body::Skeleton::get());
    println!("seed walk covers {:.2} m", {
        let s = choreo::engine::walk::seed_walk();
        s.root[0].with_y(0.0).distance(s.root[s.len() - 1].with_y(0.0))
    });
    for (i, ph) in p.phases.iter().enumerate() {
        if ph.kind != PhaseKind::Walk {
            continue;
        }
        let prev = if i > 0 { format!("{:?}", p.phases[i - 1].kind) } else { "-".into() };
        let r = ph.frames.clone();
        let secs = r.len() as f32 / 30.0;
        let dist: f32 = r
            .clone()
            .skip(1)
            .map(|f| m.root[f].with_y(0.0).distance(m.root[f - 1].with_y(0.0)))
            .sum();
        let net = m.root[r.start].with_y(0.0).distance(m.root[r.end - 1].with_y(0.0));
        let inside: Vec<usize> = r
            .clone()
            .filter(|&f| positions[f].iter().any(|q| grid.is_inside(*q)))
            .map(|f| f - r.start)
            .collect();
        println!(
            "line {:>3} after {prev:<5}: {:>4} frames, {:.1} m covered, {:.1} m net, {:.2} m/s; frames in furniture {inside:?}",
            ph.line,
            r.len(),
            dist,
            net,
            dist / secs
        );
        if std::env::var("DEBUG").is_ok() {
            let walk = plan.steps.iter().find_map(|s| match s {
                choreo::plan::Step::Walk(w) if w.line == ph.line => Some(w),
                _ => None,
            });
            for &f in &inside {
                let f = r.start + f;
                let joints: Vec<String> = positions[f]
                    .iter()
                    .enumerate()
                    .filter(|(_, q)| grid.is_inside(**q))
                    .map(|(j, q)| {
                        let owner = grid
                            .index(grid.cell_of(*q))
                            .and_then(|i| scene.objects.get(grid.owner[i] as usize))
                            .map_or("?".to_string(), |o| o.instance.clone());
                        format!(
                            "{j}@{owner} ({:.2},{:.2},{:.2}), {:.2} m from the root",
                            q.x,
                            q.y,
                            q.z,
                            q.with_y(0.0).distance(m.root[f].with_y(0.0))
                        )
                    })
                    .collect();
                let off = walk.map_or(f32::NAN, |w| {
                    choreo::eval::distance_to_path(
                        m.root[f],
                        &w.path.iter().map(|p| glam::Vec3::from_array(*p)).collect::<Vec<_>>(),
                    )
                });
                println!(
                    "    frame {}: root ({:.2},{:.2}), {:.2} m off the path, clearance {:.2} m: {}",
                    f - r.start,
                    m.root[f].x,
                    m.root[f].z,
                    off,
                    grid.clearance_at(m.root[f]),
                    joints.join(" ")
                );
            }
            if let Some(w) = walk {
                let pts: Vec<String> =
                    w.path.iter().map(|p| format!("({:.2},{:.2})", p[0], p[2])).collect();
                println!("    path {}", pts.join(" "));
            }
        }
    }
}
