//! Executing a plan. So far its walks: each `Walk` step's goals are followed with WalkNet from
//! a seed walk placed at the start. Actions and waits need TransNet (transitions into and out
//! of anchor poses), which is not built yet: a plan with them is refused, not faked.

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

pub fn run(plan: &Plan, model: &WalkModel, params: WalkParams) -> Result<Motion, EngineError> {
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
    for step in &plan.steps {
        match step {
            Step::Walk(w) => {
                let goals: Vec<Goal> = w.goals.iter().map(|g| Goal { position: Vec3::from_array(g.position), tangent: Vec3::from_array(g.tangent) }).collect();
                let (m, reached) = follow(model, &all, &goals, params)?;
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
    let k = seed.len();
    Ok(Motion { fps: all.fps, root: all.root[k..].to_vec(), rotations: all.rotations[k..].to_vec() })
}
