//! The motion engine: executes a plan. So far: walking along a path's goals with WalkNet
//! (`walk`), one frame per network call in the goal-centric canonical frame (paper §3.5).

pub mod run;
pub mod walk;
pub mod contact;
pub mod smooth;
pub mod transition;
