//! Can a human take these keypoints? Checked against the body's proportions before any motion
//! is made, so that a script asking the impossible gets an error at its line instead of a
//! broken pose (the paper's stated failure mode for invalid keypoint configurations).

use super::diagnostic::codes;
use crate::body::dimensions::Dimensions;
use crate::body::joints::{is_foot, is_hand};
use glam::Vec3;
use std::collections::BTreeMap;

#[derive(Clone, Debug)]
pub struct Violation {
    pub code: &'static str,
    /// The joint the problem is about, so the caller can point at its keypoint.
    pub joint: String,
    pub message: String,
    pub help: String,
}

/// Slack on top of exact bone lengths: soft tissue, the toes, the collar lifting.
const SLACK: f32 = 0.08;

pub fn check_keypoints(kps: &BTreeMap<String, Vec3>, floor: f32, b: &Dimensions) -> Vec<Violation> {
    let mut out = Vec::new();
    let mut v = |code, joint: &str, message: String, help: String| {
        out.push(Violation { code, joint: joint.to_string(), message, help })
    };
    for (j, p) in kps {
        if !p.is_finite() {
            v(
                codes::BAD_VALUE,
                j,
                format!("`{j}` is not a finite point"),
                "check the expression for a division by a tiny number".into(),
            );
        }
    }
    let feet: Vec<(&String, &Vec3)> = kps.iter().filter(|(j, _)| is_foot(j)).collect();
    let hands: Vec<(&String, &Vec3)> = kps.iter().filter(|(j, _)| is_hand(j)).collect();
    let pelvis = kps.get("pelvis");

    for (j, p) in &hands {
        let h = p.y - floor;
        if h > b.max_reach_height {
            v(
                codes::OUT_OF_REACH,
                j,
                format!("`{j}` at {h:.2} m above the floor is out of reach"),
                format!(
                    "a {:.2} m tall person reaches up to {:.2} m standing on the toes; ask for a lower height",
                    b.height, b.max_reach_height
                ),
            );
        } else if h < -0.02 {
            v(
                codes::OUT_OF_REACH,
                j,
                format!("`{j}` is {:.2} m below the floor", -h),
                "hands can reach the floor, not below it".into(),
            );
        }
    }
    for (j, p) in &feet {
        let h = p.y - floor;
        if h < -0.03 {
            v(
                codes::IMPOSSIBLE_POSE,
                j,
                format!("`{j}` is {:.2} m below the floor", -h),
                "feet stand on the floor: use `on_floor(…)` or `here + (x, 0, z)`".into(),
            );
        } else if h > b.leg_length {
            v(
                codes::IMPOSSIBLE_POSE,
                j,
                format!("`{j}` is {h:.2} m above the floor"),
                "a foot that high leaves nothing to stand on; keep feet near the floor".into(),
            );
        }
    }
    if feet.len() >= 2 {
        let d = horizontal(*feet[0].1 - *feet[1].1);
        let max = 1.5 * b.leg_length;
        if d > max {
            v(
                codes::IMPOSSIBLE_POSE,
                feet[1].0,
                format!("the feet are {d:.2} m apart"),
                format!("a person stands with the feet at most {max:.2} m apart (1.5 leg lengths)"),
            );
        }
    }
    // The longest chain from a foot to a hand: ankle, leg, torso, arm, straightened.
    let span = b.ankle_height + b.leg_length + b.torso_length + b.arm_length + SLACK;
    for (j, p) in &hands {
        if let Some(d) = feet.iter().map(|(_, f)| p.distance(**f)).reduce(f32::min)
            && d > span
        {
            v(
                codes::IMPOSSIBLE_POSE,
                j,
                format!("`{j}` is {d:.2} m from the nearest foot"),
                format!(
                    "from foot to hand the body spans at most {span:.2} m; bring the hand closer or move the feet"
                ),
            );
        }
        if let Some(pel) = pelvis {
            let max = b.torso_length + b.arm_length + SLACK + 0.1;
            let d = p.distance(*pel);
            if d > max {
                v(
                    codes::IMPOSSIBLE_POSE,
                    j,
                    format!("`{j}` is {d:.2} m from the pelvis"),
                    format!("a hand reaches at most {max:.2} m from the pelvis"),
                );
            }
        }
    }
    if hands.len() >= 2 {
        let d = hands[0].1.distance(*hands[1].1);
        let max = 2.0 * b.arm_length + 0.34 + SLACK;
        if d > max {
            v(
                codes::IMPOSSIBLE_POSE,
                hands[1].0,
                format!("the hands are {d:.2} m apart"),
                format!("arms spread wide span {max:.2} m"),
            );
        }
    }
    if let Some(pel) = pelvis {
        let h = pel.y - floor;
        if h > b.pelvis_height + SLACK {
            v(
                codes::IMPOSSIBLE_POSE,
                "pelvis",
                format!("the pelvis is {h:.2} m above the floor"),
                format!(
                    "standing, the pelvis is {:.2} m high; it cannot rise above that with the feet down",
                    b.pelvis_height
                ),
            );
        }
        let max = b.leg_length + b.ankle_height + SLACK;
        for (j, f) in &feet {
            let d = pel.distance(**f);
            if d > max {
                v(
                    codes::IMPOSSIBLE_POSE,
                    j,
                    format!("`{j}` is {d:.2} m from the pelvis"),
                    format!("a leg is {max:.2} m long at most"),
                );
            }
        }
    }
    out
}

fn horizontal(v: Vec3) -> f32 {
    (v.x * v.x + v.z * v.z).sqrt()
}
