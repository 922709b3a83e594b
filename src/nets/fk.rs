//! Forward kinematics as tensor ops, so that losses on joint positions send gradients back to
//! rotations (training the pose prior, solving IK). Same convention as
//! [`crate::body::Skeleton::fk`]: a joint's world rotation is its parent's times its local
//! rotation, and it sits at its parent's position plus the parent's rotation of its offset.

use crate::body::joints::PARENTS;
use crate::body::{Skeleton, JOINTS};
use candle_core::{Device, Result, Tensor};

/// `[..., 3, 3] × [..., 3, 3]` as element-wise products and a sum. For 3×3 matrices this
/// beats a matrix-multiply kernel, whose threading costs more than the arithmetic (measured
/// 3× on inverse kinematics).
pub fn mat3_mul(a: &Tensor, b: &Tensor) -> Result<Tensor> {
    let n = a.rank();
    a.unsqueeze(n)?.broadcast_mul(&b.unsqueeze(n - 2)?)?.sum(n - 1)
}

pub struct Fk {
    /// Each joint's offset from its parent, `[1, 3]` (a row, to multiply matrix rows with).
    offsets: Vec<Tensor>,
    /// Joints that are somebody's parent: only their world rotations are needed.
    has_children: [bool; JOINTS],
}

impl Fk {
    pub fn new(skeleton: &Skeleton, device: &Device) -> Result<Fk> {
        let offsets = skeleton.offsets.iter().map(|o| Tensor::from_slice(&o.to_array(), (1, 3), device)).collect::<Result<_>>()?;
        let mut has_children = [false; JOINTS];
        for &p in PARENTS.iter().skip(1) {
            has_children[p as usize] = true;
        }
        Ok(Fk { offsets, has_children })
    }

    /// World joint positions `[b, 24, 3]` from the root's world rotation `[b, 3, 3]` and
    /// position `[b, 3]` and the local rotations of joints 1.. as `[b, n, 3, 3]`, `n` ≥ 21
    /// (joints past `n` keep their rest orientation: they only move their children, and the
    /// hands have none).
    pub fn positions(&self, root_rotation: &Tensor, root: &Tensor, local: &Tensor) -> Result<Tensor> {
        let b = root.dim(0)?;
        let n = local.dim(1)?;
        let mut rot: Vec<Option<Tensor>> = vec![None; JOINTS];
        let mut pos: Vec<Tensor> = Vec::with_capacity(JOINTS);
        rot[0] = Some(root_rotation.clone());
        pos.push(root.reshape((b, 3))?);
        for j in 1..JOINTS {
            let p = PARENTS[j] as usize;
            let parent = rot[p].as_ref().expect("parents come first").clone();
            pos.push((&pos[p] + parent.broadcast_mul(&self.offsets[j])?.sum(2)?)?);
            if self.has_children[j] {
                rot[j] = Some(if j - 1 < n { mat3_mul(&parent, &local.narrow(1, j - 1, 1)?.squeeze(1)?)? } else { parent });
            }
        }
        Tensor::stack(&pos, 1)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::{Mat3, Quat, Vec3};

    #[test]
    fn tensor_fk_matches_the_skeletons_fk() {
        let s = Skeleton::get();
        let local: [Quat; JOINTS] = std::array::from_fn(|j| Quat::from_euler(glam::EulerRot::ZXY, 0.2 * j as f32, -0.1 * j as f32, 0.3));
        let root = Vec3::new(0.5, 0.9, -1.0);
        let want = s.fk(root, &local).positions;
        let d = Device::Cpu;
        let mats = |q: Quat| {
            let m = Mat3::from_quat(q);
            (0..3).flat_map(|r| (0..3).map(move |c| m.col(c)[r])).collect::<Vec<f32>>()
        };
        let root_rot = Tensor::from_vec(mats(local[0]), (1, 3, 3), &d).unwrap();
        let locals: Vec<f32> = (1..22).flat_map(|j| mats(local[j])).collect();
        let locals = Tensor::from_vec(locals, (1, 21, 3, 3), &d).unwrap();
        let got: Vec<Vec<Vec<f32>>> = Fk::new(s, &d).unwrap().positions(&root_rot, &Tensor::from_slice(&root.to_array(), (1, 3), &d).unwrap(), &locals).unwrap().to_vec3().unwrap();
        for j in 0..JOINTS {
            let g = Vec3::from_slice(&got[0][j]);
            assert!(g.distance(want[j]) < 1e-5, "joint {j}: {g} vs {}", want[j]);
        }
    }
}
