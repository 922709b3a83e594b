//! A body pose as the pose prior reads and writes it: the 21 body joints' local rotations (SMPL
//! joints 1–21; the root and the two hand joints are not part of a pose, as in VPoser), each as
//! the first two columns of its rotation matrix (the continuous 6D form).

use crate::body::JOINTS;
use glam::{Mat3, Quat, Vec3};

/// The joints a pose is made of: SMPL 1..=21.
pub const POSE_JOINTS: usize = 21;
/// Numbers per pose: 21 joints × 6.
pub const POSE_FEATURES: usize = POSE_JOINTS * 6;
/// A pose's 6D encoding: for each of joints 1..=21, the first two columns of its rotation.
pub fn encode_pose(rotations: &[Quat; JOINTS]) -> [f32; POSE_FEATURES] {
    let mut out = [0.0; POSE_FEATURES];
    for j in 0..POSE_JOINTS {
        let m = Mat3::from_quat(rotations[j + 1]);
        out[j * 6..j * 6 + 3].copy_from_slice(&m.x_axis.to_array());
        out[j * 6 + 3..j * 6 + 6].copy_from_slice(&m.y_axis.to_array());
    }
    out
}

/// Back to local rotations: joints 1..=21 from the encoding, the root and the hands identity.
pub fn decode_pose(f: &[f32]) -> [Quat; JOINTS] {
    let mut out = [Quat::IDENTITY; JOINTS];
    for j in 0..POSE_JOINTS {
        let c0 = Vec3::from_slice(&f[j * 6..j * 6 + 3]);
        let c1 = Vec3::from_slice(&f[j * 6 + 3..j * 6 + 6]);
        out[j + 1] = crate::motion::features::orthonormalize(c0, c1);
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_pose_survives_its_6d_encoding() {
        let rot: [Quat; JOINTS] = std::array::from_fn(|j| {
            Quat::from_euler(glam::EulerRot::ZXY, j as f32 * 0.1, 0.3 - j as f32 * 0.05, 0.7)
        });
        let back = decode_pose(&encode_pose(&rot));
        for j in 1..=POSE_JOINTS {
            assert!(back[j].dot(rot[j]).abs() > 1.0 - 1e-6, "joint {j}");
        }
        assert_eq!(back[0], Quat::IDENTITY, "the root is not part of a pose");
    }
}
