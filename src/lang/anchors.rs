//! An action's keypoints become its anchor pose (inverse kinematics on the shipped pose
//! prior, [`crate::ik`]); keypoints no pose of the body meets become a diagnostic at the
//! statement, instead of an unnatural pose in the output (the paper's stated limitation).
//!
//! The solve is done in the action's own frame — standing point at the origin on the floor,
//! facing +Z, keypoints to the millimetre — and remembered: a pose does not depend on where in
//! the room it is taken, and scripts repeat their actions (`sit on couch` twice costs one
//! solve, about 0.4 s).

use super::diagnostic::{codes, Diagnostic};
use super::source::Span;
use crate::body::joints::{joint_index, JOINT_NAMES};
use crate::ik::{self, Problem, Verdict};
use crate::plan::{self, p3, Anchor};
use glam::{Quat, Vec3};
use std::collections::{BTreeMap, HashMap};
use std::sync::{Mutex, OnceLock};

type Key = Vec<(usize, [i32; 3])>;

/// The solution in the action's frame, by keypoints in that frame (mm).
fn solve_local(key: &Key) -> Result<ik::Solution, String> {
    static CACHE: OnceLock<Mutex<HashMap<Key, Result<ik::Solution, String>>>> = OnceLock::new();
    let cache = CACHE.get_or_init(Default::default);
    if let Some(hit) = cache.lock().ok().and_then(|c| c.get(key).cloned()) {
        return hit;
    }
    let kps: Vec<(usize, Vec3)> = key.iter().map(|(j, p)| (*j, Vec3::new(p[0] as f32, p[1] as f32, p[2] as f32) / 1000.0)).collect();
    let result = ik::Prior::shipped()
        .and_then(|prior| ik::solve(prior, &Problem { seat: ik::seat_of(&kps, 0.0), keypoints: kps, facing: Vec3::Z, floor: 0.0, seed: None }, &ik::Options::default()))
        .map_err(|e| e.to_string());
    if let Ok(mut c) = cache.lock() {
        c.insert(key.clone(), result.clone());
    }
    result
}

/// An action waiting for its anchor: solved all together when the script has run, so that
/// distinct poses are solved on all cores and repeated ones once.
pub(super) struct Pending {
    /// Index of the action's step in the plan.
    pub step: usize,
    key: Key,
    turn: Quat,
    origin: Vec3,
    action: String,
    span: Span,
}

pub(super) fn request(step: usize, action: &str, keypoints: &BTreeMap<String, Vec3>, here: Vec3, facing: Vec3, floor: f32, span: Span) -> Pending {
    let turn = Quat::from_rotation_y(facing.x.atan2(facing.z));
    let origin = Vec3::new(here.x, floor, here.z);
    let key: Key = keypoints
        .iter()
        .filter_map(|(j, p)| joint_index(j).map(|i| (i, (turn.inverse() * (*p - origin) * 1000.0).round().to_array().map(|c| c as i32))))
        .collect();
    Pending { step, key, turn, origin, action: action.to_string(), span }
}

/// Solve every pending anchor; attach each to its step, or return its diagnostic, in the
/// order the actions came.
pub(super) fn resolve(pending: Vec<Pending>, steps: &mut [plan::Step]) -> Vec<Diagnostic> {
    let mut distinct: Vec<&Key> = Vec::new();
    for p in &pending {
        if !distinct.contains(&&p.key) {
            distinct.push(&p.key);
        }
    }
    let workers = std::thread::available_parallelism().map(|n| n.get()).unwrap_or(1).min(distinct.len()).max(1);
    std::thread::scope(|s| {
        for w in 0..workers {
            let keys: Vec<&Key> = distinct.iter().copied().skip(w).step_by(workers).collect();
            s.spawn(move || {
                for k in keys {
                    let _ = solve_local(k);
                }
            });
        }
    });
    let mut diags = Vec::new();
    for p in pending {
        match finish(&p) {
            Ok(anchor) => {
                if let Some(plan::Step::Act(a)) = steps.get_mut(p.step) {
                    a.anchor = Some(anchor);
                }
            }
            Err(d) => diags.push(d),
        }
    }
    diags
}

fn finish(p: &Pending) -> Result<Anchor, Diagnostic> {
    let (action, span) = (p.action.as_str(), p.span);
    let mut s = solve_local(&p.key).map_err(|e| Diagnostic::error(codes::IMPOSSIBLE_POSE, format!("the anchor pose of `{action}` could not be solved: {e}")).at(span, "here"))?;
    s.root = p.turn * s.root + p.origin;
    s.rotations[0] = (p.turn * s.rotations[0]).normalize();
    let closest: Vec<String> = s.errors.iter().map(|&(j, e)| format!("`{}` {:.0} cm", JOINT_NAMES[j], e * 100.0)).collect();
    let fail = |message: String, help: String| {
        Diagnostic::error(codes::IMPOSSIBLE_POSE, message)
            .at(span, "no natural pose of the body meets these keypoints")
            .help(help)
            .note(format!("the closest natural pose misses the keypoints by {}", closest.join(", ")))
    };
    match &s.verdict {
        Verdict::Met => {}
        Verdict::Missed { joint, error } => {
            return Err(fail(
                format!("`{action}` cannot be posed: `{joint}` stays {error:.2} m from its keypoint"),
                "the closest pose the body can take still misses it; bring the keypoints closer together or nearer to where the body stands".into(),
            ))
        }
        Verdict::BelowFloor { joint, depth } => {
            return Err(fail(format!("`{action}` cannot be posed: `{joint}` would go {depth:.2} m into the floor"), "raise the keypoints or let the body stand closer".into()))
        }
        Verdict::Unnatural(v) => {
            return Err(fail(format!("`{action}` can only be posed unnaturally: `{}` {}", v.joint, v.what), "move the keypoints so that the body can meet them without that joint leaving its range".into()))
        }
    }
    Ok(Anchor {
        root: p3(s.root),
        rotations: s.rotations.iter().map(|q| [q.x, q.y, q.z, q.w].map(|c| (c * 10_000.0).round() / 10_000.0)).collect(),
        errors: s.errors.iter().map(|&(j, e)| (JOINT_NAMES[j].to_string(), plan::round(e))).collect(),
    })
}
