//! The skeleton: SMPL-24 topology, T-pose rest with identity local rotations, bone lengths from
//! the CC0 MakeHuman body, and forward kinematics.

use super::joints::{JOINT_NAMES, PARENTS};
use glam::{Mat4, Quat, Vec3};
use std::sync::OnceLock;

pub const JOINTS: usize = 24;

#[derive(Clone, Debug)]
pub struct Skeleton {
    /// Local offset of each joint from its parent in the T-pose (joint 0: zero; the root
    /// translation is the pelvis's world position).
    pub offsets: [Vec3; JOINTS],
    /// World positions of the T-pose rest, standing on the floor.
    pub rest: [Vec3; JOINTS],
    /// World transforms of the joints in the body mesh's A-pose bind (UsdSkel bindTransforms):
    /// where each joint is, and how its frame is turned, when the mesh was modelled.
    pub bind: [Mat4; JOINTS],
}

/// World pose of every joint.
#[derive(Clone, Copy, Debug)]
pub struct WorldPose {
    pub positions: [Vec3; JOINTS],
    pub rotations: [Quat; JOINTS],
}

fn measured() -> [Vec3; JOINTS] {
    #[derive(serde::Deserialize)]
    struct File {
        joints: std::collections::BTreeMap<String, [f32; 3]>,
    }
    let f: File = serde_json::from_str(include_str!("../../assets/body/makehuman_joints.json"))
        .expect("assets/body/makehuman_joints.json");
    JOINT_NAMES.map(|n| Vec3::from_array(f.joints[n]))
}

/// Joints whose bone is straightened into the T-pose (the arm below the shoulder), with the
/// joint whose position ends that bone.
const ARM_CHILD: [(usize, usize); 6] = [(16, 18), (17, 19), (18, 20), (19, 21), (20, 22), (21, 23)];

impl Skeleton {
    /// choreo's body, built once.
    pub fn get() -> &'static Skeleton {
        static S: OnceLock<Skeleton> = OnceLock::new();
        S.get_or_init(Skeleton::makehuman)
    }

    fn makehuman() -> Skeleton {
        let a = measured();
        let mut offsets = [Vec3::ZERO; JOINTS];
        for j in 1..JOINTS {
            offsets[j] = a[j] - a[PARENTS[j] as usize];
        }
        // T-pose: arms straight out along ±X (+X is the body's left), lengths kept.
        for &(_, child) in &ARM_CHILD {
            let side = if a[child].x > 0.0 { 1.0 } else { -1.0 };
            offsets[child] = Vec3::new(side * offsets[child].length(), 0.0, 0.0);
        }
        let rest_pose =
            Skeleton { offsets, rest: [Vec3::ZERO; JOINTS], bind: [Mat4::IDENTITY; JOINTS] };
        let rest = rest_pose.fk(a[0], &[Quat::IDENTITY; JOINTS]).positions;
        // Bind: the A-pose. Each straightened arm joint turns its T-pose bone onto the A-pose
        // bone (shortest arc); the hand follows the wrist; everything else is unrotated.
        let mut rot = [Quat::IDENTITY; JOINTS];
        for &(j, child) in &ARM_CHILD {
            let t = offsets[child].normalize();
            let target = (a[child] - a[j]).normalize();
            rot[j] = Quat::from_rotation_arc(t, target);
        }
        rot[22] = rot[20];
        rot[23] = rot[21];
        let bind = std::array::from_fn(|j| Mat4::from_rotation_translation(rot[j], a[j]));
        Skeleton { offsets, rest, bind }
    }

    /// Forward kinematics: world positions and rotations from the root (pelvis) position and
    /// the local rotations (joint 0's is the global orientation).
    pub fn fk(&self, root: Vec3, local: &[Quat; JOINTS]) -> WorldPose {
        let mut positions = [Vec3::ZERO; JOINTS];
        let mut rotations = [Quat::IDENTITY; JOINTS];
        positions[0] = root;
        rotations[0] = local[0];
        for j in 1..JOINTS {
            let p = PARENTS[j] as usize;
            positions[j] = positions[p] + rotations[p] * self.offsets[j];
            rotations[j] = rotations[p] * local[j];
        }
        WorldPose { positions, rotations }
    }

    /// Length of the leg, hip to ankle, in the rest pose: the scale of a walk.
    pub fn leg_length(&self) -> f32 {
        self.rest[1].distance(self.rest[4]) + self.rest[4].distance(self.rest[7])
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_rest_pose_is_a_t_pose_standing_on_the_floor() {
        let s = Skeleton::get();
        let r = &s.rest;
        assert!((r[0].y - 0.889).abs() < 1e-3);
        assert!(r[10].y.abs() < 0.02 && r[11].y.abs() < 0.02, "toes on the floor");
        // Arms horizontal, left at +X.
        assert!((r[20].y - r[16].y).abs() < 1e-4 && r[20].x > r[16].x + 0.4);
        assert!((r[21].y - r[17].y).abs() < 1e-4 && r[21].x < r[17].x - 0.4);
    }

    #[test]
    fn bind_transforms_put_the_joints_where_the_a_pose_mesh_has_them() {
        let s = Skeleton::get();
        let a = measured();
        for j in 0..JOINTS {
            assert!((s.bind[j].w_axis.truncate() - a[j]).length() < 1e-6);
        }
        // The A-pose arm hangs down: the bind turns the T-pose bone (+X) downward.
        let down = s.bind[16].transform_vector3(Vec3::X);
        assert!(down.y < -0.5, "{down}");
    }

    #[test]
    fn bones_keep_their_lengths_from_the_measured_body() {
        let s = Skeleton::get();
        let a = measured();
        for j in 1..JOINTS {
            let p = PARENTS[j] as usize;
            assert!(
                (s.offsets[j].length() - a[j].distance(a[p])).abs() < 1e-5,
                "{}",
                JOINT_NAMES[j]
            );
        }
    }
}
