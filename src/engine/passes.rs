//! The passes over the generated frames, as one pipeline: the engine, `choreo eval`, the
//! benchmarks and the metric programs all run [`apply`], so a figure measured on the pipeline
//! is a figure of what `choreo run` writes.
//!
//! Each pass is a [`Pass`] over the whole motion with one [`Context`]; each is switched off the
//! same way, by leaving it out of [`Passes`] (`None`). In order:
//!
//! 1. **smoothing** (`smooth`): a zero-phase Gaussian over the root and every rotation, read with
//!    the seed walk in front so that the first frames have their past; holds keep their frames;
//! 2. **sidestep** (`sidestep`): the whole body moved across its heading, by the least that
//!    clears it, where a leg, the hips or the torso would touch furniture (needs the scene);
//! 3. **foot contacts** (`contact`): planted feet pinned, with swinging feet lifted to real
//!    walking's clearance inside the same pass (`swing`, [`FootLock::swing_lift`]);
//! 4. **arm clearance** (`arms`): an arm that would swing into a wall turned in at the shoulder
//!    (needs the scene).

use super::arms::{ArmClearance, clear_arms};
use super::contact::{FootLock, lock_feet_holding};
use super::sidestep::{Sidestep, sidestep};
use crate::motion::Motion;
use crate::nav::Grid;
use serde::{Deserialize, Serialize};

/// What every pass may read besides the motion.
pub struct Context<'a> {
    /// The frames before the motion (the seed walk), which smoothing reads as its past.
    pub lead_in: &'a Motion,
    /// The floor's height (metres).
    pub floor: f32,
    /// The walking grid of the scene, for the clearance passes; `None`: no scene geometry.
    pub obstacles: Option<&'a Grid>,
    /// Per frame: an action's hold, its anchor pose (left as it is). Shorter than the motion:
    /// the frames past its end are not held.
    pub held: &'a [bool],
    /// Per frame: where the engine placed the body, which the clearance passes may move (all
    /// but an action's approach, hold and the transition out of a hold). Shorter than the
    /// motion: the frames past its end may move.
    pub engine_placed: &'a [bool],
}

/// One pass over the generated frames.
pub trait Pass {
    /// The pass's name in `Passes` and in reports.
    fn name(&self) -> &'static str;
    fn apply(&self, motion: Motion, cx: &Context) -> Motion;
}

/// The zero-phase Gaussian of `smooth`, σ in frames.
#[derive(Clone, Copy, Debug, Serialize, Deserialize, PartialEq)]
pub struct Smoothing {
    pub sigma: f32,
}

/// σ of the smoothing, in frames (tuned with `walk_metrics`).
pub const DEFAULT_SMOOTHING: f32 = 1.5;

impl Default for Smoothing {
    fn default() -> Self {
        Smoothing { sigma: DEFAULT_SMOOTHING }
    }
}

impl Pass for Smoothing {
    fn name(&self) -> &'static str {
        "smoothing"
    }
    fn apply(&self, motion: Motion, cx: &Context) -> Motion {
        // Smoothed with the seed in front, so that the first frames have their past. A hold is
        // the anchor pose itself, with no network noise to smooth: it keeps its frames exactly,
        // and the transitions on either side are smoothed towards it.
        let k = cx.lead_in.len();
        let mut all = cx.lead_in.clone();
        all.root.extend_from_slice(&motion.root);
        all.rotations.extend_from_slice(&motion.rotations);
        let mut smoothed = super::smooth::smooth(&all, self.sigma);
        for (f, _) in cx.held.iter().enumerate().filter(|(f, h)| **h && *f < motion.len()) {
            smoothed.root[f + k] = all.root[f + k];
            smoothed.rotations[f + k] = all.rotations[f + k];
        }
        Motion {
            fps: smoothed.fps,
            root: smoothed.root[k..].to_vec(),
            rotations: smoothed.rotations[k..].to_vec(),
        }
    }
}

impl Pass for Sidestep {
    fn name(&self) -> &'static str {
        "sidestep"
    }
    fn apply(&self, motion: Motion, cx: &Context) -> Motion {
        match cx.obstacles {
            Some(grid) => sidestep(&motion, grid, *self, cx.engine_placed).0,
            None => motion,
        }
    }
}

impl Pass for FootLock {
    fn name(&self) -> &'static str {
        "foot_lock"
    }
    fn apply(&self, motion: Motion, cx: &Context) -> Motion {
        lock_feet_holding(&motion, cx.floor, *self, cx.held)
    }
}

impl Pass for ArmClearance {
    fn name(&self) -> &'static str {
        "arm_clearance"
    }
    fn apply(&self, motion: Motion, cx: &Context) -> Motion {
        match cx.obstacles {
            Some(grid) => clear_arms(&motion, grid, *self, cx.engine_placed).0,
            None => motion,
        }
    }
}

/// The passes that run, in the pipeline's order; `None` leaves one out.
#[derive(Clone, Copy, Debug, Serialize, Deserialize, PartialEq)]
#[serde(default, deny_unknown_fields)]
pub struct Passes {
    pub smoothing: Option<Smoothing>,
    pub sidestep: Option<Sidestep>,
    pub foot_lock: Option<FootLock>,
    pub arm_clearance: Option<ArmClearance>,
}

impl Default for Passes {
    fn default() -> Self {
        Passes {
            smoothing: Some(Smoothing::default()),
            sidestep: Some(Sidestep::default()),
            foot_lock: Some(FootLock::default()),
            arm_clearance: Some(ArmClearance::default()),
        }
    }
}

impl Passes {
    /// None of them: the networks' own frames.
    pub const NONE: Passes =
        Passes { smoothing: None, sidestep: None, foot_lock: None, arm_clearance: None };

    /// The passes that run, in order.
    pub fn pipeline(&self) -> Vec<&dyn Pass> {
        let mut out: Vec<&dyn Pass> = Vec::new();
        if let Some(p) = &self.smoothing {
            out.push(p);
        }
        if let Some(p) = &self.sidestep {
            out.push(p);
        }
        if let Some(p) = &self.foot_lock {
            out.push(p);
        }
        if let Some(p) = &self.arm_clearance {
            out.push(p);
        }
        out
    }
}

/// Run every pass of `passes` over `motion`, in order.
pub fn apply(motion: Motion, cx: &Context, passes: &Passes) -> Motion {
    passes.pipeline().into_iter().fold(motion, |m, pass| pass.apply(m, cx))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_pipeline_runs_its_passes_in_order_and_none_leaves_one_out() {
        let names: Vec<&str> = Passes::default().pipeline().iter().map(|p| p.name()).collect();
        assert_eq!(names, ["smoothing", "sidestep", "foot_lock", "arm_clearance"]);
        assert!(Passes::NONE.pipeline().is_empty());
        let some = Passes { sidestep: None, ..Passes::default() };
        let names: Vec<&str> = some.pipeline().iter().map(|p| p.name()).collect();
        assert_eq!(names, ["smoothing", "foot_lock", "arm_clearance"]);
    }

    #[test]
    fn with_no_pass_the_motion_is_the_networks() {
        let m = crate::engine::walk::seed_walk();
        let cx =
            Context { lead_in: &m, floor: 0.0, obstacles: None, held: &[], engine_placed: &[] };
        assert_eq!(apply(m.clone(), &cx, &Passes::NONE), m);
    }
}
