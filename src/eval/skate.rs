//! Foot skate (paper §4.3): over frames where the foot point is at most H = 2.5 cm above the
//! floor, its horizontal speed weighted by `2 − 2^(h/H)`; reported as the mean over frames, in
//! cm/frame. The paper measures a vertex on the right toe of the body mesh; on a joint (which
//! sits centimetres above the floor even when planted) the floor is taken as the joint's own
//! 5th-percentile height over the clip, so a planted joint counts as on the floor.

use glam::Vec3;

pub const H_CM: f32 = 2.5;

/// Skate of a point track (metres), with the floor at `floor` (metres).
pub fn foot_skate(track: &[Vec3], floor: f32) -> f32 {
    if track.len() < 2 {
        return 0.0;
    }
    track.windows(2).map(|w| step_skate(w[0], w[1], floor)).sum::<f32>() / (track.len() - 1) as f32
}

/// One frame's term of the skate (cm): the point's horizontal move from `from` to `to`,
/// weighted by `2 − 2^(h/H)` where it ends at most H over `floor`, else nothing.
pub fn step_skate(from: Vec3, to: Vec3, floor: f32) -> f32 {
    let h = (to.y - floor) * 100.0;
    if h > H_CM {
        return 0.0;
    }
    (to - from).with_y(0.0).length() * 100.0 * (2.0 - 2f32.powf(h.max(0.0) / H_CM))
}

/// Skate of a joint track, with the floor at the joint's 5th-percentile height.
pub fn joint_skate(track: &[Vec3]) -> f32 {
    if track.is_empty() {
        return 0.0;
    }
    let mut h: Vec<f32> = track.iter().map(|p| p.y).collect();
    h.sort_by(f32::total_cmp);
    let floor = h[(h.len() - 1) / 20];
    foot_skate(track, floor)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_planted_foot_does_not_skate_and_a_sliding_one_does() {
        let planted: Vec<Vec3> = (0..30).map(|_| Vec3::new(0.0, 0.0, 0.0)).collect();
        assert_eq!(foot_skate(&planted, 0.0), 0.0);
        // Sliding 1 cm per frame on the floor: weight 2 − 1 = 1 → 1 cm/frame.
        let sliding: Vec<Vec3> = (0..31).map(|i| Vec3::new(i as f32 * 0.01, 0.0, 0.0)).collect();
        assert!((foot_skate(&sliding, 0.0) - 1.0).abs() < 1e-4);
        // The same slide 3 cm up (a swing) does not count.
        let swing: Vec<Vec3> = sliding.iter().map(|p| *p + Vec3::Y * 0.03).collect();
        assert_eq!(foot_skate(&swing, 0.0), 0.0);
    }
}
