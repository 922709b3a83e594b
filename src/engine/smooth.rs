//! Temporal smoothing of generated motion: a zero-phase Gaussian over frames, on the root
//! translation and on every joint's rotation.
//!
//! WalkNet's frames each carry a small independent error, which shows as jitter: measured on
//! the shipped model, mean jerk is tens of times that of mocap. Walking itself is slow next to
//! that noise (steps at about 2 Hz), so a Gaussian of a frame or two removes most of the
//! noise and little of the motion; the contact pass afterwards restores crisp foot plants.
//! Rotations are averaged as quaternions turned into one hemisphere, then normalized, which is
//! accurate for the small spread within a few frames.

use crate::body::JOINTS;
use crate::motion::Motion;
use glam::{Quat, Vec3, Vec4};

/// The motion smoothed with a Gaussian of `sigma` frames (truncated at 3σ); `sigma` ≤ 0
/// returns it unchanged.
pub fn smooth(m: &Motion, sigma: f32) -> Motion {
    if sigma <= 0.0 || m.len() < 3 {
        return m.clone();
    }
    let reach = (3.0 * sigma).ceil() as isize;
    let kernel = gaussian(sigma, reach);
    let n = m.len() as isize;
    let mut out = m.clone();
    for i in 0..n {
        let (mut root, mut total) = (Vec3::ZERO, 0.0);
        let mut rot = [Vec4::ZERO; JOINTS];
        for (k, d) in (-reach..=reach).enumerate() {
            // Past either end, the motion is mirrored about the end frame: rotations evenly,
            // the root oddly (2·end − mirrored), so that a walk keeps its pace to its last
            // frame instead of being pulled back by the frames before it.
            let (f, root_f) = if i + d < 0 {
                (-(i + d), 2.0 * m.root[0] - m.root[(-(i + d)).min(n - 1) as usize])
            } else if i + d >= n {
                let mirrored = (2 * (n - 1) - (i + d)).max(0);
                (mirrored, 2.0 * m.root[n as usize - 1] - m.root[mirrored as usize])
            } else {
                (i + d, m.root[(i + d) as usize])
            };
            let f = f.clamp(0, n - 1);
            let w = kernel[k];
            root += root_f * w;
            total += w;
            for j in 0..JOINTS {
                let q = Vec4::from(m.rotations[f as usize][j]);
                let centre = Vec4::from(m.rotations[i as usize][j]);
                rot[j] += if q.dot(centre) < 0.0 { -q } else { q } * w;
            }
        }
        out.root[i as usize] = root / total;
        for j in 0..JOINTS {
            out.rotations[i as usize][j] = Quat::from_vec4(rot[j]).normalize();
        }
    }
    out
}

/// The weights of a Gaussian of σ `sigma` at offsets −`reach`..=`reach` (not normalized).
pub fn gaussian(sigma: f32, reach: isize) -> Vec<f32> {
    (-reach..=reach).map(|d| (-(d * d) as f32 / (2.0 * sigma * sigma)).exp()).collect()
}

/// A series smoothed with a Gaussian of σ `sigma` samples (truncated at 3σ), the ends held.
pub fn smooth_series(x: &[f32], sigma: f32) -> Vec<f32> {
    let r = (3.0 * sigma).ceil() as isize;
    let w = gaussian(sigma, r);
    (0..x.len() as isize)
        .map(|i| {
            let (mut s, mut ws) = (0.0, 0.0);
            for (d, wd) in (-r..=r).zip(&w) {
                let j = (i + d).clamp(0, x.len() as isize - 1) as usize;
                s += x[j] * wd;
                ws += wd;
            }
            s / ws
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_smoothed_series_keeps_a_constant_and_rounds_a_step() {
        assert!(smooth_series(&[0.3; 9], 2.0).iter().all(|v| (v - 0.3).abs() < 1e-6));
        let s = smooth_series(&[0.0, 0.0, 0.0, 0.0, 1.0, 1.0, 1.0, 1.0], 1.0);
        assert!(s.windows(2).all(|w| w[1] >= w[0]) && s[0] < 0.01 && s[7] > 0.99);
    }

    #[test]
    fn smoothing_keeps_a_steady_motion_and_damps_noise() {
        let mut m = Motion::new(30.0);
        for i in 0..60 {
            let noise = if i % 2 == 0 { 0.02 } else { -0.02 };
            let mut rot = [Quat::IDENTITY; JOINTS];
            rot[4] = Quat::from_rotation_x(0.3 + noise);
            m.push(Vec3::new(0.0, 0.9, i as f32 * 0.04 + noise), rot);
        }
        let s = smooth(&m, 1.5);
        for i in 10..50 {
            // A straight walk at constant speed stays where it was, the alternating noise goes.
            assert!((s.root[i].z - i as f32 * 0.04).abs() < 2e-3, "frame {i}: {}", s.root[i].z);
            assert!((s.rotations[i][4].angle_between(Quat::from_rotation_x(0.3))) < 2e-3);
        }
        assert_eq!(smooth(&m, 0.0).root, m.root);
        // The ends keep their place (within the noise), not pulled towards the middle.
        assert!((s.root[59].z - 59.0 * 0.04).abs() <= 0.021, "{}", s.root[59].z);
        assert!(s.root[0].z.abs() <= 0.021, "{}", s.root[0].z);
    }
}
