//! Compile a script against the embedded house, print its diagnostics as `choreo check` does,
//! then solve its anchor poses and print the plan.
//!
//! `cargo run --release --example compile_a_script`
//!
//! The front end (`lang`) needs no network: it resolves names, plans the walks and checks that a
//! body could meet each action's keypoints. The anchor stage (`anchors`) then poses the body for
//! each action with a `PoseSolver`, here the shipped pose prior's inverse kinematics.

use choreo::lang::{self, Options};

fn main() {
    let script = "walk_to shelf\ngrab at 1.0m\nsit on couch for 3s\n";
    let mut out =
        lang::compile_source("example.choreo", script.to_string(), None, &Options::default());
    eprint!("{}", out.render_report(false));
    if out.has_errors() {
        std::process::exit(1);
    }
    let solver = choreo::ik::AnchorSolver::shipped()
        .unwrap_or_else(|e| panic!("the shipped pose prior: {e}"));
    choreo::anchors::solve(&mut out, solver);
    eprint!("{}", out.render_report(false));
    let Some(plan) = &out.plan else { std::process::exit(1) };
    println!("{}", plan.summary());
    for line in plan.anchor_report() {
        println!("{line}");
    }
    println!("{}", plan.to_ron());
}
