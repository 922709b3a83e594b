//! Sidestep: where the body itself (a leg, the hips, the torso) would pass through furniture,
//! move the whole body aside, horizontally, just far enough to miss, easing in and out.
//!
//! A path keeps the body's 0.22 m of radius clear of geometry, but WalkNet's pelvis does not
//! stay on it exactly: its raw frames jitter sideways by ±1–9 m/s, and now and then the jitter
//! adds up. On seed 123's hall path 4 (`examples/walk_metrics.rs`) the pelvis slid 0.4 m
//! sideways over ten frames at a corner, and a knee went into a table. A person there would
//! pass the table, not walk into it; this pass moves the root aside by the least horizontal
//! shift that clears every joint of the body but the arms (those turn in: `arms`), and
//! touches nothing else. It runs before the contact pass, which then keeps the planted feet
//! where they were.
//!
//! Per frame, the pelvis, legs, spine, neck, head, collars and shoulders (each with `margin`
//! around it) are tested against the walking grid's blocking geometry. A body that hits is
//! moved across its heading (moved along it, it would walk faster or slower than the network
//! walked), by the least length in `STEP`s up to `max_shift` that clears it. The frames that
//! hit close together are one stretch, moved to one side: the side whose worst frame needs the
//! shorter shift. The shifts are then spread over `ease` frames either side, and fade to
//! nothing towards frames the pass must not touch (an action's approach and hold, where the
//! body is where the action put it).

use super::obstacle::{ease_corrections, point_clear};
use crate::body::Skeleton;
use crate::motion::Motion;
use crate::nav::Grid;
use glam::Vec3;

#[derive(Clone, Copy, Debug)]
pub struct Sidestep {
    /// Room (metres) kept around each tested joint: the flesh round it.
    pub margin: f32,
    /// The longest shift (metres) tried.
    pub max_shift: f32,
    /// Frames over which a shift eases in before and out after the frames that need it.
    pub ease: usize,
}

impl Default for Sidestep {
    fn default() -> Self {
        Sidestep { margin: 0.03, max_shift: 0.3, ease: 15 }
    }
}

/// Resolution of the search for the shortest shift, metres.
const STEP: f32 = 0.02;

/// The joints tested: all but the elbows, wrists and hands.
const BODY: [usize; 18] = [0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15, 16, 17];

/// What the pass did, for the engine's callers and the metrics.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct SidestepReport {
    /// Frames with the body (margin included) in geometry before the pass, and after it.
    pub frames_before: usize,
    pub frames_after: usize,
    /// The longest shift applied, metres, and the fastest it changes, m/s.
    pub longest_shift: f32,
    pub fastest_shift: f32,
}

/// The motion moved aside where its body would be in `grid`'s geometry. Only frames with
/// `touchable[f]` (all of them where `touchable` is shorter than the motion) change.
pub fn sidestep(m: &Motion, grid: &Grid, params: Sidestep, touchable: &[bool]) -> (Motion, SidestepReport) {
    let skel = Skeleton::get();
    let may_touch = |f: usize| touchable.get(f).copied().unwrap_or(true);
    let touching = |points: &[Vec3], shift: Vec3| -> u32 {
        points.iter().map(|p| {
            let p = *p + shift;
            if grid.is_inside(p) { INSIDE } else { !point_clear(grid, p, params.margin) as u32 }
        }).sum()
    };
    let body_at = |m: &Motion, f: usize| {
        let pose = m.pose(skel, f);
        BODY.map(|j| pose.positions[j])
    };
    let hits = |m: &Motion| (0..m.len()).filter(|&f| touching(&body_at(m, f), Vec3::ZERO) > 0).collect::<Vec<_>>();
    let mut out = m.clone();
    let mut hit = hits(&out);
    let frames_before = hit.len();
    // Frames between the hits of one stretch move too (eased), so a stretch keeps to one side;
    // a frame that still touches after a round (the heading turned under it) gets more in the
    // next.
    for _ in 0..ROUNDS {
        let movable: Vec<usize> = hit.iter().copied().filter(|&f| may_touch(f)).collect();
        let across: Vec<Vec3> = out.rotations.iter().map(|r| Vec3::Y.cross((r[0] * Vec3::Z).with_y(0.0)).normalize_or(Vec3::X)).collect();
        let mut needed = vec![Vec3::ZERO; m.len()];
        let mut side = vec![0.0f32; m.len()];
        for stretch in stretches(&movable, 2 * params.ease) {
            let shifts = |s: f32| -> Vec<(u32, f32)> {
                stretch.iter().map(|&f| {
                    let points = body_at(&out, f);
                    least_touching_shift(params.max_shift, |l| touching(&points, across[f] * s * l))
                }).collect()
            };
            // The side an earlier round moved these frames to, so that rounds never undo each
            // other; else the side that leaves less touching, then the one whose worst frame
            // moves less.
            let moved: f32 = stretch.iter().map(|&f| (out.root[f] - m.root[f]).dot(across[f])).sum();
            let cost = |ls: &[(u32, f32)]| (ls.iter().map(|l| l.0).sum::<u32>(), ls.iter().map(|l| l.1).fold(0.0, f32::max));
            let s = if moved.abs() > 1e-4 {
                moved.signum()
            } else if cost(&shifts(-1.0)).partial_cmp(&cost(&shifts(1.0))) == Some(std::cmp::Ordering::Less) {
                -1.0
            } else {
                1.0
            };
            let ls = shifts(s);
            for (&f, (_, l)) in stretch.iter().zip(ls) {
                needed[f] = Vec3::X * l;
            }
            let reach = stretch[0].saturating_sub(params.ease)..(stretch[stretch.len() - 1] + params.ease + 1).min(m.len());
            side[reach].iter_mut().for_each(|x| *x = s);
        }
        if needed.iter().all(|n| *n == Vec3::ZERO) {
            break;
        }
        for (f, eased) in ease_corrections(&needed, params.ease, &may_touch).into_iter().enumerate() {
            out.root[f] += across[f] * side[f] * eased.x;
        }
        hit = hits(&out);
    }
    let shift: Vec<Vec3> = out.root.iter().zip(&m.root).map(|(a, b)| *a - *b).collect();
    let longest_shift = shift.iter().map(|s| s.length()).fold(0.0, f32::max);
    let fastest_shift = shift.windows(2).map(|w| w[1].distance(w[0]) * m.fps).fold(0.0, f32::max);
    (out, SidestepReport { frames_before, frames_after: hit.len(), longest_shift, fastest_shift })
}

/// Rounds of shifting, each on the frames the ones before left touching.
const ROUNDS: usize = 4;

/// How much a joint inside geometry counts against one only within `margin` of it: in a
/// passage too narrow to keep the margin on both sides, the body keeps its joints out.
const INSIDE: u32 = 100;

/// Sorted frames split where more than `gap` frames lie between two of them.
fn stretches(frames: &[usize], gap: usize) -> Vec<Vec<usize>> {
    let mut out: Vec<Vec<usize>> = Vec::new();
    for &f in frames {
        match out.last_mut() {
            Some(s) if f - s[s.len() - 1] <= gap => s.push(f),
            _ => out.push(vec![f]),
        }
    }
    out
}

/// The least length of shift, in `STEP`s up to `max_shift`, that leaves the body touching
/// nothing (`touching(length)` weighs what it still touches), or else the one that leaves it
/// touching least (none at all, where moving makes it no better); with what it leaves.
fn least_touching_shift(max_shift: f32, touching: impl Fn(f32) -> u32) -> (u32, f32) {
    let mut best = (touching(0.0), 0.0);
    for l in 1..=(max_shift / STEP).floor() as usize {
        if best.0 == 0 {
            break;
        }
        let length = l as f32 * STEP;
        let left = touching(length);
        if left < best.0 {
            best = (left, length);
        }
    }
    best
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn hits_close_together_make_one_stretch() {
        assert_eq!(stretches(&[3, 4, 9, 40, 41], 10), vec![vec![3, 4, 9], vec![40, 41]]);
        assert!(stretches(&[], 10).is_empty());
    }

    #[test]
    fn the_least_shift_is_the_first_step_that_clears() {
        let (left, length) = least_touching_shift(0.3, |l| (l < 0.07) as u32);
        assert_eq!(left, 0);
        assert!((length - 0.08).abs() < 1e-6);
    }

    #[test]
    fn where_nothing_clears_the_shift_is_the_one_that_touches_least_and_never_worse_than_none() {
        // Narrow passage: a wall a joint is in on one side, the margin of another on the other.
        let (left, length) = least_touching_shift(0.3, |l| if l < 0.05 { INSIDE } else if l < 0.15 { 1 } else { INSIDE });
        assert_eq!((left, (length * 100.0).round()), (1, 6.0));
        assert_eq!(least_touching_shift(0.3, |l| if l == 0.0 { 1 } else { 2 }), (1, 0.0));
    }
}
