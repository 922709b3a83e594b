//! The `choreo` command line: one file per command under `cmd/`, the arguments several commands
//! share in `args`. Each command reads its inputs, calls the library and reports; nothing here
//! knows how a step works inside.

/// Standard output that tolerates a closed pipe (`choreo plan x | head`): `println!` would
/// panic there.
macro_rules! out {
    ($($t:tt)*) => {{
        use std::io::Write as _;
        let _ = write!(std::io::stdout().lock(), $($t)*);
    }};
}
macro_rules! outln {
    ($($t:tt)*) => {{
        use std::io::Write as _;
        let _ = writeln!(std::io::stdout().lock(), $($t)*);
    }};
}

mod args;
mod cmd;

use clap::{Parser, Subcommand};
use std::process::ExitCode;

#[derive(Parser)]
#[command(name = "choreo", version, about = "Script human motion in 3D scenes", long_about = None)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Check a script against its scene; print only diagnostics (exit 1 on errors).
    Check(cmd::check::Args),
    /// Compile a script to its action plan and print it as RON.
    Plan(cmd::plan::Args),
    /// Run a script end to end and write the motion (.usda, .bvh, .npz, .html).
    Run(cmd::run::Args),
    /// Convert one motion clip (BVH, ASF/AMC, AMASS .npz; gzip or not) to our skeleton and
    /// write it (.usda, .bvh, .npz, .html).
    Convert(cmd::convert::Args),
    /// Measure a motion file (.usda written by choreo, or any clip `convert` reads): foot
    /// skate, jitter; with --scene, frames inside geometry.
    Eval(cmd::eval::Args),
    /// Print the engine's parameters as RON (the defaults, or --engine and flags applied).
    Engine(cmd::engine::Args),
    /// Motion data: `choreo data report [DIR]` retargets every clip and measures it.
    Data {
        #[command(subcommand)]
        command: cmd::data::Command,
    },
    /// Time the motion engine on this machine.
    Bench {
        #[command(subcommand)]
        what: cmd::bench::Command,
    },
    /// Train a network; resumes from the checkpoint in --out if there is one.
    Train {
        #[command(subcommand)]
        net: cmd::train::Command,
    },
    /// List a scene's objects, categories, sizes and the surfaces actions can use.
    Scene(cmd::scene::Args),
}

pub fn main() -> ExitCode {
    match Cli::parse().command {
        Command::Check(a) => cmd::check::run(a),
        Command::Plan(a) => cmd::plan::run(a),
        Command::Run(a) => cmd::run::run(a),
        Command::Convert(a) => cmd::convert::run(a),
        Command::Eval(a) => cmd::eval::run(a),
        Command::Engine(a) => cmd::engine::run(a),
        Command::Data { command } => cmd::data::run(command),
        Command::Bench { what } => cmd::bench::run(what),
        Command::Train { net } => cmd::train::run(net),
        Command::Scene(a) => cmd::scene::run(a),
    }
}
