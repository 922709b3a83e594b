//! The paper's frame features: root translation (3) + 24 local rotation matrices (9 each,
//! row-major) = 219. Network outputs are not exact rotations, so decoding projects each 3×3
//! back onto a rotation (Gram–Schmidt on its first two columns).

use super::Motion;
use crate::body::JOINTS;
use glam::{Mat3, Quat, Vec3};

pub const FEATURES: usize = 3 + JOINTS * 9;

pub fn encode_frame(root: Vec3, rotations: &[Quat; JOINTS]) -> [f32; FEATURES] {
    let mut f = [0.0; FEATURES];
    f[..3].copy_from_slice(&root.to_array());
    for (j, q) in rotations.iter().enumerate() {
        let m = Mat3::from_quat(*q);
        // Row-major: row r is (m[0][r], m[1][r], m[2][r]) in glam's column storage.
        for r in 0..3 {
            for c in 0..3 {
                f[3 + j * 9 + r * 3 + c] = m.col(c)[r];
            }
        }
    }
    f
}

pub fn decode_frame(f: &[f32]) -> (Vec3, [Quat; JOINTS]) {
    assert!(f.len() >= FEATURES, "a frame has {FEATURES} features");
    let root = Vec3::new(f[0], f[1], f[2]);
    let rot = std::array::from_fn(|j| {
        let m = |r: usize, c: usize| f[3 + j * 9 + r * 3 + c];
        let c0 = Vec3::new(m(0, 0), m(1, 0), m(2, 0));
        let c1 = Vec3::new(m(0, 1), m(1, 1), m(2, 1));
        orthonormalize(c0, c1)
    });
    (root, rot)
}

/// The rotation nearest to a matrix given by two of its columns (Gram–Schmidt).
pub fn orthonormalize(c0: Vec3, c1: Vec3) -> Quat {
    let x = c0.normalize_or(Vec3::X);
    let y = (c1 - x * x.dot(c1)).normalize_or(x.any_orthonormal_vector());
    let z = x.cross(y);
    Quat::from_mat3(&Mat3::from_cols(x, y, z)).normalize()
}

pub fn encode(m: &Motion) -> Vec<[f32; FEATURES]> {
    (0..m.len()).map(|i| encode_frame(m.root[i], &m.rotations[i])).collect()
}

pub fn decode(frames: &[[f32; FEATURES]], fps: f32) -> Motion {
    let mut m = Motion::new(fps);
    for f in frames {
        let (r, q) = decode_frame(f);
        m.push(r, q);
    }
    m
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_frame_survives_encoding() {
        let rot: [Quat; JOINTS] = std::array::from_fn(|j| {
            Quat::from_euler(glam::EulerRot::ZXY, j as f32 * 0.1, 0.3 - j as f32 * 0.05, 0.7)
        });
        let f = encode_frame(Vec3::new(1.0, 0.9, -2.0), &rot);
        assert_eq!(f.len(), 219);
        let (root, back) = decode_frame(&f);
        assert_eq!(root, Vec3::new(1.0, 0.9, -2.0));
        for j in 0..JOINTS {
            assert!(back[j].dot(rot[j]).abs() > 1.0 - 1e-6, "joint {j}");
        }
        // Row-major: the first row of joint 0's matrix is the rotated X axis's x, y, z… of columns.
        let m = Mat3::from_quat(rot[0]);
        assert_eq!(f[3..6], [m.x_axis.x, m.y_axis.x, m.z_axis.x]);
    }

    #[test]
    fn noisy_matrices_decode_to_rotations() {
        let q = Quat::from_rotation_y(0.8);
        let mut f = encode_frame(Vec3::ZERO, &[q; JOINTS]);
        for (i, v) in f.iter_mut().enumerate().skip(3) {
            *v += ((i * 7919) % 13) as f32 * 0.004 - 0.024;
        }
        let (_, back) = decode_frame(&f);
        for b in back {
            assert!((b.length() - 1.0).abs() < 1e-5);
            assert!(b.angle_between(q) < 0.05);
        }
    }
}
