//! The goal-centric canonical frame (paper eq. 1): a planar translation `t_C` and a yaw `R_C`
//! taken from a reference frame; `r^C = R_C⁻¹ (r − t_C)`, `φ^C = R_C⁻¹ φ`. Only the root
//! translation and the global orientation change; local joint rotations do not.

use super::Motion;
use glam::{Quat, Vec3};

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Canonical {
    /// On the floor plane (y = 0).
    pub translation: Vec3,
    /// Yaw about +Y.
    pub rotation: Quat,
}

/// Yaw of an orientation: the angle of its +Z (the body's forward) projected on the floor.
pub fn yaw_of(q: Quat) -> f32 {
    let f = q * Vec3::Z;
    f.x.atan2(f.z)
}

impl Canonical {
    /// The frame in which `frame` of `m` stands at the origin facing +Z (the paper's
    /// canonicalization to a clip's last frame, or to a goal's pose).
    pub fn of_frame(m: &Motion, frame: usize) -> Canonical {
        let r = m.root[frame];
        Canonical {
            translation: Vec3::new(r.x, 0.0, r.z),
            rotation: Quat::from_rotation_y(yaw_of(m.rotations[frame][0])),
        }
    }

    /// A goal on a path with its tangent (paper eq. 2: the tangent becomes +Z).
    pub fn of_goal(position: Vec3, tangent: Vec3) -> Canonical {
        let t = Vec3::new(tangent.x, 0.0, tangent.z).normalize_or(Vec3::Z);
        Canonical {
            translation: Vec3::new(position.x, 0.0, position.z),
            rotation: Quat::from_rotation_y(t.x.atan2(t.z)),
        }
    }

    /// `C(X; R, t)`.
    pub fn apply(&self, m: &Motion) -> Motion {
        let inv = self.rotation.inverse();
        let mut out = m.clone();
        for i in 0..m.len() {
            out.root[i] = inv * (m.root[i] - self.translation);
            out.rotations[i][0] = (inv * m.rotations[i][0]).normalize();
        }
        out
    }

    /// `C⁻¹` on one frame's features (root translation and the root's rotation matrix,
    /// row-major; see `features`), without decoding them to rotations first.
    pub fn invert_features(&self, f: &mut [f32; super::features::FEATURES]) {
        let r = self.rotation * glam::Vec3::new(f[0], f[1], f[2]) + self.translation;
        f[..3].copy_from_slice(&r.to_array());
        let m = glam::Mat3::from_cols(
            glam::Vec3::new(f[3], f[6], f[9]),
            glam::Vec3::new(f[4], f[7], f[10]),
            glam::Vec3::new(f[5], f[8], f[11]),
        );
        let turned = glam::Mat3::from_quat(self.rotation) * m;
        for r in 0..3 {
            for c in 0..3 {
                f[3 + r * 3 + c] = turned.col(c)[r];
            }
        }
    }

    /// `C⁻¹`: back to the scene.
    pub fn invert(&self, m: &Motion) -> Motion {
        let mut out = m.clone();
        for i in 0..m.len() {
            out.root[i] = self.rotation * m.root[i] + self.translation;
            out.rotations[i][0] = (self.rotation * m.rotations[i][0]).normalize();
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::body::JOINTS;

    fn walk() -> Motion {
        let mut m = Motion::new(30.0);
        for i in 0..40 {
            let t = i as f32 / 30.0;
            let mut rot = [Quat::IDENTITY; JOINTS];
            rot[0] = Quat::from_rotation_y(0.9 + 0.3 * t) * Quat::from_rotation_x(0.05 * t.sin());
            rot[4] = Quat::from_rotation_x(0.4 * (t * 6.0).sin());
            m.push(Vec3::new(2.0 + t, 0.9 + 0.02 * (t * 12.0).sin(), -1.0 + 0.5 * t), rot);
        }
        m
    }

    #[test]
    fn canonicalizing_and_back_is_the_identity() {
        let m = walk();
        let c = Canonical::of_frame(&m, 39);
        let back = c.invert(&c.apply(&m));
        for i in 0..m.len() {
            assert!(back.root[i].distance(m.root[i]) < 1e-5);
            for j in 0..JOINTS {
                assert!(back.rotations[i][j].dot(m.rotations[i][j]).abs() > 1.0 - 1e-6);
            }
        }
    }

    #[test]
    fn inverting_features_is_inverting_the_frame() {
        use crate::motion::features::{decode_frame, encode_frame};
        let m = walk();
        let c = Canonical::of_frame(&m, 20);
        let canon = c.apply(&m);
        let mut f = encode_frame(canon.root[7], &canon.rotations[7]);
        c.invert_features(&mut f);
        let (root, rot) = decode_frame(&f);
        assert!(root.distance(m.root[7]) < 1e-5);
        for j in 0..JOINTS {
            assert!(rot[j].dot(m.rotations[7][j]).abs() > 1.0 - 1e-6, "joint {j}");
        }
    }

    #[test]
    fn the_reference_frame_lands_at_the_origin_facing_plus_z() {
        let m = walk();
        let c = Canonical::of_frame(&m, 39);
        let k = c.apply(&m);
        let r = k.root[39];
        assert!(r.x.abs() < 1e-5 && r.z.abs() < 1e-5, "{r}");
        assert!((r.y - m.root[39].y).abs() < 1e-6, "height is kept");
        let f = k.rotations[39][0] * Vec3::Z;
        assert!(f.x.abs() < 1e-5 && f.z > 0.99, "faces +Z: {f}");
        assert_eq!(k.rotations[10][4], m.rotations[10][4], "local rotations are untouched");
    }

    #[test]
    fn a_goal_tangent_becomes_plus_z() {
        let c = Canonical::of_goal(Vec3::new(1.0, 0.0, 2.0), Vec3::new(1.0, 0.0, 0.0));
        let d = c.rotation.inverse() * Vec3::X;
        assert!((d - Vec3::Z).length() < 1e-6);
    }
}
