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
    let kept: Vec<f32> = raw.iter().map(|p| grid.clearance_at(*p).min(grid.config.comfort_clearance)).collect();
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

/// Goals every `spacing` metres (evenly redistributed so the last one is the end), each with
/// the path's direction around it (looking half a metre each way, which rounds corners).
/// `end_facing` overrides the last tangent (face the object you walked to).
pub fn sample_goals(points: &[Vec3], spacing: f32, end_facing: Option<Vec3>) -> Vec<Goal> {
    let total = length(points);
    if total < 1e-3 {
        let tangent = end_facing.unwrap_or(Vec3::Z);
        return vec![Goal { position: *points.last().unwrap_or(&Vec3::ZERO), tangent }];
    }
    let n = (total / spacing.max(0.05)).ceil().max(1.0) as usize;
    let step = total / n as f32;
    (1..=n)
        .map(|k| {
            let s = k as f32 * step;
            let position = point_at(points, s);
            let ahead = point_at(points, (s + 0.5).min(total));
            let behind = point_at(points, (s - 0.5).max(0.0));
            let mut tangent = horizontal(ahead - behind);
            if k == n
                && let Some(f) = end_facing {
                    tangent = horizontal(f);
                }
            Goal { position, tangent }
        })
        .collect()
}

fn horizontal(v: Vec3) -> Vec3 {
    Vec3::new(v.x, 0.0, v.z).normalize_or(Vec3::Z)
}
