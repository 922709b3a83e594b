//! Forward kinematics as tensor ops, so that losses on joint positions send gradients back to
//! rotations (training the pose prior, solving IK). Same convention as
//! [`crate::body::Skeleton::fk`]: a joint's world rotation is its parent's times its local
//! rotation, and it sits at its parent's position plus the parent's rotation of its offset.
//!
//! Joints are processed a tree level at a time (8 levels for 24 joints), each level as one
//! batch of products: inverse kinematics runs thousands of small forward and backward passes,
//! and its cost is the number of tensor operations, not their size.

use crate::body::joints::PARENTS;
use crate::body::{JOINTS, Skeleton};
use candle_core::{D, Device, Result, Tensor};

/// `[..., 3, 3] × [..., 3, 3]` as element-wise products and a sum. For 3×3 matrices this
/// beats a matrix-multiply kernel, whose threading costs more than the arithmetic.
pub fn mat3_mul(a: &Tensor, b: &Tensor) -> Result<Tensor> {
    let n = a.rank();
    a.unsqueeze(n)?.broadcast_mul(&b.unsqueeze(n - 2)?)?.sum(n - 1)
}

struct Level {
    joints: Vec<usize>,
    /// Each joint's parent, as an index into the previous level's joints.
    parents: Tensor,
    /// Each joint's index into the local rotations (joint − 1).
    locals: Tensor,
    /// `[1, n, 1, 3]`: each joint's offset, as a row.
    offsets: Tensor,
}

pub struct Fk {
    levels: Vec<Level>,
    /// Positions come out level by level; this puts them back in joint order.
    order: Tensor,
    /// (level, index in it) of each joint.
    place: [(usize, usize); JOINTS],
}

/// Joint positions and the world rotations of every joint, by level.
pub struct Posed {
    /// `[b, 24, 3]`.
    pub positions: Tensor,
    /// `[b, n_level, 3, 3]` per level (level 0 is the root).
    rotations: Vec<Tensor>,
    place: [(usize, usize); JOINTS],
}

impl Posed {
    /// World rotations `[b, k, 3, 3]` of some joints.
    pub fn rotations_of(&self, joints: &[usize], device: &Device) -> Result<Tensor> {
        let parts = joints
            .iter()
            .map(|&j| {
                let (l, i) = self.place[j];
                self.rotations[l].narrow(1, i, 1)
            })
            .collect::<Result<Vec<_>>>()?;
        let _ = device;
        Tensor::cat(&parts, 1)
    }
}

impl Fk {
    pub fn new(skeleton: &Skeleton, device: &Device) -> Result<Fk> {
        let mut depth = [0usize; JOINTS];
        for j in 1..JOINTS {
            depth[j] = depth[PARENTS[j] as usize] + 1;
        }
        let deepest = depth.iter().copied().max().unwrap_or(0);
        let mut place = [(0usize, 0usize); JOINTS];
        let mut members: Vec<Vec<usize>> = vec![vec![0]];
        for d in 1..=deepest {
            members.push((1..JOINTS).filter(|&j| depth[j] == d).collect());
        }
        for (l, js) in members.iter().enumerate() {
            for (i, &j) in js.iter().enumerate() {
                place[j] = (l, i);
            }
        }
        let mut levels = Vec::new();
        for l in 1..members.len() {
            let js = &members[l];
            let parents: Vec<u32> =
                js.iter().map(|&j| place[PARENTS[j] as usize].1 as u32).collect();
            let locals: Vec<u32> = js.iter().map(|&j| (j - 1) as u32).collect();
            let offsets: Vec<f32> =
                js.iter().flat_map(|&j| skeleton.offsets[j].to_array()).collect();
            levels.push(Level {
                joints: js.clone(),
                parents: Tensor::from_vec(parents, js.len(), device)?,
                locals: Tensor::from_vec(locals, js.len(), device)?,
                offsets: Tensor::from_vec(offsets, (1, js.len(), 1, 3), device)?,
            });
        }
        let flat: Vec<usize> = members.iter().flatten().copied().collect();
        let order: Vec<u32> =
            (0..JOINTS).map(|j| flat.iter().position(|&f| f == j).unwrap_or(0) as u32).collect();
        Ok(Fk { levels, order: Tensor::from_vec(order, JOINTS, device)?, place })
    }

    /// World joint positions `[b, 24, 3]` from the root's world rotation `[b, 3, 3]` and
    /// position `[b, 3]` and the local rotations of joints 1.. as `[b, n, 3, 3]`, `n` ≥ 21
    /// (joints past `n` keep their parent's orientation: they only move their children, and
    /// the hands have none).
    pub fn positions(
        &self,
        root_rotation: &Tensor,
        root: &Tensor,
        local: &Tensor,
    ) -> Result<Tensor> {
        Ok(self.forward(root_rotation, root, local)?.positions)
    }

    /// Positions as [`Fk::positions`], and every joint's world rotation.
    pub fn forward(&self, root_rotation: &Tensor, root: &Tensor, local: &Tensor) -> Result<Posed> {
        let b = root.dim(0)?;
        let n = local.dim(1)?;
        let mut rotations = vec![root_rotation.reshape((b, 1, 3, 3))?];
        let mut positions = vec![root.reshape((b, 1, 3))?];
        for level in &self.levels {
            let parent_rot =
                rotations.last().expect("the root comes first").index_select(&level.parents, 1)?;
            let parent_pos =
                positions.last().expect("the root comes first").index_select(&level.parents, 1)?;
            positions
                .push((parent_pos + parent_rot.broadcast_mul(&level.offsets)?.sum(D::Minus1)?)?);
            let rot = if level.joints.iter().all(|&j| j - 1 < n) {
                mat3_mul(&parent_rot, &local.index_select(&level.locals, 1)?)?
            } else {
                parent_rot
            };
            rotations.push(rot);
        }
        let positions = Tensor::cat(&positions, 1)?.index_select(&self.order, 1)?;
        Ok(Posed { positions, rotations, place: self.place })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::{Mat3, Quat, Vec3};

    fn mats(q: Quat) -> Vec<f32> {
        let m = Mat3::from_quat(q);
        (0..3).flat_map(|r| (0..3).map(move |c| m.col(c)[r])).collect()
    }

    #[test]
    fn tensor_fk_matches_the_skeletons_fk() {
        let s = Skeleton::get();
        let mut local: [Quat; JOINTS] = std::array::from_fn(|j| {
            Quat::from_euler(glam::EulerRot::ZXY, 0.2 * j as f32, -0.1 * j as f32, 0.3)
        });
        local[22] = Quat::IDENTITY;
        local[23] = Quat::IDENTITY;
        let root = Vec3::new(0.5, 0.9, -1.0);
        let want = s.fk(root, &local);
        let d = Device::Cpu;
        let root_rot = Tensor::from_vec(mats(local[0]), (1, 3, 3), &d).unwrap();
        let locals: Vec<f32> = (1..22).flat_map(|j| mats(local[j])).collect();
        let locals = Tensor::from_vec(locals, (1, 21, 3, 3), &d).unwrap();
        let posed = Fk::new(s, &d)
            .unwrap()
            .forward(&root_rot, &Tensor::from_slice(&root.to_array(), (1, 3), &d).unwrap(), &locals)
            .unwrap();
        let got: Vec<Vec<Vec<f32>>> = posed.positions.to_vec3().unwrap();
        for j in 0..JOINTS {
            let g = Vec3::from_slice(&got[0][j]);
            assert!(
                g.distance(want.positions[j]) < 1e-5,
                "joint {j}: {g} vs {}",
                want.positions[j]
            );
        }
        // World rotations of some joints, as the skeleton has them.
        let r: Vec<f32> =
            posed.rotations_of(&[7, 11, 21], &d).unwrap().flatten_all().unwrap().to_vec1().unwrap();
        for (k, j) in [7, 11, 21].iter().enumerate() {
            let m = mats(want.rotations[*j]);
            for (a, b) in r[k * 9..k * 9 + 9].iter().zip(&m) {
                assert!((a - b).abs() < 1e-5, "joint {j}");
            }
        }
    }
}
