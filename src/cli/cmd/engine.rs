//! `choreo engine [--engine FILE] [flags]`: the engine parameters `choreo run` would use with the
//! same options, as RON: a file to copy, change and pass back with `--engine`.

use crate::cli::args::EngineArgs;
use std::process::ExitCode;

#[derive(clap::Args)]
pub struct Args {
    #[command(flatten)]
    pub engine: EngineArgs,
}

pub fn run(a: Args) -> ExitCode {
    match a.engine.params() {
        Ok(p) => {
            outln!("{}", p.to_ron());
            ExitCode::SUCCESS
        }
        Err(e) => super::fail(e),
    }
}
