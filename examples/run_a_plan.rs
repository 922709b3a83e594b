//! Run a script end to end as `choreo run` does: compile, solve the anchors, generate the motion
//! with the shipped WalkNet and TransNet, write a USD file.
//!
//! `cargo run --release --example run_a_plan -- [SCRIPT] [OUT.usda]` (default: `scripts/demo.choreo`
//! and `demo.usda` in the system's temporary folder)

use choreo::engine::run::{EngineParams, Models, run};
use choreo::engine::{transition::TransModel, walk::WalkModel};
use choreo::export::{self, Take};
use std::path::PathBuf;

fn main() {
    let mut args = std::env::args().skip(1);
    let script = PathBuf::from(args.next().unwrap_or_else(|| "scripts/demo.choreo".into()));
    let output =
        args.next().map(PathBuf::from).unwrap_or_else(|| std::env::temp_dir().join("demo.usda"));

    // text → plan → anchors
    let mut out = choreo::lang::compile_path(&script, &choreo::lang::Options::default());
    if let Ok(solver) = choreo::ik::AnchorSolver::shipped() {
        choreo::anchors::solve(&mut out, solver);
    }
    eprint!("{}", out.render_report(false));
    let (Some(plan), Some(scene)) = (&out.plan, &out.scene) else { std::process::exit(1) };

    // plan → motion: the networks, and the scene's walking grid for the clearance passes.
    let models = Models {
        walk: WalkModel::shipped().expect("the shipped WalkNet"),
        trans: Some(TransModel::shipped().expect("the shipped TransNet")),
    };
    let grid = choreo::nav::Grid::build(scene, choreo::nav::NavConfig::default());
    let performance =
        run(plan, &models, EngineParams::default(), Some(&grid)).unwrap_or_else(|e| panic!("{e}"));

    // motion → file
    let take = Take {
        motion: &performance.motion,
        mesh: Some(choreo::body::mesh::BodyMesh::get()),
        scene: Some(scene),
        doc: format!("run_a_plan ({})", plan.summary()),
    };
    let bytes = export::encode(&take, &output).expect("a format choreo writes");
    choreo::files::write_atomically(&output, &bytes)
        .unwrap_or_else(|e| panic!("{}: {e}", output.display()));
    println!(
        "{}: {} frames, {:.1} s",
        output.display(),
        performance.motion.len(),
        performance.motion.duration()
    );
}
