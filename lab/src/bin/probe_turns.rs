//! The turns on the spot of a script (developer probe): for each `Turn` phase (a walk that
//! sets off back the way the body came, `engine::run::SHARP_TURN`), how far the body turns and
//! how fast at most, how far the pelvis travels, and the toe vertex's skate over it.
//! `cargo run --release -p choreo-lab --bin probe_turns -- SCRIPT` (`ALL=1`: every transition)
use choreo::body::Skeleton;
use choreo::body::mesh::BodyMesh;
use choreo::engine::run::{EngineParams, Models, PhaseKind, run};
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
    let grid = choreo::nav::Grid::build(&scene, choreo::nav::NavConfig::default());
    let models =
        Models { walk: WalkModel::shipped().unwrap(), trans: Some(TransModel::shipped().unwrap()) };
    let p = run(&plan, &models, EngineParams::default(), Some(&grid)).expect("the engine runs");
    let m = &p.motion;
    let (skel, mesh) = (Skeleton::get(), BodyMesh::get());
    let toe = choreo::eval::vertex_track(m, mesh, skel, choreo::eval::right_toe_vertex(mesh));
    let heading = |f: usize| {
        let h = (m.rotations[f][0] * glam::Vec3::Z).with_y(0.0).normalize();
        h.z.atan2(h.x)
    };
    let wrap = |a: f32| {
        (a + std::f32::consts::PI).rem_euclid(std::f32::consts::TAU) - std::f32::consts::PI
    };
    // `ALL=1`: every transition, not only the turns.
    let all = std::env::var_os("ALL").is_some();
    for ph in
        p.phases.iter().filter(|ph| ph.kind == PhaseKind::Turn || (all && ph.kind.is_transition()))
    {
        let r = ph.frames.clone();
        let turned: f32 = r.clone().skip(1).map(|f| wrap(heading(f) - heading(f - 1))).sum();
        let fastest =
            r.clone().skip(1).map(|f| wrap(heading(f) - heading(f - 1)).abs()).fold(0.0, f32::max);
        let travelled: f32 = r
            .clone()
            .skip(1)
            .map(|f| m.root[f].with_y(0.0).distance(m.root[f - 1].with_y(0.0)))
            .sum();
        let skate = choreo::eval::skate::foot_skate(&toe[r.clone()], scene.floor_height);
        if std::env::var_os("YAW").is_some() {
            let yaw: Vec<String> = (r.start.saturating_sub(3)..(r.end + 3).min(m.len()))
                .map(|f| format!("{:.0}", heading(f).to_degrees()))
                .collect();
            println!("  heading by frame, from 3 before to 3 after: {}", yaw.join(" "));
        }
        println!(
            "line {:>3} {:?}: {} frames; turns {:+.0}° (at most {:.1}° a frame); pelvis travels {:.2} m; toe-vertex skate {:.2} cm/frame",
            ph.line,
            ph.kind,
            r.len(),
            turned.to_degrees(),
            fastest.to_degrees(),
            travelled,
            skate
        );
    }
}
