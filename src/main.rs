//! The `choreo` command line.

use choreo::cli;
use std::process::ExitCode;

fn main() -> ExitCode {
    // candle asks for its thread count before every matrix product; unless RAYON_NUM_THREADS is
    // set, that means reading /proc/cpuinfo each time. And one thread is faster for what runs
    // the networks one window at a time (measured on two cores: WalkNet 2.28 ms per frame on one
    // thread, 4.38 ms unset, 3.66 ms on two; IK 0.32 s per anchor, 0.69 s unset). Training
    // keeps every core. Set here, before any thread exists, so setting it is sound.
    if std::env::var_os("RAYON_NUM_THREADS").is_none() {
        let training = std::env::args().nth(1).is_some_and(|c| c == "train");
        let n = if training {
            std::thread::available_parallelism().map(|n| n.get()).unwrap_or(1)
        } else {
            1
        };
        // SAFETY: no other thread has been started yet.
        unsafe { std::env::set_var("RAYON_NUM_THREADS", n.to_string()) };
    }
    cli::main()
}
