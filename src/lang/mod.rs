//! The choreo language: text → AST (pest) → checked, resolved [`crate::plan::Plan`], with
//! diagnostics (ariadne) for everything that can go wrong on the way.

pub mod actions;
mod anchor_request;
pub mod ast;
mod body;
pub mod checks;
pub mod compile;
pub mod diagnostic;
pub mod eval;
pub mod names;
pub mod parse;
mod report;
mod run;
pub mod source;
pub mod stdlib;
pub mod value;

pub use anchor_request::AnchorRequest;
pub use compile::{Options, Output, compile_path, compile_source};
pub use diagnostic::{Diagnostic, Severity, codes};
