//! choreo: a declarative language for human motion in 3D scenes.
//!
//! Data flows one way: `lang` (text → AST → [`plan::Plan`], resolving names against a
//! [`scene::Scene`], planning walks with [`nav`] and solving anchor poses with [`ik`]) → engine
//! → motion → export. Each module
//! owns one step; see `docs/architecture.md`.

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
