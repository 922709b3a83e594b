//! The motion engine: executes a plan. Walking along a path's goals with WalkNet (`walk`), one
//! frame per network call in the goal-centric canonical frame (paper §3.5), aimed a fixed
//! distance ahead along the path (`pursuit`), its end bent onto the last goal (`arrival`); transitions into
//! and out of anchor poses with TransNet (`transition`, §3.6); the chaining of walks,
//! transitions and holds (`run`, §3.7); the joins of infilled frames to the frames on either
//! side (`continuity`); and the passes over the generated frames, one pipeline (`passes`:
//! `smooth`, `sidestep`, `contact` with `swing`, `arms`; `obstacle` holds what the clearance
//! passes share).

pub mod arms;
pub mod arrival;
pub mod contact;
pub mod continuity;
pub mod obstacle;
pub mod passes;
pub mod pursuit;
pub mod run;
pub mod sidestep;
pub mod smooth;
pub mod swing;
pub mod transition;
pub mod walk;
