//! The `choreo` command line.

use choreo::cli;
use std::process::ExitCode;

fn main() -> ExitCode {
    cli::main()
}
