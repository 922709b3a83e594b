//! The shipped WalkNet keeps a walking pace: aimed 1.5 m ahead along the path, it walks
//! briskly, and a walk that has come to a standstill away from its end reads real walking
//! again (`WalkParams::pace_floor`) instead of shuffling on. Measured on the raw generated
//! frames, before smoothing or the contact pass.

use choreo::engine::walk::{WalkModel, WalkParams, follow, place_seed, seed_walk};
use choreo::motion::Motion;
use choreo::nav::Goal;
use glam::Vec3;

/// Goals every metre along +Z, to `metres`.
fn straight(metres: usize) -> Vec<Goal> {
    (1..=metres)
        .map(|i| Goal { position: Vec3::new(0.0, 0.0, i as f32), tangent: Vec3::Z })
        .collect()
}

/// Horizontal metres per second between two frames.
fn pace(m: &Motion, from: usize, to: usize) -> f32 {
    m.root[from].with_y(0.0).distance(m.root[to].with_y(0.0)) / ((to - from) as f32 / m.fps)
}

/// One second of standing still: the seed walk's last frame, thirty times.
fn standstill() -> Motion {
    let walk = place_seed(&seed_walk(), Vec3::ZERO, Vec3::Z);
    let last = walk.len() - 1;
    let mut m = Motion::new(walk.fps);
    for _ in 0..walk.len() {
        m.push(walk.root[last], walk.rotations[last]);
    }
    m
}

#[test]
fn a_walk_from_a_standstill_picks_up_a_walking_pace() {
    let model = WalkModel::shipped().unwrap();
    let goals = straight(16);
    let (m, reached) = follow(&model, &standstill(), &goals, WalkParams::default()).unwrap();
    assert_eq!(reached, goals.len());
    // From the third second on, before the last two metres.
    let end = (0..m.len()).find(|&i| m.root[i].z > 14.0).expect("the walk gets there");
    assert!(end > 90, "{end} frames to 14 m");
    let brisk = pace(&m, 60, end);
    assert!(brisk > 1.0, "{brisk:.2} m/s between the third second and 14 m");

    // Without the floor, WalkNet keeps the pace of the window it starts from.
    let params = WalkParams { pace_floor: 0.0, max_frames_per_goal: 120, ..WalkParams::default() };
    let (slow, _) = follow(&model, &standstill(), &goals, params).unwrap();
    let frames = slow.len().min(end);
    let crawl = pace(&slow, 60.min(frames - 1), frames - 1);
    assert!(crawl < brisk * 0.8, "without the floor: {crawl:.2} m/s, with it {brisk:.2}");
}

#[test]
fn a_long_straight_walk_keeps_its_pace_to_the_end() {
    let model = WalkModel::shipped().unwrap();
    let seed = place_seed(&seed_walk(), Vec3::ZERO, Vec3::Z);
    let goals = straight(60);
    let (m, reached) = follow(&model, &seed, &goals, WalkParams::default()).unwrap();
    assert_eq!(reached, goals.len());
    let (first, last) = (pace(&m, 0, 300), pace(&m, m.len() - 330, m.len() - 30));
    assert!(
        first > 1.1 && last > 1.1,
        "{first:.2} m/s in the first 10 s, {last:.2} in the last 10 s before the end"
    );
}

#[test]
fn round_a_corner_the_walk_keeps_close_to_the_path_and_ends_on_its_goal() {
    let model = WalkModel::shipped().unwrap();
    // 6 m along +Z, a right angle, 6 m along +X.
    let path = [Vec3::ZERO, Vec3::new(0.0, 0.0, 6.0), Vec3::new(6.0, 0.0, 6.0)];
    let goals = choreo::nav::path::sample_goals(&path, 1.0, None);
    let seed = place_seed(&seed_walk(), Vec3::ZERO, Vec3::Z);
    let widest = |params: WalkParams| {
        let (m, reached) = follow(&model, &seed, &goals, params).unwrap();
        assert_eq!(reached, goals.len());
        let widest =
            m.root.iter().map(|r| choreo::eval::distance_to_path(*r, &path)).fold(0.0, f32::max);
        (widest, m.root.last().unwrap().with_y(0.0).distance(path[2]))
    };
    let (steered, end) = widest(WalkParams::default());
    let (unsteered, _) = widest(WalkParams { steer_lookahead: 0.0, ..WalkParams::default() });
    let (_, own_end) = widest(WalkParams { arrival: 0.0, ..WalkParams::default() });
    // Measured: 0.35 m steered, 0.39 m not. WalkNet turns at most ~50°/s, so a right angle
    // at walking pace is an arc of a metre or more whichever way it is aimed.
    assert!(steered < 0.4, "{steered:.2} m off the path at most");
    assert!(
        steered < unsteered,
        "steered through 0.75 m: {steered:.2} m; aimed at 1.5 m: {unsteered:.2} m"
    );
    // WalkNet's own walk ends on the frame nearest the goal; the engine bends it onto it.
    assert!(own_end < 0.1, "WalkNet's walk ends {own_end:.3} m from its goal");
    assert!(end < 1e-3, "the walk ends {end:.4} m from its goal");
}

/// 12 m straight ahead from the seed walk, smoothed as the engine smooths it: what the contact
/// pass gets.
fn smoothed_straight_walk() -> Motion {
    let model = WalkModel::shipped().unwrap();
    let seed = place_seed(&seed_walk(), Vec3::ZERO, Vec3::Z);
    let (m, _) = follow(&model, &seed, &straight(12), WalkParams::default()).unwrap();
    choreo::engine::smooth::smooth(&m, choreo::engine::passes::DEFAULT_SMOOTHING)
}

#[test]
fn the_contact_pass_pins_planted_feet_without_dragging_the_legs() {
    let m = smoothed_straight_walk();
    let lock = choreo::engine::contact::FootLock::default();
    let locked = choreo::engine::contact::lock_feet(&m, 0.0, lock);
    let skel = choreo::body::Skeleton::get();
    let (a, b) = (m.positions(skel), locked.positions(skel));
    let moved: Vec<f32> =
        a.iter().zip(&b).flat_map(|(p, q)| [7, 8].map(|j| p[j].distance(q[j]))).collect();
    let mean = moved.iter().sum::<f32>() / moved.len() as f32;
    let most = moved.iter().copied().fold(0.0, f32::max);
    // Contacts found by toe height alone ran across whole steps and moved the ankles by
    // 33 cm on average.
    assert!(mean < 0.04, "the ankles moved {:.1} cm on average", 100.0 * mean);
    assert!(most <= lock.max_slide + 0.01, "an ankle moved {:.1} cm", 100.0 * most);
    assert!(moved.iter().any(|d| *d > 0.005), "some contact was pinned");
}

#[test]
fn the_contact_pass_lifts_swinging_toes_off_the_floor_as_real_feet_leave_it() {
    let m = smoothed_straight_walk();
    let lock = choreo::engine::contact::FootLock::default();
    let skel = choreo::body::Skeleton::get();
    let mesh = choreo::body::mesh::BodyMesh::get();
    let tip = choreo::eval::right_toe_vertex(mesh);
    // Toe-tip heights of the frames whose toe tip moves faster than 2 m/s (7 cm a frame).
    let swinging = |m: &Motion| -> Vec<f32> {
        let t = choreo::eval::vertex_track(m, mesh, skel, tip);
        t.windows(2)
            .filter(|w| (w[1] - w[0]).with_y(0.0).length() * 30.0 > 2.0)
            .map(|w| w[1].y)
            .collect()
    };
    let low = |h: &[f32]| h.iter().filter(|y| **y < 0.02).count() as f32 / h.len() as f32;
    let unlifted = swinging(&choreo::engine::contact::lock_feet(
        &m,
        0.0,
        choreo::engine::contact::FootLock { swing_lift: false, ..lock },
    ));
    let lifted = swinging(&choreo::engine::contact::lock_feet(&m, 0.0, lock));
    // Measured on this straight walk: 14 % of these frames have the toe tip under 2 cm (on a
    // circle, more); in real walking 11 % of frames this fast are within 2.5 cm.
    assert!(
        low(&unlifted) > 0.1,
        "WalkNet's toes skim the floor: {:.0} % under 2 cm",
        100.0 * low(&unlifted)
    );
    assert!(low(&lifted) < 0.02, "lifted, {:.0} % are under 2 cm", 100.0 * low(&lifted));
    assert!(lifted.iter().all(|y| *y > -1e-3), "no swinging toe goes through the floor");
}
