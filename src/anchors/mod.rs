//! The anchor stage, between the compiled plan and the engine: every action's keypoints become
//! its anchor pose, or a diagnostic at the statement when no natural pose of the body meets them
//! (instead of an unnatural pose in the output, the paper's stated limitation).
//!
//! The front end knows no network. It records what each action asks for
//! ([`crate::lang::AnchorRequest`]); this stage hands the requests to a [`PoseSolver`] — the
//! pose prior's inverse kinematics in [`crate::ik`], or anything else that can pose a body — and
//! turns the answers into anchors and diagnostics. `choreo check --no-anchors` and an editor
//! stop before it.
//!
//! A pose is solved in the action's own frame — standing point at the origin on the floor,
//! facing +Z, keypoints to the millimetre: a pose does not depend on where in the room it is
//! taken, and scripts repeat their actions (`sit on couch` twice costs one solve).

use crate::body::JOINTS;
use crate::body::joints::JOINT_NAMES;
use crate::body::limits::Violation;
use crate::lang::diagnostic::{Diagnostic, codes};
use crate::lang::{AnchorRequest, Output};
use crate::plan::{self, Anchor, p3};
use glam::{Quat, Vec3};
use std::collections::HashMap;
use std::sync::Mutex;

/// What a solver says of the pose it found.
#[derive(Clone, Debug, PartialEq)]
pub enum Verdict {
    Met,
    /// A keypoint stays this far (m) from its target.
    Missed {
        joint: &'static str,
        error: f32,
    },
    /// A foot joint ends this far (m) below where it stands.
    BelowFloor {
        joint: &'static str,
        depth: f32,
    },
    /// The pose leaves the data's joint ranges.
    Unnatural(Violation),
}

/// A pose in the action's own frame.
#[derive(Clone, Debug)]
pub struct LocalPose {
    pub root: Vec3,
    /// Local rotations; joint 0's is the root's orientation.
    pub rotations: [Quat; JOINTS],
    /// Per keypoint (joint index), the distance (m) from its target.
    pub errors: Vec<(usize, f32)>,
    pub verdict: Verdict,
}

/// Poses a body to meet keypoints given in the action's own frame (metres; the standing point
/// at the origin on a floor at y = 0, the body facing +Z). Called from several threads at once.
pub trait PoseSolver: Sync {
    /// The closest natural pose to `keypoints` (joint index, position) and its verdict; `Err`
    /// when the solver itself fails (a back-end error, as text for the diagnostic).
    fn solve(&self, keypoints: &[(usize, Vec3)]) -> Result<LocalPose, String>;
}

/// Solve every request of `out` with `solver`: attach each anchor to its step of the plan, or add
/// its diagnostic, in the order the actions came. A plan with a failed anchor is no plan.
pub fn solve(out: &mut Output, solver: &dyn PoseSolver) {
    type Key = Vec<(usize, [i32; 3])>;
    let requests = std::mem::take(&mut out.anchor_requests);
    let mut distinct: Vec<&[(usize, [i32; 3])]> = Vec::new();
    for r in &requests {
        if !distinct.contains(&r.key.as_slice()) {
            distinct.push(&r.key);
        }
    }
    // Distinct poses on all cores, repeated ones once.
    let solved: Mutex<HashMap<Key, Result<LocalPose, String>>> = Mutex::default();
    let workers = std::thread::available_parallelism()
        .map(|n| n.get())
        .unwrap_or(1)
        .min(distinct.len())
        .max(1);
    std::thread::scope(|s| {
        for w in 0..workers {
            let keys: Vec<&[(usize, [i32; 3])]> =
                distinct.iter().copied().skip(w).step_by(workers).collect();
            let solved = &solved;
            s.spawn(move || {
                for k in keys {
                    let kps: Vec<(usize, Vec3)> = k
                        .iter()
                        .map(|(j, p)| {
                            (*j, Vec3::new(p[0] as f32, p[1] as f32, p[2] as f32) / 1000.0)
                        })
                        .collect();
                    let result = solver.solve(&kps);
                    if let Ok(mut m) = solved.lock() {
                        m.insert(k.to_vec(), result);
                    }
                }
            });
        }
    });
    let solved = solved.into_inner().unwrap_or_default();
    for r in &requests {
        let result =
            solved.get(&r.key).cloned().unwrap_or_else(|| Err("the solver did not answer".into()));
        match finish(r, result) {
            Ok(anchor) => {
                if let Some(plan::Step::Act(a)) =
                    out.plan.as_mut().and_then(|p| p.steps.get_mut(r.step))
                {
                    a.anchor = Some(anchor);
                }
            }
            Err(d) => out.diagnostics.push(d),
        }
    }
    if out.has_errors() {
        out.plan = None;
    }
}

fn finish(r: &AnchorRequest, solved: Result<LocalPose, String>) -> Result<Anchor, Diagnostic> {
    let (action, span) = (r.action.as_str(), r.span);
    let mut s = solved.map_err(|e| {
        Diagnostic::error(
            codes::IMPOSSIBLE_POSE,
            format!("the anchor pose of `{action}` could not be solved: {e}"),
        )
        .at(span, "here")
    })?;
    s.root = r.turn * s.root + r.origin;
    s.rotations[0] = (r.turn * s.rotations[0]).normalize();
    let closest: Vec<String> = s
        .errors
        .iter()
        .map(|&(j, e)| format!("`{}` {:.0} cm", JOINT_NAMES[j], e * 100.0))
        .collect();
    let fail = |message: String, help: String| {
        Diagnostic::error(codes::IMPOSSIBLE_POSE, message)
            .at(span, "no natural pose of the body meets these keypoints")
            .help(help)
            .note(format!(
                "the closest natural pose misses the keypoints by {}",
                closest.join(", ")
            ))
    };
    match &s.verdict {
        Verdict::Met => {}
        Verdict::Missed { joint, error } => {
            return Err(fail(
                format!("`{action}` cannot be posed: `{joint}` stays {error:.2} m from its keypoint"),
                "the closest pose the body can take still misses it; bring the keypoints closer together or nearer to where the body stands".into(),
            ));
        }
        Verdict::BelowFloor { joint, depth } => {
            return Err(fail(
                format!(
                    "`{action}` cannot be posed: `{joint}` would go {depth:.2} m into the floor"
                ),
                "raise the keypoints or let the body stand closer".into(),
            ));
        }
        Verdict::Unnatural(v) => {
            return Err(fail(format!("`{action}` can only be posed unnaturally: `{}` {}", v.joint, v.what), "move the keypoints so that the body can meet them without that joint leaving its range".into()));
        }
    }
    Ok(Anchor {
        root: p3(s.root),
        rotations: s
            .rotations
            .iter()
            .map(|q| [q.x, q.y, q.z, q.w].map(|c| (c * 10_000.0).round() / 10_000.0))
            .collect(),
        errors: s
            .errors
            .iter()
            .map(|&(j, e)| (JOINT_NAMES[j].to_string(), plan::round(e)))
            .collect(),
    })
}
