//! Foot contact clean-up: where a foot's toe tip is on the floor and nearly still, pin it there.
//!
//! WalkNet's feet slide a little while planted, because each frame is a fresh prediction. This
//! pass finds each foot's contacts (runs of frames with the toe tip within `height` of the
//! floor and moving slower than `speed`), holds the foot at the mean of where the network put it
//! during the run, and moves the leg there with analytic two-bone IK (hip and knee turn; the
//! ankle keeps its orientation, so the whole foot moves rigidly). The correction fades in and
//! out over `blend` frames either side of a contact, and a toe below the floor in a contact is
//! lifted onto it. Outside its contacts a foot is lifted, the same way, to at least the height
//! real feet have at its speed (`swing`): WalkNet's swinging toes skim the floor and dip
//! through it. Held frames are never lifted. The pelvis is not touched.
//!
//! Height alone is not a contact: WalkNet's toes pass within a few centimetres of the floor in
//! mid-swing, at 10–20 cm a frame, and contacts found by height ran across whole steps (a run
//! of 24 frames covered 0.9 m); pinned at its mean, the leg was stretched towards a point far
//! behind or ahead, and the ankles of `scripts/tour.choreo` were moved 33 cm on average.

use crate::body::mesh::BodyMesh;
use crate::body::{JOINTS, Skeleton};
use crate::motion::Motion;
use glam::{Quat, Vec3};

#[derive(Clone, Copy, Debug, serde::Serialize, serde::Deserialize, PartialEq)]
#[serde(default, deny_unknown_fields)]
pub struct FootLock {
    /// Toe-tip height above the floor (metres) below which a foot may be planted.
    pub height: f32,
    /// Horizontal toe-tip speed (m/s) below which it may be planted: a planted foot of the
    /// network slides at 1–4 cm a frame, a swinging one moves 10–20.
    pub speed: f32,
    /// Farthest (metres) a contact may slide and still be held at one point: a contact that
    /// slid further glides through the means of its parts instead (see [`glide`]).
    pub max_slide: f32,
    /// Frames over which a correction fades in before a contact and out after it.
    pub blend: usize,
    /// Whether a foot in swing is lifted to at least the height real feet have at its speed
    /// (`swing`).
    pub swing_lift: bool,
}

impl Default for FootLock {
    fn default() -> Self {
        FootLock { height: 0.03, speed: 1.2, max_slide: 0.15, blend: 4, swing_lift: true }
    }
}

/// (hip, knee, ankle, toe joint) of the left and right legs.
const LEGS: [[usize; 4]; 2] = [[1, 4, 7, 10], [2, 5, 8, 11]];

/// The motion with its feet pinned where they touch the floor at `floor`.
pub fn lock_feet(m: &Motion, floor: f32, params: FootLock) -> Motion {
    lock_feet_holding(m, floor, params, &[])
}

/// `lock_feet`, where the frames marked in `held` (an action's hold: its anchor pose, which
/// put the feet where the plan wants them) are right as they are: a contact that takes in
/// any of them pins the foot where the nearest of them has it, not at the contact's mean.
pub fn lock_feet_holding(m: &Motion, floor: f32, params: FootLock, held: &[bool]) -> Motion {
    let skel = Skeleton::get();
    let mesh = BodyMesh::get();
    let mut out = m.clone();
    for leg in LEGS {
        let toe = mesh.toe_tip(leg[3]);
        let track: Vec<Vec3> =
            (0..m.len()).map(|f| mesh.skin_vertex(skel, &out.pose(skel, f), toe)).collect();
        let (mut offsets, planted) = corrections(&track, floor, m.fps, params, held);
        if params.swing_lift {
            let joint: Vec<Vec3> =
                (0..m.len()).map(|f| out.pose(skel, f).positions[leg[3]]).collect();
            // The toe joint's floor: its height where the foot is planted (it sits above the sole).
            let mut flat: Vec<f32> =
                joint.iter().zip(&planted).filter(|(_, p)| **p).map(|(j, _)| j.y).collect();
            flat.sort_by(f32::total_cmp);
            let mut points = vec![super::swing::Point {
                track: &track,
                floor,
                clearance: &super::swing::TOE_TIP,
            }];
            if let Some(h) = flat.get(flat.len() / 2) {
                points.push(super::swing::Point {
                    track: &joint,
                    floor: *h,
                    clearance: &super::swing::TOE_JOINT,
                });
            }
            let current: Vec<f32> = offsets.iter().map(|o| o.y).collect();
            // A hold is the anchor pose as the plan wants it, wherever its feet are.
            let stays: Vec<bool> = planted
                .iter()
                .enumerate()
                .map(|(i, p)| *p || held.get(i).copied().unwrap_or(false))
                .collect();
            for (o, up) in
                offsets.iter_mut().zip(super::swing::lift(&points, m.fps, &stays, &current))
            {
                o.y += up;
            }
        }
        for (f, o) in offsets.iter().enumerate() {
            if o.length_squared() > 1e-10 {
                move_foot(skel, &mut out.rotations[f], out.root[f], leg, *o);
            }
        }
    }
    out
}

/// Per frame, how far the foot should move: to the contact's pinned point inside a contact,
/// fading to nothing outside; and which frames are in a contact.
fn corrections(
    track: &[Vec3],
    floor: f32,
    fps: f32,
    params: FootLock,
    held: &[bool],
) -> (Vec<Vec3>, Vec<bool>) {
    let n = track.len();
    let is_held = |i: usize| held.get(i).copied().unwrap_or(false);
    let speed = super::swing::speed_of(track, fps);
    let planted: Vec<bool> = (0..n)
        .map(|i| track[i].y - floor < params.height && (speed[i] < params.speed || is_held(i)))
        .collect();
    let mut offsets = vec![Vec3::ZERO; n];
    let mut runs = Vec::new();
    let mut f = 0;
    while f < n {
        if !planted[f] {
            f += 1;
            continue;
        }
        let start = f;
        while f < n && planted[f] {
            f += 1;
        }
        runs.push(start..f);
    }
    for run in &runs {
        let glide = glide(&track[run.clone()], params.max_slide);
        for i in run.clone() {
            let lift = (floor - track[i].y).max(0.0);
            // A held frame stays where it is; the frames between holds slide the foot from the
            // one hold's place to the next's; frames on one side of a hold keep its place.
            let before = (run.start..=i).rev().find(|&k| is_held(k));
            let after = (i..run.end).find(|&k| is_held(k));
            let pin = match (before, after) {
                (Some(a), Some(b)) if a == b => track[i].with_y(0.0),
                (Some(a), Some(b)) => {
                    track[a].with_y(0.0).lerp(track[b].with_y(0.0), (i - a) as f32 / (b - a) as f32)
                }
                (Some(k), None) | (None, Some(k)) => track[k].with_y(0.0),
                (None, None) => glide[i - run.start],
            };
            offsets[i] = (pin - track[i].with_y(0.0)) + Vec3::Y * lift;
        }
    }
    // Fade between contacts: linearly from one contact's edge to the next's where they are
    // close, else down to zero within `blend` frames of each.
    let b = params.blend as f32 + 1.0;
    for w in 0..=runs.len() {
        let prev = w.checked_sub(1).map(|k| (runs[k].end - 1, offsets[runs[k].end - 1]));
        let next = runs.get(w).map(|r| (r.start, offsets[r.start]));
        let (lo, hi) = (prev.map_or(0, |p| p.0 + 1), next.map_or(n, |q| q.0));
        for i in lo..hi {
            offsets[i] = match (prev, next) {
                (Some((a, oa)), Some((c, oc))) if (c - a) as f32 <= 2.0 * b => {
                    oa.lerp(oc, (i - a) as f32 / (c - a) as f32)
                }
                _ => {
                    let fa =
                        prev.map_or(Vec3::ZERO, |(a, oa)| oa * (1.0 - (i - a) as f32 / b).max(0.0));
                    let fc =
                        next.map_or(Vec3::ZERO, |(c, oc)| oc * (1.0 - (c - i) as f32 / b).max(0.0));
                    fa + fc
                }
            };
        }
    }
    (offsets, planted)
}

/// Where a contact holds the foot, frame by frame: the mean of where the network put it, or,
/// for a contact that slid further than `max_slide`, a glide through the means of its parts
/// (each at most `max_slide` across), linear between their middle frames. One pin for a long
/// slide would stretch the leg towards it; a pin per part would jump at their seams.
fn glide(track: &[Vec3], max_slide: f32) -> Vec<Vec3> {
    let flat: Vec<Vec3> = track.iter().map(|p| p.with_y(0.0)).collect();
    let mut parts = Vec::new();
    let mut start = 0;
    for i in 0..=flat.len() {
        if i == flat.len() || flat[i].distance(flat[start]) > max_slide {
            let mean = flat[start..i].iter().sum::<Vec3>() / (i - start) as f32;
            parts.push((0.5 * (start + i - 1) as f32, mean));
            start = i;
        }
    }
    (0..flat.len())
        .map(|i| {
            let t = i as f32;
            match parts.iter().position(|p| p.0 >= t) {
                None => parts[parts.len() - 1].1,
                Some(0) => parts[0].1,
                Some(k) => {
                    let ((ta, a), (tb, b)) = (parts[k - 1], parts[k]);
                    a.lerp(b, (t - ta) / (tb - ta))
                }
            }
        })
        .collect()
}

/// Two-bone IK: turn hip and knee so that the ankle moves by `offset`, and keep the ankle's
/// world orientation (the foot moves without turning).
fn move_foot(
    skel: &Skeleton,
    local: &mut [Quat; JOINTS],
    root: Vec3,
    [hip, knee, ankle, _]: [usize; 4],
    offset: Vec3,
) {
    let pose = skel.fk(root, local);
    let (a, b, c) = (pose.positions[hip], pose.positions[knee], pose.positions[ankle]);
    let target = c + offset;
    let (lab, lcb) = (a.distance(b), b.distance(c));
    let lat = a.distance(target).clamp(1e-4, lab + lcb - 1e-4);
    let angle =
        |u: Vec3, v: Vec3| u.normalize_or_zero().dot(v.normalize_or_zero()).clamp(-1.0, 1.0).acos();
    let ac_ab_0 = angle(c - a, b - a);
    let ba_bc_0 = angle(a - b, c - b);
    let ac_at_0 = angle(c - a, target - a);
    let ac_ab_1 =
        ((lcb * lcb - lab * lab - lat * lat) / (-2.0 * lab * lat)).clamp(-1.0, 1.0).acos();
    let ba_bc_1 =
        ((lat * lat - lab * lab - lcb * lcb) / (-2.0 * lab * lcb)).clamp(-1.0, 1.0).acos();
    // The knee bends about the axis normal to the leg's plane; a straight leg has none, so it
    // bends about the hip's own left-right axis.
    let bend = (c - a).cross(b - a);
    let axis0 = if bend.length() > 1e-6 { bend.normalize() } else { pose.rotations[hip] * Vec3::X };
    let swing = (c - a).cross(target - a);
    let axis1 = if swing.length() > 1e-9 { swing.normalize() } else { Vec3::Y };
    let r0 = Quat::from_axis_angle(axis0, ac_ab_1 - ac_ab_0);
    let r1 = Quat::from_axis_angle(axis0, ba_bc_1 - ba_bc_0);
    let r2 = Quat::from_axis_angle(axis1, ac_at_0);
    let hip_world = (r2 * r0 * pose.rotations[hip]).normalize();
    let knee_world = (r2 * r1 * r0 * pose.rotations[knee]).normalize();
    let parent = pose.rotations[crate::body::joints::PARENTS[hip] as usize];
    local[hip] = (parent.inverse() * hip_world).normalize();
    local[knee] = (hip_world.inverse() * knee_world).normalize();
    local[ankle] = (knee_world.inverse() * pose.rotations[ankle]).normalize();
}

#[cfg(test)]
mod tests {
    use super::*;

    fn standing() -> Motion {
        let skel = Skeleton::get();
        let mut m = Motion::new(30.0);
        // Knees a little bent, the pelvis low enough that the toes touch the floor.
        let mut rot = [Quat::IDENTITY; JOINTS];
        for (hip, knee) in [(1, 4), (2, 5)] {
            rot[hip] = Quat::from_rotation_x(-0.2);
            rot[knee] = Quat::from_rotation_x(0.4);
        }
        let pose = skel.fk(Vec3::ZERO, &rot);
        let mesh = BodyMesh::get();
        let low = mesh.skin_vertex(skel, &pose, mesh.toe_tip(11)).y;
        for i in 0..20 {
            // The whole body drifts forward 0.7 cm per frame: a sliding stance.
            m.push(Vec3::new(0.0, -low, i as f32 * 0.007), rot);
        }
        m
    }

    #[test]
    fn a_sliding_planted_foot_is_pinned_and_the_leg_follows() {
        let m = standing();
        let skel = Skeleton::get();
        let mesh = BodyMesh::get();
        let toe = mesh.toe_tip(11);
        let before: Vec<Vec3> =
            (0..m.len()).map(|f| mesh.skin_vertex(skel, &m.pose(skel, f), toe)).collect();
        assert!(before[0].distance(before[19]) > 0.13);
        let locked = lock_feet(&m, 0.0, FootLock::default());
        let after: Vec<Vec3> =
            (0..m.len()).map(|f| mesh.skin_vertex(skel, &locked.pose(skel, f), toe)).collect();
        for p in &after {
            assert!(p.with_y(0.0).distance(after[0].with_y(0.0)) < 2e-3, "{p} vs {}", after[0]);
            assert!(p.y > -1e-3);
        }
        // The pelvis stays; the foot keeps its orientation.
        for f in 0..m.len() {
            assert_eq!(locked.root[f], m.root[f]);
            let (a, b) = (m.pose(skel, f).rotations[8], locked.pose(skel, f).rotations[8]);
            assert!(a.dot(b).abs() > 1.0 - 1e-5);
        }
    }

    #[test]
    fn a_contact_that_takes_in_held_frames_pins_the_foot_where_they_have_it() {
        let m = standing();
        let skel = Skeleton::get();
        let mesh = BodyMesh::get();
        let toe = mesh.toe_tip(11);
        let held: Vec<bool> = (0..m.len()).map(|f| f >= 15).collect();
        let track =
            |m: &Motion, f: usize| mesh.skin_vertex(skel, &m.pose(skel, f), toe).with_y(0.0);
        let locked = lock_feet_holding(&m, 0.0, FootLock::default(), &held);
        for f in 0..m.len() {
            // Before the hold, where its first frame has it; in the hold, where it is.
            let want = track(&m, f.max(15));
            assert!(
                track(&locked, f).distance(want) < 2e-3,
                "frame {f}: {} vs {want}",
                track(&locked, f)
            );
        }
    }

    #[test]
    fn a_foot_in_the_air_is_left_alone() {
        let mut m = standing();
        for r in &mut m.root {
            r.y += 0.2;
        }
        let locked = lock_feet(&m, 0.0, FootLock::default());
        for f in 0..m.len() {
            for j in 0..JOINTS {
                assert!(locked.rotations[f][j].dot(m.rotations[f][j]).abs() > 1.0 - 1e-6);
            }
        }
    }

    #[test]
    fn a_toe_that_skims_the_floor_at_swing_speed_is_not_pinned_but_lifted_clear_of_it() {
        // The same stance moving 10 cm a frame (3 m/s): a foot in swing, low over the floor.
        let mut m = standing();
        for (i, r) in m.root.iter_mut().enumerate() {
            r.z = i as f32 * 0.1;
        }
        let skel = Skeleton::get();
        let mesh = BodyMesh::get();
        let toe = |m: &Motion, f: usize| mesh.skin_vertex(skel, &m.pose(skel, f), mesh.toe_tip(11));
        let locked = lock_feet(&m, 0.0, FootLock::default());
        let lifted = super::super::swing::clearance(&super::super::swing::TOE_TIP, 3.0);
        assert!(lifted > 0.025, "real toes at 3 m/s are over 2.5 cm up");
        for f in 0..m.len() {
            let (was, is) = (toe(&m, f), toe(&locked, f));
            assert!(was.y < 0.005, "frame {f}: the toe skims the floor");
            assert!(
                is.y > lifted - 1e-3,
                "frame {f}: the toe is lifted to {lifted} m, not {}",
                is.y
            );
            assert!(
                is.with_y(0.0).distance(was.with_y(0.0)) < 0.01,
                "frame {f}: the toe is not held back"
            );
        }
        let no_lift = lock_feet(&m, 0.0, FootLock { swing_lift: false, ..FootLock::default() });
        for f in 0..m.len() {
            assert_eq!(
                no_lift.rotations[f], m.rotations[f],
                "frame {f}: without the lift, left as it is"
            );
        }
    }

    #[test]
    fn a_contact_that_slides_far_glides_without_a_jump_and_no_pin_is_far_from_the_foot() {
        // 2 cm a frame (0.6 m/s, under the contact speed) over 30 frames: 0.58 m.
        let mut m = standing();
        let (low, rot) = (m.root[0].y, m.rotations[0]);
        m = Motion::new(30.0);
        for i in 0..30 {
            m.push(Vec3::new(0.0, low, i as f32 * 0.02), rot);
        }
        let skel = Skeleton::get();
        let locked = lock_feet(&m, 0.0, FootLock::default());
        for f in 0..m.len() {
            let (a, b) = (m.pose(skel, f).positions[8], locked.pose(skel, f).positions[8]);
            assert!(
                a.distance(b) <= FootLock::default().max_slide + 1e-3,
                "frame {f}: the ankle moved {:.3} m",
                a.distance(b)
            );
            if f > 0 {
                let step = b.distance(locked.pose(skel, f - 1).positions[8]);
                assert!(step < 0.03, "frame {f}: the ankle jumps {:.3} m", step);
            }
        }
    }
}
