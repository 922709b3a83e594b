//! `choreo plan SCRIPT`: the compiled plan as RON, on standard output or in a file.

use super::{compile, exit, fail, report};
use crate::cli::args::{Format, ScriptArgs};
use std::path::PathBuf;
use std::process::ExitCode;

#[derive(clap::Args)]
pub struct Args {
    #[command(flatten)]
    pub script: ScriptArgs,
    /// Write the plan here instead of standard output.
    #[arg(short, long)]
    pub output: Option<PathBuf>,
    /// Leave the actions' anchor poses out of the plan (no network needed).
    #[arg(long)]
    pub no_anchors: bool,
}

pub fn run(a: Args) -> ExitCode {
    let out = compile(&a.script, !a.no_anchors);
    report(&out, a.script.format);
    let Some(plan) = &out.plan else { return exit(&out) };
    if a.script.format == Format::Human && !a.no_anchors {
        for line in plan.anchor_report() {
            eprintln!("{line}");
        }
    }
    let text = plan.to_ron();
    match a.output {
        Some(path) => {
            if let Err(e) = crate::files::write_atomically(&path, text.as_bytes()) {
                return fail(format!("cannot write `{}`: {e}", path.display()));
            }
        }
        None => outln!("{text}"),
    }
    ExitCode::SUCCESS
}
