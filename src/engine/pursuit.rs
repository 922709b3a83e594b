//! Where WalkNet is aimed: a point a fixed distance ahead of the body along its goals (pure
//! pursuit), not the next goal itself.
//!
//! The distance to the goal is WalkNet's pace command. In training the goal is 10–60 frames
//! ahead of the window at the clip's own pace, so a goal 0.5–1 m away (the next of goals 1 m
//! apart, switched at 0.5 m) is as likely a slow walk's as a brisk one's; a walk that slowed
//! down once read it as slow and stayed slow (16.7 m took 28 s, 0.2 m/s for 15 s of it). A
//! goal kept `lookahead` ahead is a brisk walk's goal only: at 1.5 m, 10–60 frames ahead
//! means 0.75–4.5 m/s.

use crate::nav::Goal;
use glam::Vec3;

/// The point `lookahead` metres along the polyline `from → goals[next] → goals[next + 1] → …`
/// past the body's projection on its first segment, with the goals' tangents interpolated,
/// and no further than `end_extension` past the last goal (along its tangent).
pub fn aim(
    body: Vec3,
    from: Vec3,
    goals: &[Goal],
    next: usize,
    lookahead: f32,
    end_extension: f32,
) -> Goal {
    let [g] = aims(body, from, goals, next, [lookahead], end_extension);
    g
}

/// [`aim`] at several lookaheads (ascending) in one walk along the polyline: the steering
/// point and the goal both run once per generated frame.
pub fn aims<const N: usize>(
    body: Vec3,
    from: Vec3,
    goals: &[Goal],
    next: usize,
    lookaheads: [f32; N],
    end_extension: f32,
) -> [Goal; N] {
    let last = goals.len() - 1;
    let flat = |v: Vec3| v.with_y(0.0);
    let end = &goals[last];
    // The polyline's vertices and tangents, the extension past the last goal included, walked
    // lazily: the aims are within a few goals.
    let mut points = std::iter::once((flat(from), goals[next].tangent))
        .chain(goals[next..].iter().map(|g| (flat(g.position), g.tangent)))
        .chain(std::iter::once((
            flat(end.position) + flat(end.tangent).normalize_or_zero() * end_extension,
            end.tangent,
        )));
    let mut p = points.next().expect("from");
    // Progress along the first segment: the body's projection on it.
    let ab = flat(goals[next].position) - p.0;
    let along =
        if ab.length_squared() > 1e-8 { (flat(body) - p.0).dot(ab) / ab.length() } else { 0.0 };
    // Arc length from `from` to the start of the current segment.
    let mut walked = 0.0;
    let mut out: [Option<Goal>; N] = std::array::from_fn(|_| None);
    let mut i = 0;
    for q in points {
        let ((pp, tp), (qp, tq)) = (p, q);
        let l = pp.distance(qp);
        while i < N && along.max(0.0) + lookaheads[i] - walked <= l && l > 1e-6 {
            let t = (along.max(0.0) + lookaheads[i] - walked) / l;
            out[i] = Some(Goal {
                position: pp.lerp(qp, t).with_y(end.position.y),
                tangent: flat(tp.lerp(tq, t)).normalize_or(flat(tq)),
            });
            i += 1;
        }
        walked += l;
        p = q;
    }
    out.map(|g| g.unwrap_or(Goal { position: p.0.with_y(end.position.y), tangent: p.1 }))
}

/// A goal in the direction of `near` at the distance of `far`, with `near`'s tangent: the
/// pace command of a far aim, steered like a near one.
///
/// Round a corner, the point `lookahead` ahead along the path lies inside the turn, and a
/// walker aimed at it cuts the corner by a good part of the lookahead, into the furniture the
/// path turned round. A nearer point cuts less, but as WalkNet's goal it reads as a slow walk's.
pub fn steer_through(body: Vec3, near: &Goal, far: &Goal) -> Goal {
    let flat = |v: Vec3| v.with_y(0.0);
    let distance = flat(far.position - body).length();
    let direction = flat(near.position - body).normalize_or(flat(near.tangent));
    Goal {
        position: (flat(body) + direction * distance).with_y(far.position.y),
        tangent: near.tangent,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn goal(x: f32, z: f32, tx: f32, tz: f32) -> Goal {
        Goal { position: Vec3::new(x, 0.0, z), tangent: Vec3::new(tx, 0.0, tz).normalize() }
    }

    #[test]
    fn the_aim_is_the_lookahead_past_the_body_along_a_straight_path() {
        let goals: Vec<Goal> = (1..=5).map(|i| goal(0.0, i as f32, 0.0, 1.0)).collect();
        let g = aim(Vec3::new(0.2, 0.0, 1.3), Vec3::new(0.0, 0.0, 1.0), &goals, 1, 1.5, 1.0);
        assert!(g.position.distance(Vec3::new(0.0, 0.0, 2.8)) < 1e-5, "{:?}", g.position);
        assert!(g.tangent.distance(Vec3::Z) < 1e-5);
    }

    #[test]
    fn round_a_corner_the_aim_follows_the_path_and_turns_its_tangent() {
        // Along +Z to (0, 2), then along +X.
        let goals = vec![
            goal(0.0, 1.0, 0.0, 1.0),
            goal(0.0, 2.0, 1.0, 1.0),
            goal(1.0, 2.0, 1.0, 0.0),
            goal(2.0, 2.0, 1.0, 0.0),
        ];
        let g = aim(Vec3::new(0.0, 0.0, 1.5), Vec3::new(0.0, 0.0, 1.0), &goals, 1, 1.0, 1.0);
        assert!(g.position.distance(Vec3::new(0.5, 0.0, 2.0)) < 1e-5, "{:?}", g.position);
        let diagonal = Vec3::new(1.0, 0.0, 0.5).normalize();
        assert!(
            g.tangent.angle_between(diagonal) < 0.2,
            "between the corner's and the next goal's tangents"
        );
    }

    #[test]
    fn near_the_end_the_aim_stops_at_the_extension_past_the_last_goal() {
        let goals = vec![goal(0.0, 1.0, 0.0, 1.0), goal(0.0, 2.0, 0.0, 1.0)];
        let g = aim(Vec3::new(0.0, 0.0, 1.8), Vec3::new(0.0, 0.0, 1.0), &goals, 1, 1.5, 0.5);
        assert!(g.position.distance(Vec3::new(0.0, 0.0, 2.5)) < 1e-5, "{:?}", g.position);
    }

    #[test]
    fn steering_through_a_near_point_keeps_the_far_distance_and_cuts_a_corner_less() {
        // Along +Z to (0, 2), then along +X; the body 0.5 m before the corner.
        let goals = vec![
            goal(0.0, 1.0, 0.0, 1.0),
            goal(0.0, 2.0, 1.0, 1.0),
            goal(1.0, 2.0, 1.0, 0.0),
            goal(2.0, 2.0, 1.0, 0.0),
            goal(3.0, 2.0, 1.0, 0.0),
        ];
        let body = Vec3::new(0.0, 0.0, 1.5);
        let far = aim(body, Vec3::new(0.0, 0.0, 1.0), &goals, 1, 1.5, 1.0);
        let near = aim(body, Vec3::new(0.0, 0.0, 1.0), &goals, 1, 0.75, 1.0);
        let [near2, far2] = aims(body, Vec3::new(0.0, 0.0, 1.0), &goals, 1, [0.75, 1.5], 1.0);
        assert_eq!(
            (near2.position, far2.position),
            (near.position, far.position),
            "one walk gives what two do"
        );
        let g = steer_through(body, &near, &far);
        assert!(
            (g.position.distance(body) - far.position.distance(body)).abs() < 1e-5,
            "the pace command is the far one"
        );
        let heading = |p: Vec3| (p - body).normalize();
        assert!(
            heading(g.position).angle_between(Vec3::Z)
                < heading(far.position).angle_between(Vec3::Z),
            "it heads less far round the corner"
        );
        assert_eq!(g.tangent, near.tangent);
    }
}
