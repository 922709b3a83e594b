//! Training loops: `choreo train walknet` (`walknet`) and `choreo train prior` (`prior`). Runs checkpoint as they go and resume
//! from the last checkpoint, so a long run can be stopped and continued later.

pub mod common;
pub mod feet;
pub mod prior;
pub mod transnet;
pub mod walknet;
