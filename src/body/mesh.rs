//! The skinned CC0 body mesh: the MakeHuman hm08 base mesh (13,380 vertices) rebound from its
//! 53-bone `game_engine` rig to our 24 joints, in its A-pose bind. Shipped as
//! `assets/body/body.safetensors` (built by `choreo data body` from the GLB in
//! `../shared/body/makehuman`), loaded at start-up in a few milliseconds.

use crate::body::joints::JOINT_NAMES;
use crate::files::DataError;
use glam::Vec3;
use std::collections::HashMap;
use std::sync::OnceLock;

#[derive(Clone, Debug)]
pub struct BodyMesh {
    /// A-pose bind positions, metres, Y up, floor at 0, facing +Z.
    pub positions: Vec<Vec3>,
    pub normals: Vec<Vec3>,
    pub triangles: Vec<[u32; 3]>,
    /// Up to four of our joints per vertex, weights summing to 1.
    pub joints: Vec<[u16; 4]>,
    pub weights: Vec<[f32; 4]>,
}

const BIN: &[u8] = include_bytes!("../../assets/body/body.safetensors");

impl BodyMesh {
    pub fn get() -> &'static BodyMesh {
        static M: OnceLock<BodyMesh> = OnceLock::new();
        M.get_or_init(|| {
            BodyMesh::from_safetensors(BIN)
                .expect("assets/body/body.safetensors is built by `choreo data body`")
        })
    }

    pub fn from_safetensors(bytes: &[u8]) -> Result<BodyMesh, String> {
        let st = safetensors::SafeTensors::deserialize(bytes).map_err(|e| e.to_string())?;
        let f32s = |name: &str| -> Result<Vec<f32>, String> {
            let t = st.tensor(name).map_err(|e| format!("{name}: {e}"))?;
            Ok(t.data()
                .chunks_exact(4)
                .map(|c| f32::from_le_bytes([c[0], c[1], c[2], c[3]]))
                .collect())
        };
        let u32s = |name: &str| -> Result<Vec<u32>, String> {
            let t = st.tensor(name).map_err(|e| format!("{name}: {e}"))?;
            Ok(t.data()
                .chunks_exact(4)
                .map(|c| u32::from_le_bytes([c[0], c[1], c[2], c[3]]))
                .collect())
        };
        let v3 = |v: Vec<f32>| {
            v.chunks_exact(3).map(|c| Vec3::new(c[0], c[1], c[2])).collect::<Vec<_>>()
        };
        let positions = v3(f32s("positions")?);
        let normals = v3(f32s("normals")?);
        let triangles = u32s("triangles")?.chunks_exact(3).map(|c| [c[0], c[1], c[2]]).collect();
        let joints = u32s("joints")?
            .chunks_exact(4)
            .map(|c| [c[0] as u16, c[1] as u16, c[2] as u16, c[3] as u16])
            .collect();
        let weights = f32s("weights")?.chunks_exact(4).map(|c| [c[0], c[1], c[2], c[3]]).collect();
        Ok(BodyMesh { positions, normals, triangles, joints, weights })
    }

    pub fn to_safetensors(&self) -> Vec<u8> {
        use safetensors::tensor::{Dtype, TensorView};
        let f = |v: &[f32]| v.iter().flat_map(|x| x.to_le_bytes()).collect::<Vec<u8>>();
        let u = |v: &[u32]| v.iter().flat_map(|x| x.to_le_bytes()).collect::<Vec<u8>>();
        let pos: Vec<f32> = self.positions.iter().flat_map(|p| p.to_array()).collect();
        let nor: Vec<f32> = self.normals.iter().flat_map(|p| p.to_array()).collect();
        let tri: Vec<u32> = self.triangles.iter().flatten().copied().collect();
        let jnt: Vec<u32> = self.joints.iter().flatten().map(|&j| j as u32).collect();
        let wgt: Vec<f32> = self.weights.iter().flatten().copied().collect();
        let data = [
            ("positions", f(&pos), vec![self.positions.len(), 3], Dtype::F32),
            ("normals", f(&nor), vec![self.normals.len(), 3], Dtype::F32),
            ("triangles", u(&tri), vec![self.triangles.len(), 3], Dtype::U32),
            ("joints", u(&jnt), vec![self.joints.len(), 4], Dtype::U32),
            ("weights", f(&wgt), vec![self.weights.len(), 4], Dtype::F32),
        ];
        let views: Vec<(String, TensorView)> = data
            .iter()
            .map(|(n, b, s, d)| (n.to_string(), TensorView::new(*d, s.clone(), b).unwrap()))
            .collect();
        let meta = HashMap::from([
            (
                "source".to_string(),
                "MakeHuman hm08 base mesh, game_engine rig (CC0 1.0), rebound to SMPL-24 joints"
                    .to_string(),
            ),
            ("joints".to_string(), JOINT_NAMES.join(",")),
        ]);
        safetensors::tensor::serialize(views, Some(meta)).expect("serializable")
    }

    /// Rebind the GLB's skin to our joints: each of its bones goes to the SMPL joint that the
    /// map names for it; fingers to the hand; anything else to its nearest mapped ancestor.
    /// Weights of bones that land on the same joint are summed; the four largest are kept.
    pub fn from_glb(
        path: &std::path::Path,
        map: &HashMap<String, String>,
    ) -> Result<BodyMesh, DataError> {
        let name = path.display().to_string();
        let (doc, buffers, _) =
            gltf::import(path).map_err(|e| DataError::new(&name, e.to_string()))?;
        let skin = doc.skins().next().ok_or_else(|| DataError::new(&name, "no skin"))?;
        let bone_names: Vec<String> =
            skin.joints().map(|n| n.name().unwrap_or("").to_string()).collect();
        // Parents among skin joints.
        let mut parent: HashMap<String, String> = HashMap::new();
        for n in doc.nodes() {
            for c in n.children() {
                parent
                    .insert(c.name().unwrap_or("").to_string(), n.name().unwrap_or("").to_string());
            }
        }
        let by_bone: HashMap<&str, usize> = map
            .iter()
            .filter_map(|(smpl, bone)| {
                JOINT_NAMES.iter().position(|j| j == smpl).map(|i| (bone.as_str(), i))
            })
            .collect();
        let target = |bone: &str| -> Result<usize, DataError> {
            let finger =
                ["thumb", "index", "middle", "ring", "pinky"].iter().any(|f| bone.starts_with(f));
            if finger {
                return Ok(if bone.ends_with("_l") { 22 } else { 23 });
            }
            let mut b = bone.to_string();
            loop {
                if let Some(&j) = by_bone.get(b.as_str()) {
                    return Ok(j);
                }
                match parent.get(&b) {
                    Some(p) => b = p.clone(),
                    None => return Ok(0), // the rig's root sits under the pelvis
                }
            }
        };
        let bone_to_joint: Vec<usize> =
            bone_names.iter().map(|b| target(b)).collect::<Result<_, _>>()?;
        let mesh = doc.meshes().next().ok_or_else(|| DataError::new(&name, "no mesh"))?;
        let prim = mesh.primitives().next().ok_or_else(|| DataError::new(&name, "no primitive"))?;
        let reader = prim.reader(|b| Some(&buffers[b.index()]));
        let positions: Vec<Vec3> = reader
            .read_positions()
            .ok_or_else(|| DataError::new(&name, "no positions"))?
            .map(Vec3::from_array)
            .collect();
        let normals: Vec<Vec3> = reader
            .read_normals()
            .ok_or_else(|| DataError::new(&name, "no normals"))?
            .map(Vec3::from_array)
            .collect();
        let idx: Vec<u32> = reader
            .read_indices()
            .ok_or_else(|| DataError::new(&name, "no indices"))?
            .into_u32()
            .collect();
        let bones: Vec<[u16; 4]> = reader
            .read_joints(0)
            .ok_or_else(|| DataError::new(&name, "no joints"))?
            .into_u16()
            .collect();
        let bw: Vec<[f32; 4]> = reader
            .read_weights(0)
            .ok_or_else(|| DataError::new(&name, "no weights"))?
            .into_f32()
            .collect();
        let mut joints = Vec::with_capacity(positions.len());
        let mut weights = Vec::with_capacity(positions.len());
        for (b, w) in bones.iter().zip(&bw) {
            let mut acc = [0.0f32; 24];
            for k in 0..4 {
                acc[bone_to_joint[b[k] as usize]] += w[k];
            }
            let mut order: Vec<usize> = (0..24).collect();
            order.sort_by(|a, c| acc[*c].total_cmp(&acc[*a]));
            let top = [order[0], order[1], order[2], order[3]];
            let sum: f32 = top.iter().map(|&j| acc[j]).sum();
            joints.push(top.map(|j| j as u16));
            weights.push(top.map(|j| {
                if sum > 0.0 {
                    acc[j] / sum
                } else if j == top[0] {
                    1.0
                } else {
                    0.0
                }
            }));
        }
        Ok(BodyMesh {
            positions,
            normals,
            triangles: idx.chunks_exact(3).map(|c| [c[0], c[1], c[2]]).collect(),
            joints,
            weights,
        })
    }
}

impl BodyMesh {
    /// The toe tip of a foot: the front-most vertex (in the bind pose) bound mostly to the
    /// foot's last joint (10 left, 11 right).
    pub fn toe_tip(&self, foot_joint: usize) -> usize {
        (0..self.positions.len())
            .filter(|&i| self.joints[i][0] as usize == foot_joint && self.weights[i][0] > 0.5)
            .max_by(|&a, &b| self.positions[a].z.total_cmp(&self.positions[b].z))
            .unwrap_or(0)
    }

    /// One vertex, skinned by a world pose.
    pub fn skin_vertex(
        &self,
        skeleton: &crate::body::Skeleton,
        pose: &crate::body::WorldPose,
        vertex: usize,
    ) -> Vec3 {
        (0..4)
            .map(|k| {
                let j = self.joints[vertex][k] as usize;
                let m = glam::Mat4::from_rotation_translation(pose.rotations[j], pose.positions[j])
                    * skeleton.bind[j].inverse();
                m.transform_point3(self.positions[vertex]) * self.weights[vertex][k]
            })
            .sum()
    }
}

/// Linear blend skinning: the mesh posed by a world pose (`M_j = World_j · Bind_j⁻¹`).
pub fn skin(
    mesh: &BodyMesh,
    skeleton: &crate::body::Skeleton,
    pose: &crate::body::WorldPose,
) -> Vec<Vec3> {
    let m: Vec<glam::Mat4> = (0..crate::body::JOINTS)
        .map(|j| {
            glam::Mat4::from_rotation_translation(pose.rotations[j], pose.positions[j])
                * skeleton.bind[j].inverse()
        })
        .collect();
    mesh.positions
        .iter()
        .zip(mesh.joints.iter().zip(&mesh.weights))
        .map(|(p, (js, ws))| (0..4).map(|k| m[js[k] as usize].transform_point3(*p) * ws[k]).sum())
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::body::{JOINTS, Skeleton};
    use glam::Quat;

    #[test]
    fn the_shipped_mesh_is_the_whole_body_with_normalized_weights() {
        let m = BodyMesh::get();
        assert_eq!(m.positions.len(), 13_380);
        let top = m.positions.iter().map(|p| p.y).fold(0.0, f32::max);
        assert!((top - 1.666).abs() < 0.01, "{top}");
        for w in &m.weights {
            assert!((w.iter().sum::<f32>() - 1.0).abs() < 1e-4);
        }
        assert!(m.triangles.iter().flatten().all(|&i| (i as usize) < m.positions.len()));
    }

    #[test]
    fn skinning_the_bind_pose_gives_the_mesh_back_and_the_t_pose_raises_the_arms() {
        let s = Skeleton::get();
        let m = BodyMesh::get();
        // The bind pose as a world pose.
        let bind = crate::body::WorldPose {
            positions: std::array::from_fn(|j| s.bind[j].w_axis.truncate()),
            rotations: std::array::from_fn(|j| Quat::from_mat4(&s.bind[j])),
        };
        let same = skin(m, s, &bind);
        let err = same.iter().zip(&m.positions).map(|(a, b)| a.distance(*b)).fold(0.0, f32::max);
        assert!(err < 1e-4, "{err}");
        // T-pose: the left hand's vertices go up to shoulder height.
        let t = skin(m, s, &s.fk(s.rest[0], &[Quat::IDENTITY; JOINTS]));
        let hand: Vec<usize> = (0..m.positions.len())
            .filter(|&i| m.joints[i][0] == 22 && m.weights[i][0] > 0.9)
            .collect();
        assert!(!hand.is_empty());
        let y = hand.iter().map(|&i| t[i].y).sum::<f32>() / hand.len() as f32;
        assert!((y - s.rest[16].y).abs() < 0.08, "hand at {y}, shoulder at {}", s.rest[16].y);
    }
}
