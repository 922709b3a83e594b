//! The integration tests, in one binary (one link of the whole crate, not one per file, which
//! on two cores is minutes of a clean build). Each module is one area; `common` holds what they
//! share, `usd` the usd-core validation.

mod common;
#[path = "common/room.rs"]
mod room;
mod usd;

mod anchors;
mod architecture;
mod arm_clearance;
mod chaining;
mod cli;
mod diagnostics;
mod example_scripts;
mod export;
mod files;
mod html;
mod metrics;
mod navigation;
mod pose_prior;
mod robustness;
mod shared_mocap;
mod sidestep;
mod statements;
mod transnet_recovery;
mod transnet_train;
mod walk_engine;
mod walk_pace;
mod walknet_train;
