//! Joint limits measured on the motion data: how far each body joint turns about each axis
//! in the mocap, and how far the legs come across each other. A pose outside them is what a
//! pose prior must not produce: a knee bent backwards, legs crossing through each other.
//!
//! A joint's rotation is read as its rotation vector (axis × angle, in the parent's frame of
//! the T-pose rest); the ranges are the data's 0.1 and 99.9 percentiles of each component,
//! widened by [`MARGIN`]. The legs' crossing is the left knee's and left ankle's side-to-side
//! position minus the right's, in the pelvis's frame (+X is the body's left).

use super::{JOINTS, Skeleton};
use crate::body::joints::JOINT_NAMES;
use glam::{Quat, Vec3};
use serde::{Deserialize, Serialize};

/// The joints a limit is kept for: SMPL 1..=21 (not the root, not the hands).
pub const LIMITED: std::ops::RangeInclusive<usize> = 1..=21;
/// Radians added on each side of the data's range.
pub const MARGIN: f32 = 0.15;
/// Metres of crossing allowed past the data's.
pub const CROSS_MARGIN: f32 = 0.03;

#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
pub struct JointRanges {
    /// Per limited joint (index j − 1), the smallest and largest rotation-vector component.
    pub min: Vec<[f32; 3]>,
    pub max: Vec<[f32; 3]>,
    /// Smallest left-minus-right lateral gap of the knees and of the ankles.
    pub leg_gap_min: [f32; 2],
}

#[derive(Clone, Debug, PartialEq)]
pub struct Violation {
    pub joint: &'static str,
    pub what: String,
}

fn rotation_vector(q: Quat) -> Vec3 {
    let q = if q.w < 0.0 { -q } else { q };
    let (axis, angle) = q.to_axis_angle();
    if angle.abs() < 1e-7 { Vec3::ZERO } else { axis * angle }
}

/// Left-minus-right lateral gap of the knees (4, 5) and ankles (7, 8), pelvis frame.
fn leg_gaps(rotations: &[Quat; JOINTS]) -> [f32; 2] {
    let mut local = *rotations;
    local[0] = Quat::IDENTITY;
    let p = Skeleton::get().fk(Vec3::ZERO, &local).positions;
    [p[4].x - p[5].x, p[7].x - p[8].x]
}

fn percentile(v: &mut [f32], q: f32) -> f32 {
    if v.is_empty() {
        return 0.0;
    }
    v.sort_by(f32::total_cmp);
    v[((v.len() - 1) as f32 * q).round() as usize]
}

impl JointRanges {
    /// Ranges of some poses (local rotations; the root's is ignored).
    pub fn measure<'a>(poses: impl IntoIterator<Item = &'a [Quat; JOINTS]>) -> JointRanges {
        let n = LIMITED.count();
        let mut comps: Vec<[Vec<f32>; 3]> = (0..n).map(|_| Default::default()).collect();
        let mut gaps: [Vec<f32>; 2] = Default::default();
        for r in poses {
            for j in LIMITED {
                let v = rotation_vector(r[j]);
                for a in 0..3 {
                    comps[j - 1][a].push(v[a]);
                }
            }
            let g = leg_gaps(r);
            gaps[0].push(g[0]);
            gaps[1].push(g[1]);
        }
        let (mut min, mut max) = (Vec::new(), Vec::new());
        for c in &mut comps {
            min.push(std::array::from_fn(|a| percentile(&mut c[a], 0.001) - MARGIN));
            max.push(std::array::from_fn(|a| percentile(&mut c[a], 0.999) + MARGIN));
        }
        let leg_gap_min = std::array::from_fn(|k| percentile(&mut gaps[k], 0.001) - CROSS_MARGIN);
        JointRanges { min, max, leg_gap_min }
    }

    /// What is out of range in a pose (local rotations; the root's is ignored).
    pub fn violations(&self, rotations: &[Quat; JOINTS]) -> Vec<Violation> {
        let mut out = Vec::new();
        for j in LIMITED {
            let v = rotation_vector(rotations[j]);
            for (a, axis) in ["x", "y", "z"].iter().enumerate() {
                let (lo, hi) = (self.min[j - 1][a], self.max[j - 1][a]);
                if v[a] < lo || v[a] > hi {
                    out.push(Violation {
                        joint: JOINT_NAMES[j],
                        what: format!(
                            "turns {:.0}° about {axis}, outside the data's {:.0}° to {:.0}°",
                            v[a].to_degrees(),
                            lo.to_degrees(),
                            hi.to_degrees()
                        ),
                    });
                }
            }
        }
        let g = leg_gaps(rotations);
        for (k, part) in ["knees", "ankles"].iter().enumerate() {
            if g[k] < self.leg_gap_min[k] {
                out.push(Violation {
                    joint: if k == 0 { "left_knee" } else { "left_ankle" },
                    what: format!(
                        "the {part} cross: left is {:.2} m right of right (data: at most {:.2} m)",
                        -g[k], -self.leg_gap_min[k]
                    ),
                });
            }
        }
        out
    }

    /// Flattened for storage next to the prior's weights: 21×3 min, 21×3 max, 2 gaps.
    pub fn to_vec(&self) -> Vec<f32> {
        self.min.iter().chain(&self.max).flatten().copied().chain(self.leg_gap_min).collect()
    }

    pub fn from_slice(v: &[f32]) -> Option<JointRanges> {
        let n = LIMITED.count();
        if v.len() != 6 * n + 2 {
            return None;
        }
        let triple = |i: usize| [v[3 * i], v[3 * i + 1], v[3 * i + 2]];
        Some(JointRanges {
            min: (0..n).map(triple).collect(),
            max: (n..2 * n).map(triple).collect(),
            leg_gap_min: [v[6 * n], v[6 * n + 1]],
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn standing() -> [Quat; JOINTS] {
        [Quat::IDENTITY; JOINTS]
    }

    fn ranges() -> JointRanges {
        // A knee that bends forward up to 120°, everything else a little either way.
        let mut poses = Vec::new();
        for k in 0..=12 {
            let mut p = standing();
            p[4] = Quat::from_rotation_x(k as f32 * 10f32.to_radians());
            p[5] = p[4];
            for j in [1, 2, 3, 6, 9, 12, 13, 14, 15, 16, 17, 18, 19, 20, 21, 7, 8, 10, 11] {
                p[j] = Quat::from_rotation_y(if k % 2 == 0 { 0.1 } else { -0.1 });
            }
            poses.push(p);
        }
        JointRanges::measure(&poses)
    }

    #[test]
    fn a_knee_bent_backwards_is_a_violation_and_forwards_is_not() {
        let r = ranges();
        let mut p = standing();
        p[4] = Quat::from_rotation_x(1.5);
        assert!(r.violations(&p).is_empty(), "{:?}", r.violations(&p));
        p[4] = Quat::from_rotation_x(-0.6);
        let v = r.violations(&p);
        assert_eq!(v.len(), 1);
        assert_eq!(v[0].joint, "left_knee");
    }

    #[test]
    fn legs_crossing_through_each_other_are_a_violation() {
        let r = ranges();
        let mut p = standing();
        // Left hip swung far to the right (about the forward axis).
        p[1] = Quat::from_rotation_z(-0.5);
        p[2] = Quat::from_rotation_z(0.5);
        assert!(
            r.violations(&p).iter().any(|v| v.what.contains("cross")),
            "{:?}",
            r.violations(&p)
        );
    }

    #[test]
    fn ranges_survive_storage() {
        let r = ranges();
        assert_eq!(JointRanges::from_slice(&r.to_vec()), Some(r));
    }
}
