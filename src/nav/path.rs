//! From grid cells to what the engine follows: a smoothed polyline (string pulling with
//! line-of-sight on the walkable grid) and goals sampled along it with tangents (paper §3.5).

use super::grid::{Cell, Grid};
use glam::Vec3;

#[derive(Clone, Debug, PartialEq)]
pub struct Goal {
    pub position: Vec3,
    /// Unit horizontal direction of travel at the goal; the canonical frame's +Z.
    pub tangent: Vec3,
}

#[derive(Clone, Debug)]
pub struct Route {
    /// Corner points of the smoothed path, from start to end, on the floor.
    pub points: Vec<Vec3>,
    pub goals: Vec<Goal>,
    pub length: f32,
}

/// Whether a straight walk from `a` to `b` stays on walkable cells.
pub fn line_of_sight(grid: &Grid, a: Vec3, b: Vec3) -> bool {
    keeps_clearance(grid, a, b, 0.0)
}

/// Whether a straight walk from `a` to `b` stays on walkable cells at least `clearance` from
/// blocking geometry.
fn keeps_clearance(grid: &Grid, a: Vec3, b: Vec3, clearance: f32) -> bool {
    let steps = ((b - a).length() / (grid.config.cell * 0.25)).ceil().max(1.0) as usize;
    (0..=steps).all(|s| {
        let c = grid.cell_of(a.lerp(b, s as f32 / steps as f32));
        grid.is_free(c) && grid.clearance_of(c) >= clearance - 1e-4
    })
}

/// String pulling: keep a corner only where the straight line to the next point would leave
/// walkable space, or come closer to furniture than the comfortable clearance (or than the
/// cells it replaces came, where they had less). The exact `from` and `to` are kept when they
/// are visible from the path.
pub fn smooth(grid: &Grid, cells: &[Cell], from: Vec3, to: Vec3) -> Vec<Vec3> {
    let mut raw: Vec<Vec3> = cells.iter().map(|c| grid.center(*c)).collect();
    if raw.is_empty() {
        return vec![from, to];
    }
    if grid.is_free(grid.cell_of(from)) && line_of_sight(grid, from, raw[0]) {
        raw[0] = from;
    }
    let last = raw.len() - 1;
    if grid.is_free(grid.cell_of(to)) && line_of_sight(grid, raw[last], to) {
        raw[last] = to;
    }
    // What each point of the grid path keeps, up to the comfortable clearance.
    let kept: Vec<f32> =
        raw.iter().map(|p| grid.clearance_at(*p).min(grid.config.comfort_clearance)).collect();
    let mut out = vec![raw[0]];
    let mut anchor = 0;
    let mut need = kept[0];
    let mut k = 1;
    while k < raw.len() {
        need = need.min(kept[k]);
        if !keeps_clearance(grid, raw[anchor], raw[k], need) {
            anchor = k - 1;
            out.push(raw[anchor]);
            need = kept[anchor].min(kept[k]);
        }
        k += 1;
    }
    if out.last() != Some(&raw[last]) {
        out.push(raw[last]);
    }
    out.dedup_by(|a, b| a.distance(*b) < 1e-4);
    out
}

pub fn length(points: &[Vec3]) -> f32 {
    points.windows(2).map(|w| w[0].distance(w[1])).sum()
}

/// The point at arc length `s` along the polyline.
pub fn point_at(points: &[Vec3], s: f32) -> Vec3 {
    let mut left = s.max(0.0);
    for w in points.windows(2) {
        let l = w[0].distance(w[1]);
        if left <= l && l > 0.0 {
            return w[0].lerp(w[1], left / l);
        }
        left -= l;
    }
    *points.last().unwrap_or(&Vec3::ZERO)
}

/// Goals at most `spacing` metres apart, on every corner sharper than [`CORNER_ANGLE`] and
/// evenly between (the last one is the end), each with the path's direction around it
/// (looking half a metre each way, which rounds corners). `end_facing` overrides the last
/// tangent (face the object you walked to).
///
/// Goals evenly spaced along the whole path fall either side of a corner, and the straight line
/// between them (what the walker follows) cuts the corner by up to a third of the spacing,
/// into the clearance the path kept from the furniture it turns round.
pub fn sample_goals(points: &[Vec3], spacing: f32, end_facing: Option<Vec3>) -> Vec<Goal> {
    let total = length(points);
    if total < 1e-3 {
        let tangent = end_facing.unwrap_or(Vec3::Z);
        return vec![Goal { position: *points.last().unwrap_or(&Vec3::ZERO), tangent }];
    }
    // Arc lengths of the goals: each stretch between corners evenly divided.
    let mut stops = Vec::new();
    let mut from = 0.0;
    for to in corners(points).into_iter().map(|c| c.0).chain(std::iter::once(total)) {
        let n = ((to - from) / spacing.max(0.05)).ceil().max(1.0) as usize;
        stops.extend((1..=n).map(|k| from + (to - from) * k as f32 / n as f32));
        from = to;
    }
    let last = stops.len() - 1;
    stops
        .into_iter()
        .enumerate()
        .map(|(k, s)| {
            let position = point_at(points, s);
            let ahead = point_at(points, (s + 0.5).min(total));
            let behind = point_at(points, (s - 0.5).max(0.0));
            let mut tangent = horizontal(ahead - behind);
            if k == last
                && let Some(f) = end_facing
            {
                tangent = horizontal(f);
            }
            Goal { position, tangent }
        })
        .collect()
}

/// Turns sharper than this (radians, 20°) get a goal of their own.
pub const CORNER_ANGLE: f32 = 0.35;

/// Segments shorter than this (metres) are part of the corner they join: string pulling
/// rounds a turn into a few short segments, each turning a little.
const CORNER_SEGMENT: f32 = 0.3;

/// The places where the path turns by more than [`CORNER_ANGLE`]: (arc length, turn angle).
/// A run of interior points joined by short segments is one corner, at its middle, turning
/// from the segment before the run to the one after it.
fn corners(points: &[Vec3]) -> Vec<(f32, f32)> {
    let mut arc = vec![0.0];
    for w in points.windows(2) {
        arc.push(arc[arc.len() - 1] + w[0].distance(w[1]));
    }
    let mut out = Vec::new();
    let mut i = 1;
    while i + 1 < points.len() {
        // The run i..=j: consecutive interior points joined by short segments.
        let mut j = i;
        while j + 2 < points.len() && points[j].distance(points[j + 1]) < CORNER_SEGMENT {
            j += 1;
        }
        let (before, after) =
            (horizontal(points[i] - points[i - 1]), horizontal(points[j + 1] - points[j]));
        let angle = before.angle_between(after);
        if angle > CORNER_ANGLE {
            out.push((0.5 * (arc[i] + arc[j]), angle));
        }
        i = j + 1;
    }
    out
}

fn horizontal(v: Vec3) -> Vec3 {
    Vec3::new(v.x, 0.0, v.z).normalize_or(Vec3::Z)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn p(x: f32, z: f32) -> Vec3 {
        Vec3::new(x, 0.0, z)
    }

    #[test]
    fn a_goal_stands_on_each_corner_of_the_path() {
        // 2.4 m along +Z, then 2.6 m along +X: goals evenly spaced along the whole path (1 m)
        // would fall 0.4 m before and 0.6 m after the corner.
        let goals = sample_goals(&[p(0.0, 0.0), p(0.0, 2.4), p(2.6, 2.4)], 1.0, None);
        assert_eq!(goals.len(), 6, "three on each side, the corner being one");
        assert!(goals[2].position.distance(p(0.0, 2.4)) < 1e-5, "{goals:?}");
        assert!(
            goals.last().unwrap().position.distance(p(2.6, 2.4)) < 1e-5,
            "the last goal is the end"
        );
        let mut prev = p(0.0, 0.0);
        for g in &goals {
            assert!(g.position.distance(prev) <= 1.0 + 1e-5, "at most the spacing apart");
            prev = g.position;
        }
    }

    #[test]
    fn a_corner_rounded_into_short_segments_is_one_corner() {
        // A 90° turn in three short segments, each under the corner angle on its own side.
        let pts = [p(0.0, 0.0), p(0.0, 2.0), p(0.1, 2.15), p(0.25, 2.25), p(2.5, 2.25)];
        let c = corners(&pts);
        assert_eq!(c.len(), 1, "{c:?}");
        assert!((c[0].1 - std::f32::consts::FRAC_PI_2).abs() < 1e-3);
        let goals = sample_goals(&pts, 1.0, None);
        let mid = point_at(&pts, c[0].0);
        assert!(goals.iter().any(|g| g.position.distance(mid) < 1e-5), "{goals:?}");
    }

    #[test]
    fn a_straight_path_keeps_its_even_goals() {
        let goals = sample_goals(&[p(0.0, 0.0), p(0.0, 1.5), p(0.0, 3.0)], 1.0, None);
        let z: Vec<f32> = goals.iter().map(|g| g.position.z).collect();
        assert_eq!(z, vec![1.0, 2.0, 3.0]);
    }
}
