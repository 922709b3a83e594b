//! What an action asks of the anchor stage ([`crate::anchors`]): its keypoints in the action's
//! own frame, and how to put the solved pose back where the action is done. The front end only
//! records requests; solving them needs a body model, which the front end does not have.

use super::source::Span;
use crate::body::joints::joint_index;
use glam::{Quat, Vec3};
use std::collections::BTreeMap;

#[derive(Clone, Debug)]
pub struct AnchorRequest {
    /// Index of the action's step in the plan.
    pub step: usize,
    /// Keypoints in the action's frame, by joint index, in millimetres: the pose's identity
    /// (equal keys are one solve).
    pub key: Vec<(usize, [i32; 3])>,
    /// The action's frame: its turn about Y and its origin (the standing point on the floor).
    pub turn: Quat,
    pub origin: Vec3,
    /// The action's name and statement, for the diagnostic when no pose meets the keypoints.
    pub action: String,
    pub span: Span,
}

impl AnchorRequest {
    /// The request of the action `action` on step `step`, done at `here` facing `facing` over a
    /// floor at `floor`, with world keypoints by joint name.
    pub fn new(
        step: usize,
        action: &str,
        keypoints: &BTreeMap<String, Vec3>,
        here: Vec3,
        facing: Vec3,
        floor: f32,
        span: Span,
    ) -> AnchorRequest {
        let turn = Quat::from_rotation_y(facing.x.atan2(facing.z));
        let origin = Vec3::new(here.x, floor, here.z);
        let key = keypoints
            .iter()
            .filter_map(|(j, p)| {
                joint_index(j).map(|i| {
                    (
                        i,
                        (turn.inverse() * (*p - origin) * 1000.0)
                            .round()
                            .to_array()
                            .map(|c| c as i32),
                    )
                })
            })
            .collect();
        AnchorRequest { step, key, turn, origin, action: action.to_string(), span }
    }
}
