//! Left–right mirroring (data augmentation): reflect across the body's sagittal plane
//! (x → −x) and swap left and right joints. A rotation R becomes M·R·M with M = diag(−1, 1, 1);
//! as a quaternion, (w, x, y, z) → (w, x, −y, −z).

use super::Motion;
use crate::body::JOINTS;
use glam::{Quat, Vec3};

/// Left/right joint pairs of the SMPL-24 skeleton.
pub const PAIRS: [(usize, usize); 9] =
    [(1, 2), (4, 5), (7, 8), (10, 11), (13, 14), (16, 17), (18, 19), (20, 21), (22, 23)];

fn counterpart(j: usize) -> usize {
    for (a, b) in PAIRS {
        if j == a {
            return b;
        }
        if j == b {
            return a;
        }
    }
    j
}

fn reflect(q: Quat) -> Quat {
    Quat::from_xyzw(q.x, -q.y, -q.z, q.w)
}

pub fn mirror(m: &Motion) -> Motion {
    let mut out = Motion::new(m.fps);
    for i in 0..m.len() {
        let r = m.root[i];
        let rot: [Quat; JOINTS] = std::array::from_fn(|j| reflect(m.rotations[i][counterpart(j)]));
        out.push(Vec3::new(-r.x, r.y, r.z), rot);
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::body::Skeleton;

    #[test]
    fn mirroring_reflects_joint_positions_and_swaps_sides() {
        let s = Skeleton::get();
        let mut m = Motion::new(30.0);
        let mut rot = [Quat::IDENTITY; JOINTS];
        rot[0] = Quat::from_rotation_y(0.7) * Quat::from_rotation_x(0.1);
        rot[16] = Quat::from_rotation_z(-0.9);
        rot[4] = Quat::from_rotation_x(0.6);
        m.push(Vec3::new(0.4, 0.9, 1.0), rot);
        let p = m.pose(s, 0).positions;
        let q = mirror(&m).pose(s, 0).positions;
        for j in 0..JOINTS {
            let k = counterpart(j);
            let expected = Vec3::new(-p[k].x, p[k].y, p[k].z);
            // The MakeHuman body is symmetric to a few millimetres.
            assert!(q[j].distance(expected) < 0.01, "{j}: {} vs {}", q[j], expected);
        }
        assert_eq!(mirror(&mirror(&m)), m);
    }
}
