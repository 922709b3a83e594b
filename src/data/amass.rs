//! AMASS / SMPL `.npz` clips: `poses` (N × 72 SMPL, or N × 156 SMPL-H whose first 66 values are
//! the 22 body joints), `trans` (N × 3), `mocap_framerate`. Our skeleton has SMPL's topology and
//! T-pose rest, so the axis-angle pose parameters are our local rotations. Without the SMPL
//! model (licence-restricted) the pelvis's offset from `trans` is unknown, so the clip is set
//! on the floor: its lowest toe at the rest pose's toe height. Files choreo wrote carry
//! `choreo_root`, the exact pelvis positions, and round-trip exactly.

use super::DataError;
use crate::body::{JOINTS, Skeleton};
use crate::motion::Motion;
use crate::npz::{self, Entry};
use glam::{Quat, Vec3};

pub fn load(path: &std::path::Path, z_up: bool) -> Result<Motion, DataError> {
    let name = path.display().to_string();
    let bytes =
        std::fs::read(path).map_err(|e| DataError::new(&name, format!("cannot read: {e}")))?;
    from_bytes(&name, &bytes, z_up)
}

pub fn from_bytes(name: &str, bytes: &[u8], z_up: bool) -> Result<Motion, DataError> {
    let name = name.to_string();
    let entries = npz::read(bytes).map_err(|e| DataError::new(&name, e))?;
    let array = |key: &str| match entries.get(key) {
        Some(Entry::Array(a)) => Ok(a),
        _ => Err(DataError::new(
            &name,
            format!("no `{key}` array (an AMASS/SMPL npz has poses, trans and mocap_framerate)"),
        )),
    };
    let poses = array("poses")?;
    let trans = array("trans")?;
    let fps = ["mocap_framerate", "mocap_frame_rate"]
        .iter()
        .find_map(|k| array(k).ok().and_then(|a| a.scalar()))
        .ok_or_else(|| DataError::new(&name, "no `mocap_framerate`"))? as f32;
    // Written negated so that NaN is refused too.
    #[allow(clippy::neg_cmp_op_on_partial_ord)]
    if !(fps > 0.0) {
        return Err(DataError::new(&name, "the frame rate must be positive"));
    }
    let (n, width) = match poses.shape.as_slice() {
        [n, w] if *w >= 66 => (*n, *w),
        s => {
            return Err(DataError::new(
                &name,
                format!("`poses` has shape {s:?}; expected N × 72 (SMPL) or N × 156 (SMPL-H)"),
            ));
        }
    };
    if trans.shape != [n, 3] {
        return Err(DataError::new(
            &name,
            format!("`trans` has shape {:?}; expected {n} × 3", trans.shape),
        ));
    }
    if n == 0 {
        return Err(DataError::new(&name, "the clip has no frames"));
    }
    let body_joints = if width >= 72 && width != 156 && width != 165 { 24 } else { 22 };
    let up =
        if z_up { Quat::from_rotation_x(-std::f32::consts::FRAC_PI_2) } else { Quat::IDENTITY };
    let mut m = Motion::new(fps);
    for i in 0..n {
        let row = &poses.data[i * width..(i + 1) * width];
        let mut rot = [Quat::IDENTITY; JOINTS];
        for (j, r) in rot.iter_mut().enumerate().take(body_joints) {
            *r = Quat::from_scaled_axis(Vec3::new(
                row[j * 3] as f32,
                row[j * 3 + 1] as f32,
                row[j * 3 + 2] as f32,
            ));
        }
        rot[0] = (up * rot[0]).normalize();
        let t = &trans.data[i * 3..i * 3 + 3];
        m.push(up * Vec3::new(t[0] as f32, t[1] as f32, t[2] as f32), rot);
    }
    match entries.get("choreo_root") {
        Some(Entry::Array(a)) if a.shape == [n, 3] => {
            for i in 0..n {
                m.root[i] = Vec3::new(
                    a.data[i * 3] as f32,
                    a.data[i * 3 + 1] as f32,
                    a.data[i * 3 + 2] as f32,
                );
            }
        }
        _ => {
            let skel = Skeleton::get();
            let lowest =
                m.positions(skel).iter().map(|p| p[10].y.min(p[11].y)).fold(f32::MAX, f32::min);
            let lift = skel.rest[10].y - lowest;
            for r in &mut m.root {
                r.y += lift;
            }
        }
    }
    Ok(m.resample(crate::motion::FPS))
}
