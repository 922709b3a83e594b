//! The shipped WalkNet keeps a walking pace: aimed 1.5 m ahead along the path, it walks
//! briskly, and a walk that has come to a standstill away from its end reads real walking
//! again (`WalkParams::pace_floor`) instead of shuffling on. Measured on the raw generated
//! frames, before smoothing or the contact pass.

use choreo::engine::walk::{follow, place_seed, seed_walk, WalkModel, WalkParams};
use choreo::motion::Motion;
use choreo::nav::Goal;
use glam::Vec3;

/// Goals every metre along +Z, to `metres`.
fn straight(metres: usize) -> Vec<Goal> {
    (1..=metres).map(|i| Goal { position: Vec3::new(0.0, 0.0, i as f32), tangent: Vec3::Z }).collect()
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
    assert!(first > 1.1 && last > 1.1, "{first:.2} m/s in the first 10 s, {last:.2} in the last 10 s before the end");
}
