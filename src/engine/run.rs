//! Executing a plan. So far its walks: each `Walk` step's goals are followed with WalkNet from
//! a seed walk placed at the start. Actions and waits need TransNet (transitions into and out
//! of anchor poses), which is not built yet: a plan with them is refused, not faked.

use super::contact::{lock_feet, FootLock};
use super::walk::{follow, place_seed, WalkModel, WalkParams};
use crate::motion::Motion;
use crate::nav::Goal;
use crate::plan::{Plan, Step};
use glam::Vec3;

const SEED: &[u8] = include_bytes!("../../assets/motion/seed_walk.npz");

#[derive(Debug, thiserror::Error)]
pub enum EngineError {
    #[error("line {line}: {what} needs TransNet (transitions into and out of poses), which is not built yet; plans of `walk_to` statements run")]
    NotBuilt { line: usize, what: String },
    #[error("line {line}: WalkNet did not reach goal {goal} of {goals} of this walk")]
    Stuck { line: usize, goal: usize, goals: usize },
    #[error("{0}")]
    Net(#[from] candle_core::Error),
}

/// The seed walk (one second of real walking, last frame at the origin facing +Z).
pub fn seed_walk() -> Motion {
    crate::data::amass::from_bytes("assets/motion/seed_walk.npz", SEED, false).expect("assets/motion/seed_walk.npz is built by `cargo run --example make_seed`")
}

/// The motion of a plan, and which frames animate which statement.
pub struct Performance {
    pub motion: Motion,
    pub segments: Vec<Segment>,
}

/// Frames `frames` of the motion perform the statement on `line`.
#[derive(Clone, Debug)]
pub struct Segment {
    pub line: usize,
    pub frames: std::ops::Range<usize>,
}

/// How the engine runs: the walking parameters, then the passes over the generated frames:
/// temporal smoothing and the foot contact pass (`None`: feet as the network put them).
#[derive(Clone, Copy, Debug)]
pub struct EngineParams {
    pub walk: WalkParams,
    /// σ, in frames, of the Gaussian that smooths the generated motion (`smooth`); 0: none.
    pub smoothing: f32,
    pub foot_lock: Option<FootLock>,
}

impl Default for EngineParams {
    fn default() -> Self {
        EngineParams { walk: WalkParams::default(), smoothing: DEFAULT_SMOOTHING, foot_lock: Some(FootLock::default()) }
    }
}

/// σ of the smoothing, in frames (tuned with `examples/walk_metrics.rs`).
pub const DEFAULT_SMOOTHING: f32 = 1.5;

pub fn run(plan: &Plan, model: &WalkModel, params: EngineParams) -> Result<Performance, EngineError> {
    // Refuse before spending any time on the walks.
    for step in &plan.steps {
        match step {
            Step::Act(a) => return Err(EngineError::NotBuilt { line: a.line, what: format!("`{}`", a.action) }),
            Step::Wait(w) => return Err(EngineError::NotBuilt { line: w.line, what: "`wait`".into() }),
            Step::Walk(_) => {}
        }
    }
    let start = Vec3::from_array(plan.start.position);
    let facing = Vec3::from_array(plan.start.facing);
    let seed = place_seed(&seed_walk(), start, facing);
    let mut all = seed.clone();
    let k = seed.len();
    let mut segments = Vec::new();
    for step in &plan.steps {
        match step {
            Step::Walk(w) => {
                let goals = walking_goals(w);
                let (m, reached) = follow(model, &all, &goals, params.walk)?;
                segments.push(Segment { line: w.line, frames: all.len() - k..all.len() - k + m.len() });
                all.root.extend(m.root);
                all.rotations.extend(m.rotations);
                if reached < goals.len() {
                    return Err(EngineError::Stuck { line: w.line, goal: reached + 1, goals: goals.len() });
                }
            }
            Step::Act(a) => return Err(EngineError::NotBuilt { line: a.line, what: format!("`{}`", a.action) }),
            Step::Wait(w) => return Err(EngineError::NotBuilt { line: w.line, what: "`wait`".into() }),
        }
    }
    // Smoothed with the seed in front, so that the first frames have their past.
    let all = super::smooth::smooth(&all, params.smoothing);
    let mut motion = Motion { fps: all.fps, root: all.root[k..].to_vec(), rotations: all.rotations[k..].to_vec() };
    if let Some(lock) = params.foot_lock {
        motion = lock_feet(&motion, plan.scene.floor_height, lock);
    }
    Ok(Performance { motion, segments })
}

/// The goals WalkNet follows for a walk. The plan's last goal faces the way the body should end
/// up (towards the object it walked to), which can be across the path; WalkNet arrives along
/// the path instead, and turning to face the object is the transition's job.
fn walking_goals(w: &crate::plan::Walk) -> Vec<Goal> {
    let mut goals: Vec<Goal> = w.goals.iter().map(|g| Goal { position: Vec3::from_array(g.position), tangent: Vec3::from_array(g.tangent) }).collect();
    let from = goals.len().checked_sub(2).map_or(Vec3::from_array(w.from), |i| goals[i].position);
    if let Some(last) = goals.last_mut() {
        let along = (last.position - from).with_y(0.0);
        if along.length() > 1e-3 {
            last.tangent = along.normalize();
        }
    }
    goals
}
