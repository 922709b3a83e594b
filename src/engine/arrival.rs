//! The end of a walk, bent onto its goal. WalkNet walks through goals well but has never
//! learned to arrive at one (its goals are always ahead of it): a walk ends on the frame
//! nearest its last goal, a few centimetres off it (within 0.139 m in 767 of 768 walks of
//! `walk_metrics`, 0.161 m in one whose last goal comes right after a corner). The remaining offset is spread over the
//! walk's last metres of travel, as motion warping does: the whole body is moved across the
//! floor by an amount that grows smoothly from nothing to the offset, in step with the
//! distance walked, so it is added where the body moves anyway and never to a body standing
//! still. The contact pass, which runs later, keeps the feet planted under it.

use crate::motion::Motion;
use glam::Vec3;

/// `m` with its last frame's pelvis moved onto `goal` (horizontally), the move spread over the
/// last `over` metres walked (all of them, on a shorter walk). Returns how far the end moved.
pub fn arrive(m: &mut Motion, goal: Vec3, over: f32) -> f32 {
    let n = m.len();
    if n < 2 || over <= 0.0 {
        return 0.0;
    }
    let offset = (goal - m.root[n - 1]).with_y(0.0);
    // Distance still to walk from each frame to the last.
    let mut to_go = vec![0.0f32; n];
    for f in (0..n - 1).rev() {
        to_go[f] = to_go[f + 1] + m.root[f + 1].with_y(0.0).distance(m.root[f].with_y(0.0));
    }
    let span = over.min(to_go[0]);
    if span <= 1e-6 {
        return 0.0;
    }
    for f in 0..n {
        let t = (1.0 - to_go[f] / span).clamp(0.0, 1.0);
        m.root[f] += offset * (t * t * (3.0 - 2.0 * t));
    }
    offset.length()
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::Quat;

    fn straight(frames: usize, step: f32) -> Motion {
        let mut m = Motion::new(30.0);
        for i in 0..frames {
            m.push(Vec3::new(0.0, 0.9, i as f32 * step), [Quat::IDENTITY; crate::body::JOINTS]);
        }
        m
    }

    #[test]
    fn the_last_frame_lands_on_the_goal_and_the_frames_before_the_last_metres_stay() {
        // 3 m at 4.5 cm a frame, ending 12 cm to the left of the goal and 3 cm short of it.
        let mut m = straight(68, 0.045);
        let end = m.root[67];
        let goal = end + Vec3::new(0.12, 0.4, 0.03);
        let before = m.clone();
        let moved = arrive(&mut m, goal, 1.0);
        assert!((moved - Vec3::new(0.12, 0.0, 0.03).length()).abs() < 1e-5);
        assert!(m.root[67].with_y(0.0).distance(goal.with_y(0.0)) < 1e-5);
        assert_eq!(m.root[67].y, end.y, "only across the floor");
        for f in 0..68 {
            if end.z - before.root[f].z >= 1.0 {
                assert_eq!(
                    m.root[f], before.root[f],
                    "frame {f} is more than a metre from the end"
                );
            }
        }
        // Spread, not jumped: no frame moves more than a centimetre further than the one before.
        for f in 1..68 {
            let extra = (m.root[f] - before.root[f]).distance(m.root[f - 1] - before.root[f - 1]);
            assert!(extra < 0.01, "frame {f}: {extra}");
        }
    }

    #[test]
    fn a_body_standing_still_is_not_moved() {
        let mut m = straight(20, 0.0);
        let before = m.clone();
        assert_eq!(arrive(&mut m, Vec3::new(0.1, 0.0, 0.0), 1.0), 0.0);
        assert_eq!(m.root, before.root);
    }

    #[test]
    fn a_walk_shorter_than_the_span_starts_where_it_was() {
        let mut m = straight(10, 0.045);
        let first = m.root[0];
        let goal = m.root[9] + Vec3::new(0.1, 0.0, 0.0);
        arrive(&mut m, goal, 1.0);
        assert_eq!(m.root[0], first);
        assert!(m.root[9].x > 0.0999);
    }
}
