//! `choreo check SCRIPT`: the diagnostics of a script, and nothing else.

use super::{compile, exit, report};
use crate::cli::args::ScriptArgs;
use std::process::ExitCode;

#[derive(clap::Args)]
pub struct Args {
    #[command(flatten)]
    pub script: ScriptArgs,
    /// Skip solving the anchor poses: name resolution, paths and the feasibility checks only,
    /// with no network (what an editor runs on every change).
    #[arg(long)]
    pub no_anchors: bool,
}

pub fn run(a: Args) -> ExitCode {
    let out = compile(&a.script, !a.no_anchors);
    report(&out, a.script.format);
    exit(&out)
}
