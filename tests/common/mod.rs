//! Helpers shared by the integration tests: compile a script on the embedded small house and
//! look at what came out.
#![allow(dead_code)]

pub mod obstacles;

use choreo::lang::{self, Diagnostic, Output};
#[allow(unused_imports)]
pub use choreo::plan::Plan as PlanT;
use choreo::plan::{Act, Plan, Step, Walk};
use choreo::scene::Scene;

pub fn compile(script: &str) -> Output {
    anchored(lang::compile_source(
        "test.choreo",
        script.to_string(),
        None,
        &lang::Options::default(),
    ))
}

pub fn compile_at(path: &std::path::Path) -> Output {
    anchored(lang::compile_path(path, &lang::Options::default()))
}

/// `out` with its anchor poses solved by the shipped prior, as `choreo check` does.
pub fn anchored(mut out: Output) -> Output {
    choreo::anchors::solve(
        &mut out,
        choreo::ik::AnchorSolver::shipped().expect("the shipped prior loads"),
    );
    out
}

/// Compile and insist on a plan, printing the diagnostics if there is none.
pub fn compile_plan(script: &str) -> (Plan, Scene) {
    let out = compile(script);
    let rendered: Vec<String> =
        out.diagnostics.iter().map(|d| d.render(&out.sources, false)).collect();
    let plan = out
        .plan
        .unwrap_or_else(|| panic!("expected a plan for:\n{script}\ngot:\n{}", rendered.join("\n")));
    (plan, out.scene.unwrap())
}

pub fn errors(out: &Output) -> Vec<&Diagnostic> {
    out.diagnostics.iter().filter(|d| d.is_error()).collect()
}

/// The one error a script must produce, with the text its primary span covers.
pub fn single_error(script: &str) -> (Diagnostic, String) {
    let out = compile(script);
    let errs = errors(&out);
    assert_eq!(
        errs.len(),
        1,
        "expected one error for:\n{script}\ngot: {:#?}",
        out.diagnostics.iter().map(|d| d.render(&out.sources, false)).collect::<Vec<_>>()
    );
    let d = errs[0].clone();
    let text =
        d.primary.as_ref().map(|l| out.sources.slice(l.span).to_string()).unwrap_or_default();
    assert!(out.plan.is_none(), "an error must not come with a plan");
    (d, text)
}

pub fn acts(plan: &Plan) -> Vec<&Act> {
    plan.steps.iter().filter_map(|s| if let Step::Act(a) = s { Some(a) } else { None }).collect()
}

pub fn walks(plan: &Plan) -> Vec<&Walk> {
    plan.steps.iter().filter_map(|s| if let Step::Walk(w) = s { Some(w) } else { None }).collect()
}

pub fn v(p: [f32; 3]) -> glam::Vec3 {
    glam::Vec3::from_array(p)
}
