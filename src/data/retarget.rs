//! Retargeting by world-space geometry (DESIGN.md): source joint positions → for each of our
//! joints, the world rotation that carries our T-pose bone onto the source bone (swing), with
//! the twist fixed by a second, anatomical direction; local rotations from those; the root
//! scaled by the ratio of leg lengths. Source rest poses differ (Bandai's zero pose lies along
//! +X, CMU's is a T-pose, ASF's is T-like), and none of that matters here: only positions are
//! used.

use super::DataError;
use super::maps::JointMap;
use crate::body::joints::{JOINT_NAMES, PARENTS};
use crate::body::{JOINTS, Skeleton};
use crate::motion::Motion;
use glam::{Mat3, Quat, Vec3};

/// A source clip as world joint positions in metres, Y up.
#[derive(Clone, Debug)]
pub struct SourceClip {
    pub name: String,
    pub fps: f32,
    pub joint_names: Vec<String>,
    pub positions: Vec<Vec<Vec3>>,
}

impl SourceClip {
    pub fn joint(&self, name: &str) -> Option<usize> {
        self.joint_names.iter().position(|n| n == name)
    }

    /// From a BVH file, with its map's units; `z_up` converts a Z-up file.
    pub fn from_bvh(name: &str, bvh: &super::bvh::Bvh, map: &JointMap, z_up: bool) -> SourceClip {
        let s = map.metres_per_unit;
        let first = usize::from(map.drop_first_frame && bvh.frames.len() > 1);
        let positions = (first..bvh.frames.len())
            .map(|f| {
                bvh.world(f)
                    .0
                    .into_iter()
                    .map(|p| {
                        let p = p * s;
                        if z_up { Vec3::new(p.x, p.z, -p.y) } else { p }
                    })
                    .collect()
            })
            .collect();
        SourceClip {
            name: name.to_string(),
            fps: bvh.fps(),
            joint_names: bvh.joints.iter().map(|j| j.name.clone()).collect(),
            positions,
        }
    }
}

/// Where our 24 joints are in one source frame (derived joints filled in).
fn our_points(
    idx: &[Option<usize>; JOINTS],
    tips: &[Option<usize>; 2],
    frame: &[Vec3],
    skel: &Skeleton,
) -> [Vec3; JOINTS] {
    let mut p = [Vec3::ZERO; JOINTS];
    for j in 0..JOINTS {
        if let Some(i) = idx[j] {
            p[j] = frame[i];
        }
    }
    if idx[6].is_none() {
        p[6] = (p[3] + p[9]) * 0.5;
    }
    // Hands: beyond the wrist, along the source's hand if it has one, else the forearm.
    for (side, (w, e, h)) in [(20usize, 18usize, 22usize), (21, 19, 23)].into_iter().enumerate() {
        let dir = match tips[side] {
            Some(t) => (frame[t] - p[w]).normalize_or(p[w] - p[e]),
            None => (p[w] - p[e]).normalize_or(Vec3::X),
        };
        p[h] = p[w] + dir.normalize_or(Vec3::X) * skel.offsets[h].length();
    }
    p
}

/// The primary and secondary directions that fix joint `j`'s world frame, from the joints'
/// positions. `None`: the joint takes its parent's world rotation (leaves).
fn directions(j: usize, p: &[Vec3; JOINTS]) -> Option<(Vec3, Vec3)> {
    let lateral = |a: usize, b: usize| p[a] - p[b];
    let shoulders = lateral(16, 17);
    let up = p[12] - p[9];
    // Forearm bend, or the chest's forward when the arm is straight.
    let arm_secondary = |s: usize, e: usize, w: usize| {
        let upper = (p[e] - p[s]).normalize_or_zero();
        let fore = p[w] - p[e];
        let bend = fore - upper * upper.dot(fore);
        if bend.length() > 0.2 * fore.length() { bend } else { shoulders.cross(up) }
    };
    Some(match j {
        // The hip line and the trunk (pelvis to chest): spines curve differently between
        // skeletons, so the pelvis must not take its pitch from the first spine bone.
        0 => (lateral(1, 2), p[9] - p[0]),
        3 => (p[6] - p[3], shoulders),
        6 => (p[9] - p[6], shoulders),
        9 => (p[12] - p[9], shoulders),
        12 => (p[15] - p[12], shoulders),
        13 => (p[16] - p[13], up),
        14 => (p[17] - p[14], up),
        16 => (p[18] - p[16], arm_secondary(16, 18, 20)),
        17 => (p[19] - p[17], arm_secondary(17, 19, 21)),
        18 => (p[20] - p[18], arm_secondary(16, 18, 20)),
        19 => (p[21] - p[19], arm_secondary(17, 19, 21)),
        20 => (p[22] - p[20], arm_secondary(16, 18, 20)),
        21 => (p[23] - p[21], arm_secondary(17, 19, 21)),
        1 => (p[4] - p[1], p[10] - p[7]),
        2 => (p[5] - p[2], p[11] - p[8]),
        4 => (p[7] - p[4], p[10] - p[7]),
        5 => (p[8] - p[5], p[11] - p[8]),
        7 => (p[10] - p[7], p[4] - p[7]),
        8 => (p[11] - p[8], p[5] - p[8]),
        _ => return None,
    })
}

fn frame_of(primary: Vec3, secondary: Vec3) -> Option<Mat3> {
    let x = primary.try_normalize()?;
    let y = (secondary - x * x.dot(secondary)).try_normalize()?;
    Some(Mat3::from_cols(x, y, x.cross(y)))
}

pub struct Retargeted {
    pub motion: Motion,
    /// Mean angle (degrees) between our bone and the source's, per bone, named by the joint it
    /// ends at (`left_knee`: the thigh). A joint with several children (pelvis, spine3) aligns
    /// its first bone exactly; its other bones show how the skeletons' proportions differ.
    pub bone_error_deg: Vec<(String, f32)>,
}

pub fn retarget(clip: &SourceClip, map: &JointMap) -> Result<Retargeted, DataError> {
    let skel = Skeleton::get();
    let mut idx = [None; JOINTS];
    for j in 0..JOINTS {
        if let Some(name) = map.joints[j] {
            idx[j] = Some(clip.joint(name).ok_or_else(|| {
                DataError::new(
                    &clip.name,
                    format!(
                        "no joint `{name}` (the {} joint map needs it for `{}`)",
                        map.name, JOINT_NAMES[j]
                    ),
                )
            })?);
        }
    }
    let tips = map.hand_tips.map(|t| t.and_then(|n| clip.joint(n)));
    if clip.positions.is_empty() {
        return Err(DataError::new(&clip.name, "the clip has no frames"));
    }
    // Our rest frames, from the same construction on the rest positions.
    let rest = skel.rest;
    let rest_frames: [Option<Mat3>; JOINTS] =
        std::array::from_fn(|j| directions(j, &rest).and_then(|(a, b)| frame_of(a, b)));
    // Root scale: our leg over the source's (first frame; bone lengths do not change).
    let p0 = our_points(&idx, &tips, &clip.positions[0], skel);
    let source_leg = p0[1].distance(p0[4]) + p0[4].distance(p0[7]);
    // Written negated so that NaN is refused too.
    #[allow(clippy::neg_cmp_op_on_partial_ord)]
    if !(source_leg > 1e-3) {
        return Err(DataError::new(&clip.name, "the source's legs have no length"));
    }
    let scale = skel.leg_length() / source_leg;

    let mut motion = Motion::new(clip.fps);
    let mut err_sum = [0.0f64; JOINTS];
    let mut err_n = [0usize; JOINTS];
    let mut prev: Option<[Quat; JOINTS]> = None;
    for frame in &clip.positions {
        let p = our_points(&idx, &tips, frame, skel);
        let mut world = [Quat::IDENTITY; JOINTS];
        for j in 0..JOINTS {
            let parent = if j == 0 { None } else { Some(PARENTS[j] as usize) };
            let src = directions(j, &p).and_then(|(a, b)| frame_of(a, b));
            world[j] = match (src, rest_frames[j]) {
                (Some(s), Some(r)) => Quat::from_mat3(&(s * r.transpose())).normalize(),
                _ => parent.map_or(Quat::IDENTITY, |q| world[q]),
            };
        }
        let mut local: [Quat; JOINTS] = std::array::from_fn(|j| {
            if j == 0 {
                world[0]
            } else {
                (world[PARENTS[j] as usize].inverse() * world[j]).normalize()
            }
        });
        // Keep quaternions on one hemisphere frame to frame (no sign flips for later slerps).
        if let Some(pr) = prev {
            for j in 0..JOINTS {
                if local[j].dot(pr[j]) < 0.0 {
                    local[j] = -local[j];
                }
            }
        }
        prev = Some(local);
        // Place the root so our hips' midpoint lands on the source's (scaled): the pelvis
        // joint sits at different heights above the hips in different skeletons.
        let hips = |q: &[Vec3; JOINTS]| (q[1] + q[2]) * 0.5;
        let root = hips(&p) * scale - world[0] * (hips(&rest) - rest[0]);
        // Bone-direction error of the result against the source.
        let ours = skel.fk(root, &local).positions;
        for j in 1..JOINTS {
            let parent = PARENTS[j] as usize;
            if idx[j].is_none() || idx[parent].is_none() {
                continue;
            }
            let a = (ours[j] - ours[parent]).normalize_or_zero();
            let b = (p[j] - p[parent]).normalize_or_zero();
            err_sum[j] += a.dot(b).clamp(-1.0, 1.0).acos().to_degrees() as f64;
            err_n[j] += 1;
        }
        motion.push(root, local);
    }
    let bone_error_deg = (0..JOINTS)
        .filter(|&j| err_n[j] > 0)
        .map(|j| (JOINT_NAMES[j].to_string(), (err_sum[j] / err_n[j] as f64) as f32))
        .collect();
    Ok(Retargeted { motion, bone_error_deg })
}
