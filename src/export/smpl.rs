//! SMPL-style `.npz` (AMASS layout) for SMPL tools: `poses` N × 72 axis-angle (our local
//! rotations: same joints, same T-pose rest), `trans` N × 3, `betas` (10 zeros: choreo's body
//! is not an SMPL shape), `gender` ("neutral"), `mocap_framerate`, Y up. `trans` is the pelvis
//! position minus choreo's rest pelvis position; `choreo_root` keeps the exact pelvis
//! positions so choreo reads its own files back exactly.

use super::Take;
use crate::body::Skeleton;
use crate::npz::{self, Array, Entry};

pub fn write(take: &Take) -> Vec<u8> {
    let m = take.motion;
    let n = m.len();
    let rest = Skeleton::get().rest[0];
    let poses: Vec<f64> = m
        .rotations
        .iter()
        .flat_map(|r| r.iter().flat_map(|q| q.normalize().to_scaled_axis().to_array()))
        .map(f64::from)
        .collect();
    let trans: Vec<f64> =
        m.root.iter().flat_map(|p| (*p - rest).to_array()).map(f64::from).collect();
    let root: Vec<f64> = m.root.iter().flat_map(|p| p.to_array()).map(f64::from).collect();
    npz::write(&[
        ("poses", Entry::Array(Array::new(vec![n, 72], poses))),
        ("trans", Entry::Array(Array::new(vec![n, 3], trans))),
        ("betas", Entry::Array(Array::new(vec![10], vec![0.0; 10]))),
        ("gender", Entry::Text("neutral".into())),
        ("mocap_framerate", Entry::Array(Array::new(vec![], vec![m.fps as f64]))),
        ("choreo_root", Entry::Array(Array::new(vec![n, 3], root))),
    ])
}
