//! Which frames of a script's motion have a joint inside geometry, by phase (developer probe):
//! every such frame (`choreo eval SCRIPT` counts the walking ones), each with its phase, the statement's line, the
//! joints and what they are in. `WALKNET=DIR` walks with a WalkNet checkpoint;
//! `ENGINE=FILE.ron` runs other engine parameters (`lab/engines/no_arm_clearance.ron`: no arm clearance pass).
//! `cargo run --release -p choreo-lab --bin probe_geometry -- SCRIPT`
use choreo::body::joints::JOINT_NAMES;
use choreo::engine::run::{EngineParams, Models, run};
use choreo::engine::transition::TransModel;
use choreo::engine::walk::WalkModel;
use choreo::lang::compile::{Options, compile_path};
use choreo_lab::anchored;
use std::path::Path;

fn main() {
    let script = std::env::args().nth(1).expect("a script");
    let out = anchored(compile_path(Path::new(&script), &Options::default()));
    let plan = out.plan.expect("the script compiles");
    let scene = out.scene.expect("the script has a scene");
    let walk = std::env::var("WALKNET")
        .map_or_else(|_| WalkModel::shipped(), |d| WalkModel::load(Path::new(&d)))
        .unwrap();
    let models = Models { walk, trans: Some(TransModel::shipped().unwrap()) };
    let grid = choreo::nav::Grid::build(&scene, choreo::nav::NavConfig::default());
    // `ENGINE=FILE.ron`: other engine parameters (`lab/engines/`).
    let params: EngineParams = choreo_lab::engine();
    let p = run(&plan, &models, params, Some(&grid)).expect("the engine runs");
    let pos = p.motion.positions(choreo::body::Skeleton::get());
    let route: Vec<glam::Vec3> = plan
        .steps
        .iter()
        .filter_map(|s| if let choreo::plan::Step::Walk(w) = s { Some(w) } else { None })
        .flat_map(|w| w.path.iter().map(|q| glam::Vec3::from_array(*q)))
        .collect();
    let mut total = 0;
    for (f, joints) in pos.iter().enumerate() {
        let inside: Vec<String> = joints
            .iter()
            .enumerate()
            .filter(|(_, q)| grid.is_inside(**q))
            .map(|(j, q)| {
                let owner = grid
                    .index(grid.cell_of(*q))
                    .and_then(|i| scene.objects.get(grid.owner[i] as usize))
                    .map_or("?".to_string(), |o| o.instance.clone());
                format!("{} in {owner}", JOINT_NAMES[j])
            })
            .collect();
        if inside.is_empty() {
            continue;
        }
        total += 1;
        let phase =
            p.phases.iter().find(|ph| ph.frames.contains(&f)).map_or("?".to_string(), |ph| {
                format!(
                    "{:?} line {} (frame {} of {})",
                    ph.kind,
                    ph.line,
                    f - ph.frames.start,
                    ph.frames.len()
                )
            });
        let r = p.motion.root[f];
        println!(
            "frame {f}: {phase}: root ({:.2}, {:.2}) {:.2} m from furniture, {:.2} m off the route: {}",
            r.x,
            r.z,
            grid.clearance_at(r),
            choreo::eval::distance_to_path(r, &route),
            inside.join(", ")
        );
    }
    println!("{total} frames with a joint inside geometry");
}
