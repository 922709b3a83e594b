//! The sidestep pass: a real walk whose knee passes through the corner of a knee-high crate
//! beside its line comes out of the pass with no joint in the crate, the whole body moved
//! aside a few centimetres and back, smoothly, and every rotation exactly as it was.

use choreo::body::{JOINTS, Skeleton};
use choreo::engine::sidestep::{Sidestep, sidestep};
use choreo::motion::Motion;
use choreo::nav::Grid;
use glam::Vec3;

use crate::common;
use common::obstacles::{floor_with_block, four_seconds_of_walking, frames_inside};

/// The grid of a floor with a crate, `height` tall, over the rectangle spanned by `corner`,
/// `corner + along` and `corner + across`.
fn crate_beside(corner: Vec3, along: Vec3, across: Vec3, height: f32) -> Grid {
    floor_with_block([corner, corner + along, corner + along + across, corner + across], height)
}

fn a_walk() -> Motion {
    four_seconds_of_walking()
}

/// A 0.55 m crate, 0.6 m long, beside the middle of the walk on its left, reaching 5 cm in
/// past the farthest any leg joint comes out there: the left knee passes through its corner.
fn a_crate_the_knee_hits(m: &Motion) -> Grid {
    let positions = m.positions(Skeleton::get());
    let (first, last) = (m.root[0].with_y(0.0), m.root[m.len() - 1].with_y(0.0));
    let along = (last - first).normalize();
    let left = Vec3::Y.cross(along);
    let middle = first.lerp(last, 0.5);
    let near_middle = |p: &[Vec3; JOINTS]| (p[0] - middle).dot(along).abs() < 0.3;
    let legs = [1, 4, 7, 10];
    let reach = positions
        .iter()
        .filter(|p| near_middle(p))
        .flat_map(|p| legs.map(|j| (p[j] - first).dot(left)))
        .fold(f32::MIN, f32::max);
    crate_beside(middle - along * 0.3 + left * (reach - 0.05), along * 0.6, left * 0.5, 0.55)
}

#[test]
fn a_knee_that_passes_through_furniture_is_moved_aside_with_the_whole_body_just_enough_to_miss_it()
{
    let m = a_walk();
    let grid = a_crate_the_knee_hits(&m);
    let before = frames_inside(&m, &grid);
    assert!(before >= 3, "the walk's knee is in the crate in {before} frames");

    let (moved, report) = sidestep(&m, &grid, Sidestep::default(), &[]);
    assert_eq!(frames_inside(&moved, &grid), 0);
    assert!(report.frames_before >= before && report.frames_after == 0, "{report:?}");
    assert!(report.longest_shift < 0.15, "moved {:.2} m aside", report.longest_shift);

    // Only the root moves, and only across the floor; every rotation is the walk's.
    assert_eq!(moved.rotations, m.rotations);
    for f in 0..m.len() {
        assert_eq!(moved.root[f].y, m.root[f].y);
    }
    // Away from the crate (past the pass's easing) the walk is as it was.
    assert_eq!(moved.root[0], m.root[0]);
    assert_eq!(moved.root[m.len() - 1], m.root[m.len() - 1]);

    // The move eases in and out: never faster than a slow sidestep, 0.5 m/s.
    let fastest = (1..m.len())
        .map(|f| {
            ((moved.root[f] - m.root[f]) - (moved.root[f - 1] - m.root[f - 1])).length() * m.fps
        })
        .fold(0.0, f32::max);
    assert!(fastest < 0.5, "moved aside at {fastest:.2} m/s");
}

#[test]
fn frames_the_pass_may_not_touch_keep_the_body_where_it_was() {
    let m = a_walk();
    let grid = a_crate_the_knee_hits(&m);
    let touchable = vec![false; m.len()];
    let (moved, report) = sidestep(&m, &grid, Sidestep::default(), &touchable);
    assert!(report.frames_before > 0);
    assert_eq!(moved.root, m.root);
    assert_eq!(report.frames_after, report.frames_before);
}

#[test]
fn in_open_space_the_pass_changes_nothing() {
    let m = a_walk();
    let grid = crate_beside(Vec3::new(3.0, 0.0, 0.0), Vec3::Z, Vec3::X, 0.55);
    let (moved, report) = sidestep(&m, &grid, Sidestep::default(), &[]);
    assert_eq!(report.frames_before, 0);
    assert_eq!(moved.root, m.root);
}
