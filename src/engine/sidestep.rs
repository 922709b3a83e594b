//! Sidestep: where the body itself (a leg, the hips, the torso) would pass through furniture,
//! move the whole body aside, horizontally, just far enough to miss, easing in and out.
//!
//! A path keeps the body's 0.22 m of radius clear of geometry, but WalkNet's pelvis does not
//! stay on it exactly: its raw frames jitter sideways by ±1–9 m/s, and now and then the jitter
//! adds up. On seed 123's hall path 4 (`lab/src/bin/walk_metrics.rs`) the pelvis slid 0.4 m
//! sideways over ten frames at a corner, and a knee went into a table. A person there would
//! pass the table, not walk into it; this pass moves the root aside by the least horizontal
//! shift that clears every joint of the body but the arms (those turn in: `arms`), and
//! touches nothing else. It runs before the contact pass, which then keeps the planted feet
//! where they were.
//!
//! Per frame, the pelvis, legs, spine, neck, head, collars and shoulders (each with `margin`
//! around it) are tested against the walking grid's blocking geometry. Round each stretch of
//! frames that hit (with `ease` frames either side), the body may move across its heading
//! (moved along it, it would walk faster or slower than the network walked), by whole
//! `STEP`s up to `max_shift` either way. Which offset each frame takes is chosen for the
//! whole stretch at once (dynamic programming over frames and offsets): least touching first
//! (a joint inside geometry far above one only within the margin, so that in a passage too
//! narrow for the margin the joints still keep out), then the least moving, with the offset
//! changing by at most `MAX_STEPS_PER_FRAME` steps a frame and starting and ending at none.
//! The offsets are then rounded with a Gaussian of `SMOOTHING` frames (never below the chosen
//! offset, which clears the body). Frames the pass must
//! not touch (an action's approach and hold, where the body is where the action put it) keep
//! no offset.

use super::obstacle::point_clear;
use crate::body::Skeleton;
use crate::motion::Motion;
use crate::nav::Grid;
use glam::Vec3;

#[derive(Clone, Copy, Debug, serde::Serialize, serde::Deserialize, PartialEq)]
#[serde(default, deny_unknown_fields)]
pub struct Sidestep {
    /// Room (metres) kept around each tested joint: the flesh round it.
    pub margin: f32,
    /// The longest shift (metres) either way.
    pub max_shift: f32,
    /// Frames either side of the frames that hit over which the body may move.
    pub ease: usize,
}

impl Default for Sidestep {
    fn default() -> Self {
        Sidestep { margin: 0.03, max_shift: 0.4, ease: 15 }
    }
}

/// Resolution of the offsets, metres.
const STEP: f32 = 0.01;

/// The fastest the offset may change, in `STEP`s a frame (3: 0.9 m/s; real walking moves the
/// pelvis across its heading at up to 0.98 m/s, `lab/src/bin/body_extent.rs`). The cost of
/// change (`MOVE_COST`) keeps it to a step a frame, 0.3 m/s, where that is enough.
const MAX_STEPS_PER_FRAME: usize = 3;

/// σ, in frames, of the Gaussian that rounds the chosen offsets' corners.
const SMOOTHING: f32 = 2.0;

/// How much a joint inside geometry counts against one only within `margin` of it.
const INSIDE: f32 = 100.0;

/// What a step of offset held for a frame costs, and a step of change of offset (squared),
/// against touching (1 for a joint within the margin): small, so that touching always
/// decides first, and the offsets stay as small and as slow as it allows.
const HOLD_COST: f32 = 1e-3;
const MOVE_COST: f32 = 1e-2;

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
pub fn sidestep(
    m: &Motion,
    grid: &Grid,
    params: Sidestep,
    touchable: &[bool],
) -> (Motion, SidestepReport) {
    let body = Body { grid, margin: params.margin, skel: Skeleton::get() };
    let may_touch = |f: usize| touchable.get(f).copied().unwrap_or(true);
    let n = m.len();
    let hit = body.touching_frames(m);
    let movable: Vec<usize> = hit.iter().copied().filter(|&f| may_touch(f)).collect();
    let across: Vec<Vec3> = m
        .rotations
        .iter()
        .map(|r| Vec3::Y.cross((r[0] * Vec3::Z).with_y(0.0)).normalize_or(Vec3::X))
        .collect();
    let steps = (params.max_shift / STEP).floor() as usize;
    let mut offset = vec![0.0f32; n];
    for stretch in stretches(&movable, 2 * params.ease) {
        let frames = stretch[0].saturating_sub(params.ease)
            ..(stretch[stretch.len() - 1] + params.ease + 1).min(n);
        let cost: Vec<Vec<f32>> = frames
            .clone()
            .map(|f| {
                let points = body.points(m, f);
                (0..=2 * steps)
                    .map(|k| {
                        let t = (k as f32 - steps as f32) * STEP;
                        if !may_touch(f) && k != steps {
                            f32::INFINITY
                        } else {
                            body.touching(&points, across[f] * t)
                                + HOLD_COST * (k as f32 - steps as f32).abs()
                        }
                    })
                    .collect()
            })
            .collect();
        let pinned_start = frames.start > 0;
        let pinned_end = frames.end < n;
        for (f, k) in frames.clone().zip(cheapest_offsets(&cost, steps, pinned_start, pinned_end)) {
            offset[f] = (k as f32 - steps as f32) * STEP;
        }
    }
    // Rounded, but never below the chosen offset where that clears the body (at the corners
    // of a plateau).
    let offset: Vec<f32> = super::smooth::smooth_series(&offset, SMOOTHING)
        .into_iter()
        .zip(&offset)
        .map(|(s, o)| if s * o >= 0.0 && o.abs() > s.abs() { *o } else { s })
        .collect();
    let mut out = m.clone();
    for f in (0..n).filter(|&f| may_touch(f)) {
        out.root[f] += across[f] * offset[f];
    }
    let shift: Vec<Vec3> = out.root.iter().zip(&m.root).map(|(a, b)| *a - *b).collect();
    let longest_shift = shift.iter().map(|s| s.length()).fold(0.0, f32::max);
    let fastest_shift = shift.windows(2).map(|w| w[1].distance(w[0]) * m.fps).fold(0.0, f32::max);
    let frames_after = body.touching_frames(&out).len();
    (out, SidestepReport { frames_before: hit.len(), frames_after, longest_shift, fastest_shift })
}

/// The body's tested joints against the scene's geometry.
struct Body<'a> {
    grid: &'a Grid,
    margin: f32,
    skel: &'a Skeleton,
}

impl Body<'_> {
    fn points(&self, m: &Motion, f: usize) -> [Vec3; BODY.len()] {
        let pose = m.pose(self.skel, f);
        BODY.map(|j| pose.positions[j])
    }

    /// How much `points` moved by `shift` touch: `INSIDE` for each joint in geometry, 1 for
    /// each only within the margin of it.
    fn touching(&self, points: &[Vec3], shift: Vec3) -> f32 {
        points
            .iter()
            .map(|p| {
                let p = *p + shift;
                if self.grid.is_inside(p) {
                    INSIDE
                } else if point_clear(self.grid, p, self.margin) {
                    0.0
                } else {
                    1.0
                }
            })
            .sum()
    }

    fn touching_frames(&self, m: &Motion) -> Vec<usize> {
        (0..m.len()).filter(|&f| self.touching(&self.points(m, f), Vec3::ZERO) > 0.0).collect()
    }
}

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

/// The offset (index into each frame's `cost`, `zero` being no offset) of every frame that
/// minimises the summed costs plus `MOVE_COST` per squared step of change between frames,
/// changing by at most `MAX_STEPS_PER_FRAME` a frame; starting (ending) from no offset on the
/// frame before (after) where `pinned_start` (`pinned_end`).
fn cheapest_offsets(
    cost: &[Vec<f32>],
    zero: usize,
    pinned_start: bool,
    pinned_end: bool,
) -> Vec<usize> {
    let (n, states) = (cost.len(), cost.first().map_or(0, |c| c.len()));
    if n == 0 {
        return Vec::new();
    }
    let reachable = |from: usize, to: usize| from.abs_diff(to) <= MAX_STEPS_PER_FRAME;
    let move_cost = |from: usize, to: usize| MOVE_COST * (from.abs_diff(to) as f32).powi(2);
    let mut total: Vec<f32> = (0..states)
        .map(|k| {
            let entry = if pinned_start {
                if reachable(zero, k) { move_cost(zero, k) } else { f32::INFINITY }
            } else {
                0.0
            };
            entry + cost[0][k]
        })
        .collect();
    let mut back = vec![vec![0usize; states]; n];
    for f in 1..n {
        let mut next = vec![f32::INFINITY; states];
        for k in 0..states {
            let lo = k.saturating_sub(MAX_STEPS_PER_FRAME);
            let hi = (k + MAX_STEPS_PER_FRAME).min(states - 1);
            for j in lo..=hi {
                let c = total[j] + move_cost(j, k);
                if c < next[k] {
                    next[k] = c;
                    back[f][k] = j;
                }
            }
            next[k] += cost[f][k];
        }
        total = next;
    }
    let exit = |k: usize| {
        if pinned_end {
            if reachable(k, zero) { move_cost(k, zero) } else { f32::INFINITY }
        } else {
            0.0
        }
    };
    let mut k = (0..states)
        .min_by(|&a, &b| (total[a] + exit(a)).total_cmp(&(total[b] + exit(b))))
        .unwrap_or(zero);
    let mut path = vec![0; n];
    for f in (0..n).rev() {
        path[f] = k;
        k = back[f][k];
    }
    path
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn hits_close_together_make_one_stretch() {
        assert_eq!(stretches(&[3, 4, 9, 40, 41], 10), vec![vec![3, 4, 9], vec![40, 41]]);
        assert!(stretches(&[], 10).is_empty());
    }

    /// Offsets -2..=2 (index 2 is none); `wall` frames touch at offsets below +2.
    fn costs(frames: usize, wall: std::ops::Range<usize>) -> Vec<Vec<f32>> {
        (0..frames)
            .map(|f| {
                (0..5)
                    .map(|k| {
                        if wall.contains(&f) && k < 4 {
                            INSIDE
                        } else {
                            HOLD_COST * (k as f32 - 2.0).abs()
                        }
                    })
                    .collect()
            })
            .collect()
    }

    #[test]
    fn the_cheapest_offsets_clear_the_frames_that_touch_and_come_back_to_none() {
        let path = cheapest_offsets(&costs(12, 5..7), 2, true, true);
        assert_eq!(path[5..7], [4, 4]);
        assert_eq!((path[0], path[11]), (2, 2));
        assert!(path.windows(2).all(|w| w[0].abs_diff(w[1]) <= MAX_STEPS_PER_FRAME));
    }

    #[test]
    fn where_nothing_clears_the_offsets_touch_least_and_never_move_for_nothing() {
        let everywhere: Vec<Vec<f32>> = (0..6).map(|_| vec![INSIDE; 5]).collect();
        assert!(cheapest_offsets(&everywhere, 2, true, true).iter().all(|&k| k == 2));
    }
}
