//! Joining infilled frames to the frames on either side of them.
//!
//! TransNet predicts the infilled frames from the seed and the target, but its first frame
//! does not start exactly where the seed's motion carries on, nor does its last frame lead
//! exactly into the target: a few centimetres and degrees of error at each end, which show
//! as a jump at the join (and, smoothed, as a wobble at the start of a hold). This pass
//! measures both errors against a constant-velocity extrapolation — of the seed forwards
//! to the first infilled frame, of the infilled frames forwards to the target — and fades
//! each correction out over `FADE_FRAMES` with a raised cosine, so that the network's motion
//! is kept in the middle and both joins are continuous in position and velocity.

use crate::body::JOINTS;
use crate::motion::Motion;
use glam::{Quat, Vec3};

/// A pose one frame on from `b` at the mean velocity of the `k` frames from `a` to `b`.
fn extrapolate(
    a: (Vec3, &[Quat; JOINTS]),
    b: (Vec3, &[Quat; JOINTS]),
    k: usize,
) -> (Vec3, [Quat; JOINTS]) {
    let k = k.max(1) as f32;
    let root = b.0 + (b.0 - a.0) / k;
    let rot = std::array::from_fn(|j| {
        let mut step = (a.1[j].inverse() * b.1[j]).normalize();
        if step.w < 0.0 {
            step = -step;
        }
        (b.1[j] * Quat::IDENTITY.slerp(step, 1.0 / k)).normalize()
    });
    (root, rot)
}

/// The correction that turns `from` into `to`: a root offset and, per joint, the local
/// rotation that multiplies `from`'s on the right.
fn difference(
    from: (Vec3, &[Quat; JOINTS]),
    to: (Vec3, &[Quat; JOINTS]),
) -> (Vec3, [Quat; JOINTS]) {
    let rot = std::array::from_fn(|j| {
        let q = (from.1[j].inverse() * to.1[j]).normalize();
        // The short way round.
        if q.w < 0.0 { -q } else { q }
    });
    (to.0 - from.0, rot)
}

fn apply(frame: (&mut Vec3, &mut [Quat; JOINTS]), by: &(Vec3, [Quat; JOINTS]), weight: f32) {
    *frame.0 += by.0 * weight;
    for j in 0..JOINTS {
        frame.1[j] = (frame.1[j] * Quat::IDENTITY.slerp(by.1[j], weight)).normalize();
    }
}

/// Frames over which each correction fades out. Measured on the transitions cache's held-out
/// windows with the shipped weights (`lab/src/bin/probe_transnet.rs`), in mean joint error against
/// the truth: 8.99 cm fading across all 59 frames, 7.85 over 30, 7.54 over 15, 7.63 over 8;
/// the network's frames unjoined, 8.04. Over 15 frames the joins stay as smooth (largest jump
/// at a join 0.49–1.05× the neighbouring phases' fastest joint, against 0.49–1.07 over 59).
const FADE_FRAMES: usize = 15;

/// Frames over which the infilled frames' velocity into the target is measured.
const VELOCITY_FRAMES: usize = 5;

/// Joins `infilled` (the frames between `before`'s last frame and `target`) to both: the last
/// two frames of `before` fix where the first infilled frame should be, and the last few
/// infilled frames where the target should be; both errors are faded out from their ends.
/// Fewer than two infilled frames, or fewer than two frames before, leave them unchanged.
pub fn join(before: &Motion, infilled: &mut Motion, target: (Vec3, &[Quat; JOINTS])) {
    let (n, b) = (infilled.len(), before.len());
    if n < 2 || b < 2 {
        return;
    }
    // Velocities are measured over several frames on both sides: the network's frames carry
    // frame-to-frame noise.
    let start = carry_on(before, (infilled.root[0], &infilled.rotations[0]));
    let k = VELOCITY_FRAMES.min(n - 1);
    let expected_target = extrapolate(
        (infilled.root[n - 1 - k], &infilled.rotations[n - 1 - k]),
        (infilled.root[n - 1], &infilled.rotations[n - 1]),
        k,
    );
    let end = difference((expected_target.0, &expected_target.1), target);
    let frames = FADE_FRAMES.clamp(1, n);
    for i in 0..n {
        // 1 at the first infilled frame, 0 `frames` on; the end's weight mirrors it.
        let (w_start, w_end) = (fade(i, frames), fade(n - 1 - i, frames));
        let (root, rot) = (&mut infilled.root[i], &mut infilled.rotations[i]);
        apply((root, rot), &start, w_start);
        apply((root, rot), &end, w_end);
    }
}

/// The correction that turns `first` into the frame that carries on `before` (two frames or
/// more) at its velocity over its last few frames. Its last step alone is not its velocity
/// where `before` is the network's walking, whose frames are noisy by centimetres: a walk's
/// last step carried on put a 48 cm jump of the right foot into the join of a walk and a
/// `touch` (`scripts/long_chain.choreo`, line 18), 2.3× the fastest joint around it.
fn carry_on(before: &Motion, first: (Vec3, &[Quat; JOINTS])) -> (Vec3, [Quat; JOINTS]) {
    let b = before.len();
    let k = VELOCITY_FRAMES.min(b - 1);
    let expected = extrapolate(
        (before.root[b - 1 - k], &before.rotations[b - 1 - k]),
        (before.root[b - 1], &before.rotations[b - 1]),
        k,
    );
    difference(first, (expected.0, &expected.1))
}

/// The start of [`join`] for frames that come one at a time: the correction that carries
/// `before`'s motion on into the first new frame, faded out over the next `FADE_FRAMES`.
pub struct Carry {
    by: (Vec3, [Quat; JOINTS]),
    frame: usize,
}

impl Carry {
    /// For a new stretch of frames starting with `first` after `before` (two frames or more).
    pub fn new(before: &Motion, first: (Vec3, &[Quat; JOINTS])) -> Option<Carry> {
        (before.len() >= 2).then(|| Carry { by: carry_on(before, first), frame: 0 })
    }

    /// Corrects the next new frame; false once the correction has faded out.
    pub fn correct(&mut self, root: &mut Vec3, rotations: &mut [Quat; JOINTS]) -> bool {
        if self.frame >= FADE_FRAMES {
            return false;
        }
        apply((root, rotations), &self.by, fade(self.frame, FADE_FRAMES));
        self.frame += 1;
        true
    }
}

/// A raised cosine: 1 at frame 0, 0 from frame `frames - 1` on.
fn fade(frame: usize, frames: usize) -> f32 {
    let t = (frame as f32 / (frames.max(2) - 1) as f32).min(1.0);
    0.5 * (1.0 + (std::f32::consts::PI * t).cos())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn still(root: Vec3, angle: f32) -> (Vec3, [Quat; JOINTS]) {
        (root, [Quat::from_rotation_y(angle); JOINTS])
    }

    fn motion(frames: &[(Vec3, [Quat; JOINTS])]) -> Motion {
        let mut m = Motion::new(30.0);
        for (r, q) in frames {
            m.push(*r, *q);
        }
        m
    }

    #[test]
    fn a_gap_at_either_end_is_closed_at_constant_velocity() {
        // Before: moving +0.1 m/frame along X, ending at x = 0. The infilled frames jump 0.5 m
        // ahead and halt 0.3 m short of a target at x = 2.
        let before =
            motion(&[still(Vec3::new(-0.1, 1.0, 0.0), 0.0), still(Vec3::new(0.0, 1.0, 0.0), 0.0)]);
        let mut infilled = motion(
            &(0..10)
                .map(|i| still(Vec3::new(0.6 + 0.1 * i as f32, 1.0, 0.0), 0.0))
                .collect::<Vec<_>>(),
        );
        let target = still(Vec3::new(2.0, 1.0, 0.0), 0.0);
        join(&before, &mut infilled, (target.0, &target.1));
        assert!(
            (infilled.root[0].x - 0.1).abs() < 1e-5,
            "first frame carries on from the seed: {}",
            infilled.root[0].x
        );
        let last = infilled.root[9].x;
        assert!(
            (2.0 - last - (last - infilled.root[8].x)).abs() < 0.05,
            "the last step leads into the target: {last}"
        );
        // In between, it only moves forwards.
        assert!(infilled.root.windows(2).all(|w| w[1].x > w[0].x));
    }

    #[test]
    fn a_carry_closes_the_gap_to_new_frames_and_fades_out() {
        let before =
            motion(&[still(Vec3::new(-0.1, 1.0, 0.0), 0.0), still(Vec3::new(0.0, 1.0, 0.0), 0.0)]);
        // New frames start 0.5 m ahead, turned 0.4 rad, and walk on at 0.1 m/frame.
        let mut c =
            Carry::new(&before, (Vec3::new(0.6, 1.0, 0.0), &still(Vec3::ZERO, 0.4).1)).unwrap();
        let mut xs = Vec::new();
        for i in 0..20 {
            let (mut root, mut rot) = still(Vec3::new(0.6 + 0.1 * i as f32, 1.0, 0.0), 0.4);
            let corrected = c.correct(&mut root, &mut rot);
            assert_eq!(corrected, i < FADE_FRAMES);
            if i == 0 {
                assert!(
                    (root.x - 0.1).abs() < 1e-5 && rot[3].angle_between(Quat::IDENTITY) < 1e-4,
                    "the first frame carries on"
                );
            }
            xs.push(root.x);
        }
        assert!(xs.windows(2).all(|w| w[1] > w[0]), "only forwards: {xs:?}");
        assert!((xs[19] - 2.5).abs() < 1e-5, "the new frames themselves after the fade");
    }

    #[test]
    fn rotations_are_corrected_the_short_way() {
        let before = motion(&[still(Vec3::ZERO, 0.0), still(Vec3::ZERO, 0.0)]);
        let mut infilled = motion(&(0..5).map(|_| still(Vec3::ZERO, 0.3)).collect::<Vec<_>>());
        let target = still(Vec3::ZERO, 0.3);
        join(&before, &mut infilled, (target.0, &target.1));
        let first = infilled.rotations[0][4];
        assert!(first.angle_between(Quat::IDENTITY) < 1e-4, "first frame continues the still seed");
        assert!(infilled.rotations[4][4].angle_between(Quat::from_rotation_y(0.3)) < 0.05);
    }
}
