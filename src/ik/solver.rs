//! The pose prior's inverse kinematics as the anchor stage's [`PoseSolver`].

use super::{Options, Prior, Problem, seat_of, solve};
use crate::anchors::{LocalPose, PoseSolver};
use glam::Vec3;
use std::collections::HashMap;
use std::sync::{Mutex, OnceLock};

type Memo = HashMap<Vec<(usize, [u32; 3])>, Result<LocalPose, String>>;

/// Anchor poses by [`solve`] on a prior, remembered: an editor or a batch compiles the same
/// actions again and again.
pub struct AnchorSolver<'p> {
    prior: &'p Prior,
    options: Options,
    memo: Mutex<Memo>,
}

impl<'p> AnchorSolver<'p> {
    pub fn new(prior: &'p Prior, options: Options) -> Self {
        AnchorSolver { prior, options, memo: Mutex::default() }
    }

    /// The shipped prior with the default options, one for the whole process.
    pub fn shipped() -> Result<&'static AnchorSolver<'static>, String> {
        static S: OnceLock<Result<AnchorSolver<'static>, String>> = OnceLock::new();
        S.get_or_init(|| {
            Prior::shipped()
                .map(|p| AnchorSolver::new(p, Options::default()))
                .map_err(|e| e.to_string())
        })
        .as_ref()
        .map_err(Clone::clone)
    }
}

impl PoseSolver for AnchorSolver<'_> {
    fn solve(&self, keypoints: &[(usize, Vec3)]) -> Result<LocalPose, String> {
        let key: Vec<(usize, [u32; 3])> =
            keypoints.iter().map(|(j, p)| (*j, p.to_array().map(f32::to_bits))).collect();
        if let Some(hit) = self.memo.lock().ok().and_then(|m| m.get(&key).cloned()) {
            return hit;
        }
        let problem = Problem {
            seat: seat_of(keypoints, 0.0),
            keypoints: keypoints.to_vec(),
            facing: Vec3::Z,
            floor: 0.0,
            seed: None,
        };
        let result = solve(self.prior, &problem, &self.options)
            .map(|s| LocalPose {
                root: s.root,
                rotations: s.rotations,
                errors: s.errors,
                verdict: s.verdict,
            })
            .map_err(|e| e.to_string());
        if let Ok(mut m) = self.memo.lock() {
            m.insert(key, result.clone());
        }
        result
    }
}
