//! One file per `choreo` command, and what the script commands share: compiling the script,
//! solving its anchor poses, printing its diagnostics.

pub mod bench;
pub mod check;
pub mod convert;
pub mod data;
pub mod engine;
pub mod eval;
pub mod plan;
pub mod run;
pub mod scene;
pub mod train;

use super::args::{Format, ScriptArgs};
use crate::lang::{self, Output};
use std::io::{IsTerminal, Write};
use std::process::ExitCode;

/// Compile the script of `a`, then, if `anchors`, solve its anchor poses with the shipped prior.
pub(crate) fn compile(a: &ScriptArgs, anchors: bool) -> Output {
    let opts =
        lang::Options { scene: a.scene.clone(), up: a.up.map(Into::into), ..Default::default() };
    let mut out = lang::compile_path(&a.script, &opts);
    if anchors {
        match crate::ik::AnchorSolver::shipped() {
            Ok(solver) => crate::anchors::solve(&mut out, solver),
            Err(e) => {
                out.diagnostics.push(lang::Diagnostic::error(
                    lang::codes::IMPOSSIBLE_POSE,
                    format!("anchor poses cannot be solved: the shipped pose prior: {e}"),
                ));
                out.plan = None;
            }
        }
    }
    out
}

/// Print the diagnostics of `out` as `format` says: for people on standard error, as JSON on
/// standard output.
pub(crate) fn report(out: &Output, format: Format) {
    match format {
        Format::Json => {
            outln!("{}", serde_json::to_string_pretty(&out.report_json()).unwrap_or_default())
        }
        Format::Human => {
            let _ = write!(
                std::io::stderr().lock(),
                "{}",
                out.render_report(std::io::stderr().is_terminal())
            );
        }
    }
}

/// Exit 1 if `out` has errors.
pub(crate) fn exit(out: &Output) -> ExitCode {
    if out.has_errors() { ExitCode::from(1) } else { ExitCode::SUCCESS }
}

/// Report `e` as an error and exit 1.
pub(crate) fn fail(e: impl std::fmt::Display) -> ExitCode {
    eprintln!("error: {e}");
    ExitCode::from(1)
}
