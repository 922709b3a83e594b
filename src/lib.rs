//! choreo: a declarative language for human motion in 3D scenes.
//!
//! Data flows one way, one stage per module: [`lang`] (text → AST → [`plan::Plan`], resolving
//! names against a [`scene::Scene`] and planning walks with [`nav`]) → [`anchors`] (each action's
//! anchor pose, by a [`anchors::PoseSolver`] such as [`ik::AnchorSolver`]) → [`engine`] (the
//! networks of [`nets`], then one pipeline of passes) → [`export`] (USD, BVH, npz, HTML). The
//! front end knows no network. See `docs/architecture.md`.

pub mod anchors;
pub mod body;
pub mod cli;
pub mod data;
pub mod engine;
pub mod eval;
pub mod export;
pub mod files;
pub mod ik;
pub mod lang;
pub mod motion;
pub mod nav;
pub mod nets;
pub mod npz;
pub mod plan;
pub mod scene;
pub mod train;
