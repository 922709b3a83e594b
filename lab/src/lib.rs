//! What the lab's programs share: the generated Kenney hall, the anchor stage with the shipped
//! prior, and the engine's parameters from `ENGINE=FILE.ron` (the format `choreo run --engine`
//! reads; `lab/engines/` holds the variants the docs measure).

/// The project's root (where `assets/`, `scripts/` and `tests/fixtures/` are), one folder above
/// this package; `../shared` is beside it.
pub const ROOT: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/..");

#[path = "../../tests/common/room.rs"]
pub mod room;

use choreo::engine::run::EngineParams;
use choreo::lang::Output;

/// `out` with its anchor poses solved by the shipped prior, as `choreo run` does.
pub fn anchored(mut out: Output) -> Output {
    choreo::anchors::solve(
        &mut out,
        choreo::ik::AnchorSolver::shipped().expect("the shipped prior loads"),
    );
    out
}

/// The engine's parameters: the RON file `ENGINE` names, else the defaults.
pub fn engine() -> EngineParams {
    match std::env::var("ENGINE") {
        Ok(path) => EngineParams::load(std::path::Path::new(&path))
            .unwrap_or_else(|e| panic!("ENGINE: {e}")),
        Err(_) => EngineParams::default(),
    }
}
