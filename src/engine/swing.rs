//! Swinging feet lifted clear of the floor. Real feet that move leave the floor at once: over
//! 10 cm a frame only 3 % of the 175 retargeted Bandai walking clips' frames have the toe tip
//! within 2.5 cm of the floor, against 53 % of WalkNet's, whose swinging toes skim the floor
//! and pass up to 3 cm through it (`lab/src/bin/probe_toe_clearance.rs`). The skimming is most of
//! WalkNet's foot skate: on the 200 m loops 0.90 of its 0.97 cm/frame comes from toes faster
//! than a contact (`walk_metrics PROFILE=1`). Outside its contacts, the contact pass lifts a
//! foot to the height real feet have at its speed, by the toe tip and by the toe joint.

use glam::Vec3;

/// The least height (metres) over the floor of a moving toe tip, by its horizontal speed
/// (m/s), linear between the points: the 10th percentile of the toe tip's height at that
/// speed over the Bandai walking clips (the floor at each clip's 5th-percentile toe height;
/// `lab/src/bin/probe_toe_clearance.rs`).
pub const TOE_TIP: [(f32, f32); 6] =
    [(0.45, 0.0), (0.75, 0.010), (1.05, 0.016), (1.5, 0.024), (2.4, 0.024), (3.6, 0.030)];

/// The same for the toe joint, over its height with the foot planted (`JOINT=1` in the same
/// probe): real feet swing with the toes pointing down less than WalkNet's, so a toe tip at
/// its clearance can leave the joint low.
pub const TOE_JOINT: [(f32, f32); 7] = [
    (0.3, 0.0),
    (0.45, 0.005),
    (0.75, 0.015),
    (1.05, 0.024),
    (1.5, 0.034),
    (2.4, 0.022),
    (3.6, 0.024),
];

/// The least height of a point moving at `speed` (m/s) by `curve` (flat past its ends).
pub fn clearance(curve: &[(f32, f32)], speed: f32) -> f32 {
    if speed <= curve[0].0 {
        return curve[0].1;
    }
    for w in curve.windows(2) {
        if speed <= w[1].0 {
            return w[0].1 + (w[1].1 - w[0].1) * (speed - w[0].0) / (w[1].0 - w[0].0);
        }
    }
    curve[curve.len() - 1].1
}

/// Horizontal speed (m/s) of a track, by central differences (one-sided at the ends).
pub fn speed_of(track: &[Vec3], fps: f32) -> Vec<f32> {
    let n = track.len();
    (0..n)
        .map(|i| {
            let (a, b) = (i.saturating_sub(1), (i + 1).min(n - 1));
            if b == a {
                0.0
            } else {
                track[b].with_y(0.0).distance(track[a].with_y(0.0)) * fps / (b - a) as f32
            }
        })
        .collect()
}

/// A point of the foot, the floor it is measured from, and the height it keeps by its speed.
pub struct Point<'a> {
    pub track: &'a [Vec3],
    pub floor: f32,
    pub clearance: &'a [(f32, f32)],
}

/// Per frame, how far up the foot goes: outside the frames that stay (its contacts, and the
/// holds), what the point that is lowest against its clearance needs, with the foot already
/// moved up by `raised`. The lift is rounded over neighbouring frames (a Gaussian of one
/// frame, never below what a frame needs) so that a speed changing from frame to frame does
/// not make the foot jump.
pub fn lift(points: &[Point], fps: f32, stays: &[bool], raised: &[f32]) -> Vec<f32> {
    let n = stays.len();
    let mut need = vec![0.0f32; n];
    for p in points {
        let speed = speed_of(p.track, fps);
        for i in (0..n).filter(|&i| !stays[i]) {
            need[i] = need[i]
                .max(p.floor + clearance(p.clearance, speed[i]) - (p.track[i].y + raised[i]));
        }
    }
    let kernel = super::smooth::gaussian(1.0, 1);
    (0..n)
        .map(|i| {
            if stays[i] {
                return 0.0;
            }
            let (mut s, mut w) = (0.0, 0.0);
            for (d, k) in kernel.iter().enumerate() {
                if let Some(j) = (i + d).checked_sub(1).filter(|&j| j < n) {
                    s += k * need[j];
                    w += k;
                }
            }
            (s / w).max(need[i])
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_toe_tip_clearance_rises_with_speed_from_nothing_at_a_contacts_pace() {
        assert_eq!(clearance(&TOE_TIP, 0.0), 0.0);
        assert_eq!(clearance(&TOE_TIP, 0.45), 0.0);
        let mut last = 0.0;
        for i in 0..50 {
            let h = clearance(&TOE_TIP, i as f32 * 0.1);
            assert!(h >= last && h <= 0.03, "{h} at {} m/s", i as f32 * 0.1);
            last = h;
        }
    }

    #[test]
    fn a_point_over_its_clearance_or_planted_is_not_lifted_and_one_under_it_is_lifted_to_it() {
        // Moving 3 m/s (10 cm a frame), 1 cm over the floor, except frames 3–5 at 10 cm.
        let track: Vec<Vec3> = (0..10)
            .map(|i| Vec3::new(0.0, if (3..6).contains(&i) { 0.1 } else { 0.01 }, 0.1 * i as f32))
            .collect();
        let planted: Vec<bool> = (0..10).map(|i| i == 9).collect();
        let up = lift(
            &[Point { track: &track, floor: 0.0, clearance: &TOE_TIP }],
            30.0,
            &planted,
            &[0.0; 10],
        );
        let want = clearance(&TOE_TIP, 3.0) - 0.01;
        for i in [0, 1, 7, 8] {
            assert!(up[i] >= want - 1e-6, "frame {i}: lifted {} of {want}", up[i]);
        }
        assert_eq!(up[4], 0.0, "a point well up stays");
        assert_eq!(up[9], 0.0, "a planted frame stays");
        assert!(up[3] > 0.0 && up[3] < want, "the lift is rounded into its neighbours");
    }
}
