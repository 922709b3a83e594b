//! Training loops: `choreo train walknet` (`walknet`). Runs checkpoint as they go and resume
//! from the last checkpoint, so a long run can be stopped and continued later.

pub mod walknet;
