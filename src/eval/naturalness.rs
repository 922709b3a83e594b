//! How much a motion moves like a person, frame to frame, in figures that real mocap gives as
//! well (measured on it by the same code, so the two can stand side by side):
//!
//! - **pelvis surge**: while walking, how much the pelvis's horizontal speed swings around its
//!   one-second mean. Real walking swings by about a fifth of its speed (60 retargeted Bandai
//!   walking clips: 0.12–0.32, median 0.20, [`mocap`]); a body that lurches within each step swings by
//!   more, one that glides at a constant speed by less.
//! - **fastest joint per frame**: the speed (m/s) of the frame's fastest joint. Real walking's
//!   feet reach 4–6 m/s in swing; a foot that pops from one place to another goes much faster.
//! - **jerk**: the third difference of joint positions (m/s³), mean and 95th percentile.

use crate::body::{JOINTS, Skeleton};
use crate::motion::Motion;
use serde::Serialize;

/// The pace (m/s, over a second) above which a frame counts as walking for the pelvis surge.
pub const WALKING_PACE: f32 = 0.8;
/// A joint faster than this (m/s) pops: real walking stays under it (the fastest joint of 60
/// Bandai walking clips is 6.07 m/s, [`mocap`]).
pub const POP_SPEED: f32 = 7.0;

#[derive(Clone, Debug, Default, Serialize, PartialEq)]
pub struct Naturalness {
    /// Pelvis surge over the walking frames; `None` with no frame walking.
    pub pelvis_surge: Option<f32>,
    /// Frames that count as walking for the surge.
    pub walking_frames: usize,
    /// The fastest joint of any frame (m/s), and the 99th percentile of the frames' fastest.
    pub fastest_joint: f32,
    pub fastest_joint_p99: f32,
    /// Frames whose fastest joint exceeds [`POP_SPEED`].
    pub frames_over_pop_speed: usize,
    /// Jerk of the joints (m/s³): mean and 95th percentile over joints and frames.
    pub jerk_mean: f32,
    pub jerk_p95: f32,
}

/// The `q`-quantile (0–1) of `v`, sorted in place; 0 for no values.
fn quantile(v: &mut [f32], q: f32) -> f32 {
    if v.is_empty() {
        return 0.0;
    }
    v.sort_by(f32::total_cmp);
    v[((v.len() - 1) as f32 * q).round() as usize]
}

/// Pelvis surge of a track of pelvis positions at `fps`, and the number of walking frames:
/// the root mean square of (speed − its one-second centred moving mean) / that mean, over the
/// frames where the mean exceeds [`WALKING_PACE`].
pub fn pelvis_surge(root: &[glam::Vec3], fps: f32) -> (Option<f32>, usize) {
    if root.len() < 3 {
        return (None, 0);
    }
    let speed: Vec<f32> =
        root.windows(2).map(|w| w[0].with_y(0.0).distance(w[1].with_y(0.0)) * fps).collect();
    let half = (fps / 2.0).round() as usize;
    let (mut sum, mut n) = (0.0f64, 0usize);
    for i in half..speed.len().saturating_sub(half) {
        let window = &speed[i - half..=i + half];
        let mean = window.iter().sum::<f32>() / window.len() as f32;
        if mean > WALKING_PACE {
            sum += (((speed[i] - mean) / mean) as f64).powi(2);
            n += 1;
        }
    }
    ((n > 0).then(|| (sum / n as f64).sqrt() as f32), n)
}

/// Per frame from the second on, the speed (m/s) of its fastest joint since the frame before;
/// `positions` are joint positions per frame.
pub fn fastest_joint_per_frame(positions: &[[glam::Vec3; JOINTS]], fps: f32) -> Vec<f32> {
    positions
        .windows(2)
        .map(|w| (0..JOINTS).map(|j| w[0][j].distance(w[1][j]) * fps).fold(0.0, f32::max))
        .collect()
}

/// The naturalness figures of `m` (joint positions by our skeleton's forward kinematics).
pub fn naturalness(m: &Motion) -> Naturalness {
    of_positions(&m.positions(Skeleton::get()), &m.root, m.fps)
}

/// The naturalness figures from joint positions per frame (the pelvis track `root`), for callers
/// that have them already.
pub fn of_positions(
    positions: &[[glam::Vec3; JOINTS]],
    root: &[glam::Vec3],
    fps: f32,
) -> Naturalness {
    let (pelvis_surge, walking_frames) = pelvis_surge(root, fps);
    let mut fastest = fastest_joint_per_frame(positions, fps);
    let frames_over_pop_speed = fastest.iter().filter(|&&v| v > POP_SPEED).count();
    let fastest_joint = fastest.iter().copied().fold(0.0, f32::max);
    let fastest_joint_p99 = quantile(&mut fastest, 0.99);
    let mut jerk: Vec<f32> = positions
        .windows(4)
        .flat_map(|w| {
            (0..JOINTS).map(move |j| {
                (w[3][j] - 3.0 * w[2][j] + 3.0 * w[1][j] - w[0][j]).length() * fps * fps * fps
            })
        })
        .collect();
    let jerk_mean = if jerk.is_empty() {
        0.0
    } else {
        (jerk.iter().map(|&x| x as f64).sum::<f64>() / jerk.len() as f64) as f32
    };
    let jerk_p95 = quantile(&mut jerk, 0.95);
    Naturalness {
        pelvis_surge,
        walking_frames,
        fastest_joint,
        fastest_joint_p99,
        frames_over_pop_speed,
        jerk_mean,
        jerk_p95,
    }
}

/// The same figures on real walking, as `lab/src/bin/mocap_naturalness.rs` measures them on 60
/// retargeted Bandai walking clips (every 12th `*_walk*` file; smallest, median, largest over
/// the clips): what `table` prints beside each figure.
pub mod mocap {
    /// Pelvis surge.
    pub const SURGE: [f32; 3] = [0.12, 0.20, 0.32];
    /// The fastest joint of a clip (m/s).
    pub const FASTEST: [f32; 3] = [2.37, 4.09, 6.07];
    /// A clip's 99th percentile of the per-frame fastest joint (m/s).
    pub const FASTEST_P99: [f32; 3] = [2.28, 4.07, 5.92];
    /// Frames with a joint over 7 m/s, in all 60 clips.
    pub const FRAMES_OVER_POP_SPEED: usize = 0;
    /// Mean jerk of a clip (m/s³).
    pub const JERK: [f32; 3] = [41.0, 110.0, 292.0];
}

impl Naturalness {
    /// The figures as lines of `choreo eval`'s table, each beside real walking's.
    pub fn table(&self) -> String {
        let range = |r: [f32; 3], digits: usize| {
            format!("{:.*}–{:.*}, median {:.*}", digits, r[0], digits, r[2], digits, r[1])
        };
        format!(
            "pelvis surge            {} over {} walking frames (real walking {})\nfastest joint           {:.2} m/s, p99 {:.2}, {} frames over {POP_SPEED} m/s (real walking: largest {}; p99 {}; {} frames over in 60 clips)\njerk                    mean {:.0}, p95 {:.0} m/s³ (real walking: mean {})\n",
            self.pelvis_surge.map_or("—".to_string(), |s| format!("{s:.2}")),
            self.walking_frames,
            range(mocap::SURGE, 2),
            self.fastest_joint,
            self.fastest_joint_p99,
            self.frames_over_pop_speed,
            range(mocap::FASTEST, 1),
            range(mocap::FASTEST_P99, 1),
            mocap::FRAMES_OVER_POP_SPEED,
            self.jerk_mean,
            self.jerk_p95,
            range(mocap::JERK, 0),
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::Vec3;

    /// A pelvis track at `fps` whose horizontal speed is `speed(t)` m/s along +X.
    fn track(frames: usize, fps: f32, speed: impl Fn(f32) -> f32) -> Vec<Vec3> {
        let mut x = 0.0;
        (0..frames)
            .map(|f| {
                x += speed(f as f32 / fps) / fps;
                Vec3::new(x, 0.9, 0.0)
            })
            .collect()
    }

    #[test]
    fn a_glide_has_no_surge_and_a_standstill_is_not_walking() {
        let (s, n) = pelvis_surge(&track(120, 30.0, |_| 1.3), 30.0);
        assert!(s.unwrap() < 1e-4 && n > 0, "{s:?}");
        assert_eq!(pelvis_surge(&track(120, 30.0, |_| 0.0), 30.0), (None, 0));
    }

    #[test]
    fn a_speed_that_swings_by_a_fifth_within_each_step_surges_by_its_root_mean_square() {
        // Two steps a second (1.0 Hz gait cycle, 2 Hz in the pelvis speed), ±0.26 m/s at 1.3.
        let (s, _) = pelvis_surge(
            &track(300, 30.0, |t| 1.3 + 0.26 * (std::f32::consts::TAU * 2.0 * t).sin()),
            30.0,
        );
        let expected = 0.26 / 1.3 / 2f32.sqrt();
        assert!((s.unwrap() - expected).abs() < 0.01, "{s:?} against {expected}");
    }

    #[test]
    fn a_joint_that_jumps_is_the_fastest_and_pops() {
        let mut m = crate::engine::walk::seed_walk();
        let f = m.len() / 2;
        m.root[f] += Vec3::new(0.5, 0.0, 0.0);
        let n = naturalness(&m);
        assert!(n.fastest_joint > 0.5 * 30.0 * 0.9, "{n:?}");
        assert_eq!(n.frames_over_pop_speed, 2, "into the jump and out of it: {n:?}");
    }

    #[test]
    fn real_walking_measures_as_real_walking() {
        let clip = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("tests/fixtures/held_out/bandai/dataset-2_walk_normal_019.bvh.gz");
        let m = crate::data::load_motion(&clip, false).unwrap().motion;
        let n = naturalness(&m);
        let s = n.pelvis_surge.unwrap();
        assert!((mocap::SURGE[0]..=mocap::SURGE[2]).contains(&s), "{n:?}");
        assert_eq!(n.frames_over_pop_speed, 0, "{n:?}");
        assert!(n.fastest_joint <= mocap::FASTEST[2], "{n:?}");
    }
}
