//! The arm clearance pass: a real walk alongside a wall, so close that the arm on the wall's
//! side swings into it, comes out of the pass with both arms clear of the wall, moving
//! smoothly, and with everything but the arms exactly as it was.

use choreo::body::{JOINTS, Skeleton};
use choreo::engine::arms::{ArmClearance, clear_arms};
use choreo::motion::Motion;
use choreo::nav::Grid;
use glam::Vec3;

use crate::common;
use common::obstacles::{floor_with_block, four_seconds_of_walking, frames_inside};

/// The grid of a floor with a 20 cm thick wall, 12 m long and 2.5 m tall, along `along`
/// through `at`, its face there and its thickness on the side `away`.
fn corridor(at: Vec3, along: Vec3, away: Vec3) -> Grid {
    let corner = |s: f32, t: f32| at + along * s + away * t;
    floor_with_block(
        [corner(-6.0, 0.0), corner(-6.0, 0.2), corner(6.0, 0.2), corner(6.0, 0.0)],
        2.5,
    )
}

fn walk_along_the_wall() -> Motion {
    four_seconds_of_walking()
}

/// A wall along the walk's line on the body's left, whose face the walk's left arm swings
/// into while the rest of the body stays clear of it; and where the face is, as a distance out
/// from the line.
fn a_face_the_arm_hits(m: &Motion) -> (Grid, f32) {
    let skel = Skeleton::get();
    let positions = m.positions(skel);
    let (first, last) = (m.root[0].with_y(0.0), m.root[m.len() - 1].with_y(0.0));
    let along = (last - first).normalize();
    let left = Vec3::Y.cross(along);
    let out = |p: Vec3| (p - first).dot(left);
    let reach = positions
        .iter()
        .map(|p| out(p[22]).max(out(p[20])).max(out(p[18])))
        .fold(f32::MIN, f32::max);
    let body = positions
        .iter()
        .map(|p| {
            (0..JOINTS)
                .filter(|j| ![18, 20, 22].contains(j))
                .map(|j| out(p[j]))
                .fold(f32::MIN, f32::max)
        })
        .fold(f32::MIN, f32::max);
    assert!(
        reach > body + 0.08,
        "the left hand reaches {reach:.2} m out, the rest of the body {body:.2} m"
    );
    // The farthest face that the arm's joints reach in at least 10 frames, and nothing else in
    // any (the grid's 5 cm cells blur the face), as a hand brushes a wall in a passage.
    let arm = [18, 20, 22];
    let wall = |face: f32| corridor(first.lerp(last, 0.5) + left * face, along, left);
    let only_the_arm = |grid: &Grid| {
        positions
            .iter()
            .all(|p| (0..JOINTS).filter(|j| !arm.contains(j)).all(|j| !grid.is_inside(p[j])))
    };
    let face = (1..10)
        .rev()
        .map(|k| body + k as f32 * 0.1 * (reach - body))
        .find(|&face| {
            let grid = wall(face);
            only_the_arm(&grid) && frames_inside(m, &grid) >= 10
        })
        .expect("a face only the arm reaches");
    (wall(face), face)
}

#[test]
fn a_hand_that_swings_into_a_wall_is_turned_in_just_enough_to_miss_it() {
    let m = walk_along_the_wall();
    let (grid, face) = a_face_the_arm_hits(&m);
    let before = frames_inside(&m, &grid);
    assert!(before >= 10, "the walk's left hand is in the wall {face:.2} m out in {before} frames");

    let (cleared, report) = clear_arms(&m, &grid, ArmClearance::default(), &[]);
    assert_eq!(frames_inside(&cleared, &grid), 0);
    assert!(report.frames_before >= before && report.frames_after == 0, "{report:?}");
    assert!(
        report.largest_turn < 30f32.to_radians(),
        "turned by {:.1}°",
        report.largest_turn.to_degrees()
    );

    // Only the shoulders turn: the root and every other joint's rotation are the walk's.
    for f in 0..m.len() {
        assert_eq!(cleared.root[f], m.root[f]);
        for j in (0..JOINTS).filter(|j| *j != 16 && *j != 17) {
            assert_eq!(cleared.rotations[f][j], m.rotations[f][j], "frame {f} joint {j}");
        }
    }
    // The right arm, away from the wall, is not touched at all.
    assert!((0..m.len()).all(|f| cleared.rotations[f][17] == m.rotations[f][17]));

    // The turn eases in and out: the hand's frame-to-frame acceleration stays of the order of
    // the walk's own.
    let skel = Skeleton::get();
    let worst_accel = |m: &Motion| {
        let p = m.positions(skel);
        p.windows(3).map(|w| (w[2][22] - 2.0 * w[1][22] + w[0][22]).length()).fold(0.0, f32::max)
    };
    let (own, after) = (worst_accel(&m), worst_accel(&cleared));
    assert!(
        after < 2.0 * own + 0.01,
        "hand acceleration {:.1} cm/frame² after the pass, {:.1} in the walk",
        100.0 * after,
        100.0 * own
    );
}

#[test]
fn frames_the_pass_may_not_touch_keep_their_arms_and_the_turn_fades_out_before_them() {
    let m = walk_along_the_wall();
    let (grid, _) = a_face_the_arm_hits(&m);
    let skel = Skeleton::get();
    let hits: Vec<usize> = m
        .positions(skel)
        .iter()
        .enumerate()
        .filter(|(_, p)| p.iter().any(|j| grid.is_inside(*j)))
        .map(|(f, _)| f)
        .collect();
    // From half way between two swings into the wall on, the frames are an action's approach:
    // the hand is where the action wants it.
    let gap = hits
        .windows(2)
        .find(|w| w[1] - w[0] > 20)
        .expect("the arm swings into the wall more than once");
    let cut = (gap[0] + gap[1]) / 2;
    let touchable: Vec<bool> = (0..m.len()).map(|f| f < cut).collect();
    let (cleared, report) = clear_arms(&m, &grid, ArmClearance::default(), &touchable);
    assert!(report.largest_turn > 0.0, "the arm is turned in the touchable frames: {report:?}");
    assert_eq!(
        frames_inside(
            &Motion {
                fps: m.fps,
                root: cleared.root[..cut].to_vec(),
                rotations: cleared.rotations[..cut].to_vec()
            },
            &grid
        ),
        0
    );
    for f in cut..m.len() {
        assert_eq!(cleared.rotations[f], m.rotations[f], "frame {f}");
    }
    // The frame just before the untouchable ones is within a small turn of the walk's own.
    let angle = cleared.rotations[cut - 1][16].angle_between(m.rotations[cut - 1][16]);
    assert!(angle < 3f32.to_radians(), "{:.1}° at the frame before", angle.to_degrees());
}

#[test]
fn in_open_space_the_pass_changes_nothing() {
    let m = walk_along_the_wall();
    let grid = corridor(Vec3::new(3.0, 0.0, 0.0), Vec3::Z, Vec3::X);
    let (cleared, report) = clear_arms(&m, &grid, ArmClearance::default(), &[]);
    assert_eq!(report.frames_before, 0);
    assert_eq!(cleared.rotations, m.rotations);
}
