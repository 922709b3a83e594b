//! A self-contained HTML preview: the viewer in `assets/viewer/viewer.html` (our own small
//! WebGL2 renderer: orbit camera, play/pause, frame slider) with the motion, the skinned body
//! and the scene embedded as base64 float arrays. Works offline; fetches nothing.

use super::Take;
use crate::body::mesh::BodyMesh;
use crate::body::{JOINTS, Skeleton};
use base64::Engine;
use glam::Mat4;

const VIEWER: &str = include_str!("../../assets/viewer/viewer.html");

fn b64_f32(v: impl IntoIterator<Item = f32>) -> String {
    let bytes: Vec<u8> = v.into_iter().flat_map(|x| x.to_le_bytes()).collect();
    base64::engine::general_purpose::STANDARD.encode(bytes)
}

pub fn write(take: &Take) -> String {
    let skel = Skeleton::get();
    let m = take.motion;
    let mesh = take.mesh.unwrap_or_else(|| BodyMesh::get());
    let inv_bind: Vec<Mat4> = skel.bind.iter().map(|b| b.inverse()).collect();
    // Per frame, per joint: the skinning matrix World·Bind⁻¹ as three rows of four.
    let mut bones = Vec::with_capacity(m.len() * JOINTS * 12);
    for f in 0..m.len() {
        let pose = m.pose(skel, f);
        for j in 0..JOINTS {
            let s =
                Mat4::from_rotation_translation(pose.rotations[j], pose.positions[j]) * inv_bind[j];
            let r = s.transpose();
            bones.extend(r.x_axis.to_array());
            bones.extend(r.y_axis.to_array());
            bones.extend(r.z_axis.to_array());
        }
    }
    let indices: Vec<u8> = mesh.triangles.iter().flatten().flat_map(|i| i.to_le_bytes()).collect();
    let joints: Vec<u8> = mesh.joints.iter().flatten().map(|&j| j as u8).collect();
    let enc = |b: &[u8]| base64::engine::general_purpose::STANDARD.encode(b);
    let scene = take.scene.map(|s| {
        let (mut pos, mut nrm) = (Vec::new(), Vec::new());
        for o in &s.objects {
            for t in &o.triangles {
                let n = t.normal();
                for v in t.0 {
                    pos.extend(v.to_array());
                    nrm.extend(n.to_array());
                }
            }
        }
        serde_json::json!({ "positions": b64_f32(pos), "normals": b64_f32(nrm) })
    });
    let data = serde_json::json!({
        "fps": m.fps,
        "frames": m.len(),
        "doc": take.doc,
        "bones": b64_f32(bones),
        "roots": b64_f32(m.root.iter().flat_map(|p| p.to_array())),
        "body": {
            "positions": b64_f32(mesh.positions.iter().flat_map(|p| p.to_array())),
            "normals": b64_f32(mesh.normals.iter().flat_map(|p| p.to_array())),
            "weights": b64_f32(mesh.weights.iter().flatten().copied()),
            "joints": enc(&joints),
            "indices": enc(&indices),
        },
        "scene": scene,
    });
    // JSON inside <script>: keep `</` from closing the element.
    VIEWER.replace("/*CHOREO_DATA*/", &data.to_string().replace("</", "<\\/"))
}
