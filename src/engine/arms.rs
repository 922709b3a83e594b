//! Arm clearance: where a swinging arm would pass through a wall or a piece of furniture, turn
//! it in at the shoulder just far enough to miss, easing in and out.
//!
//! WalkNet swings the arms as the data's walkers did, in open space. The joint farthest
//! across the heading is 0.30 m out in half of the data's walking frames and 0.36 m in one
//! in ten (`lab/src/bin/body_extent.rs`), while a path keeps only the shoulders' 0.22 m from
//! geometry. In a narrow passage, or at a walk's end beside a wall, a hand then swings into
//! it: all 9 such frames over 112 measured walks were a hand or a wrist. A person there keeps
//! the arms in; this pass does that, and touches nothing else.
//!
//! Per frame and arm, the elbow, wrist, hand and fingertip (each with `margin` around it) are
//! tested against the walking grid's blocking geometry. An arm that hits is turned about the
//! shoulder, towards the body's vertical axis, by the least angle (in `STEP`s, up to
//! `max_angle`) that clears it. The turns are then spread over `ease` frames either side, so
//! that the arm moves in and out smoothly rather than jumping, and fade to nothing towards
//! frames the pass must not touch (an action's approach and hold, where the hand is meant to
//! reach the shelf).

use super::obstacle::{ease_corrections, point_clear};
use crate::body::Skeleton;
use crate::body::joints::PARENTS;
use crate::body::mesh::BodyMesh;
use crate::motion::Motion;
use crate::nav::Grid;
use glam::{Quat, Vec3};

#[derive(Clone, Copy, Debug, serde::Serialize, serde::Deserialize, PartialEq)]
#[serde(default, deny_unknown_fields)]
pub struct ArmClearance {
    /// Room (metres) kept around each tested point of the arm: the flesh round the joint.
    pub margin: f32,
    /// The largest turn at the shoulder (radians); an arm still in geometry there gets the
    /// turn that leaves the fewest of its points in it.
    pub max_angle: f32,
    /// Frames over which a turn eases in before and out after the frames that need it.
    pub ease: usize,
}

impl Default for ArmClearance {
    fn default() -> Self {
        ArmClearance { margin: 0.03, max_angle: 35f32.to_radians(), ease: 8 }
    }
}

/// Resolution of the search for the least turn.
const STEP: f32 = 0.035; // 2°

/// Shoulder, elbow, wrist and hand joints of the left and right arms.
const ARMS: [[usize; 4]; 2] = [[16, 18, 20, 22], [17, 19, 21, 23]];

/// The torso joint whose vertical line the arms are turned towards.
const SPINE: usize = 9;

/// Where an arm's fingertip is in its hand joint's frame: the mesh vertex bound wholly to the
/// hand that lies farthest from the wrist in the bind pose.
fn fingertip_offset(mesh: &BodyMesh, skel: &Skeleton, hand: usize, wrist: usize) -> Vec3 {
    let wrist_at = skel.bind[wrist].w_axis.truncate();
    let tip = (0..mesh.positions.len())
        .filter(|&i| mesh.joints[i][0] as usize == hand && mesh.weights[i][0] > 0.95)
        .max_by(|&a, &b| {
            mesh.positions[a].distance(wrist_at).total_cmp(&mesh.positions[b].distance(wrist_at))
        });
    match tip {
        Some(i) => skel.bind[hand].inverse().transform_point3(mesh.positions[i]),
        None => Vec3::ZERO,
    }
}

/// What the pass did, for the engine's callers and the metrics.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct ArmReport {
    /// Frames with an arm in geometry before the pass, and after it.
    pub frames_before: usize,
    pub frames_after: usize,
    /// The largest turn applied at a shoulder, radians.
    pub largest_turn: f32,
}

/// The motion with its arms turned in where they would hit `grid`'s geometry. Only frames
/// with `touchable[f]` (all of them where `touchable` is shorter than the motion) change.
pub fn clear_arms(
    m: &Motion,
    grid: &Grid,
    params: ArmClearance,
    touchable: &[bool],
) -> (Motion, ArmReport) {
    let skel = Skeleton::get();
    let mesh = BodyMesh::get();
    let tips = ARMS.map(|[_, _, wrist, hand]| fingertip_offset(mesh, skel, hand, wrist));
    let may_touch = |f: usize| touchable.get(f).copied().unwrap_or(true);
    let free = |p: Vec3| point_clear(grid, p, params.margin);
    let n = m.len();
    // Per arm and frame: the turn needed, as a rotation vector in the shoulder's parent frame.
    let mut needed = vec![[Vec3::ZERO; 2]; n];
    let mut frames_before = 0;
    for f in 0..n {
        let pose = m.pose(skel, f);
        let mut hit = false;
        for (a, arm) in ARMS.iter().enumerate() {
            let points = arm_points(&pose, arm, tips[a]);
            if points.iter().all(|p| free(*p)) {
                continue;
            }
            hit = true;
            if !may_touch(f) {
                continue;
            }
            let shoulder = pose.positions[arm[0]];
            let inward = (pose.positions[SPINE] - points[2]).with_y(0.0);
            let axis = (points[3] - shoulder).cross(inward);
            if inward.length() < 1e-3 || axis.length() < 1e-6 {
                continue;
            }
            let axis = axis.normalize();
            let inside = |angle: f32| {
                let turn = Quat::from_axis_angle(axis, angle);
                points.iter().filter(|p| !free(shoulder + turn * (**p - shoulder))).count()
            };
            let steps = (params.max_angle / STEP).floor() as usize;
            let mut best = (inside(0.0), 0.0);
            for s in 1..=steps {
                let angle = s as f32 * STEP;
                let left = inside(angle);
                if left < best.0 {
                    best = (left, angle);
                }
                if left == 0 {
                    break;
                }
            }
            let parent = pose.rotations[PARENTS[arm[0]] as usize];
            needed[f][a] = parent.inverse() * axis * best.1;
        }
        frames_before += hit as usize;
    }
    // Spread each turn over its neighbours, fading out towards the frames the pass may not
    // touch.
    let mut out = m.clone();
    let mut largest_turn = 0.0f32;
    for (a, arm) in ARMS.iter().enumerate() {
        let per_frame: Vec<Vec3> = needed.iter().map(|n| n[a]).collect();
        for (f, turn) in
            ease_corrections(&per_frame, params.ease, &may_touch).into_iter().enumerate()
        {
            if turn.length() > 0.0 {
                largest_turn = largest_turn.max(turn.length());
                let s = arm[0];
                out.rotations[f][s] =
                    (Quat::from_scaled_axis(turn) * out.rotations[f][s]).normalize();
            }
        }
    }
    let frames_after = (0..n)
        .filter(|&f| {
            let pose = out.pose(skel, f);
            ARMS.iter()
                .enumerate()
                .any(|(a, arm)| arm_points(&pose, arm, tips[a]).iter().any(|p| !free(*p)))
        })
        .count();
    (out, ArmReport { frames_before, frames_after, largest_turn })
}

/// Elbow, wrist, hand and fingertip of one arm in a world pose.
fn arm_points(pose: &crate::body::WorldPose, arm: &[usize; 4], tip: Vec3) -> [Vec3; 4] {
    let hand = arm[3];
    [
        pose.positions[arm[1]],
        pose.positions[arm[2]],
        pose.positions[hand],
        pose.positions[hand] + pose.rotations[hand] * tip,
    ]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_fingertip_lies_beyond_the_hand_joint_away_from_the_wrist() {
        let skel = Skeleton::get();
        let tip = fingertip_offset(BodyMesh::get(), skel, 22, 20);
        let len = tip.length();
        assert!((0.04..0.15).contains(&len), "fingertip {len} m from the hand joint");
        let pose = skel.fk(skel.rest[0], &[Quat::IDENTITY; crate::body::JOINTS]);
        let at = pose.positions[22] + pose.rotations[22] * tip;
        assert!(at.distance(pose.positions[20]) > pose.positions[22].distance(pose.positions[20]));
    }
}
