//! A* over the walkable grid (pathfinding crate), to a point or to the surroundings of any of
//! several objects (one search finds the nearest reachable instance of a category).

use super::grid::{Cell, Grid};
use crate::scene::Scene;
use glam::{Vec2, Vec3};

const STRAIGHT: u32 = 100;
const DIAGONAL: u32 = 141;

/// Extra cost of a step through a cell with no clearance to spare, as a multiple of its length.
/// A path then keeps to the middle of a passage and away from furniture where it can, at up
/// to this factor of detour per metre of closeness avoided.
const CRAMPED_COST: f32 = 2.0;

/// How far a cell falls short of the comfortable clearance: 0 with room to spare, 1 at the
/// body's radius.
fn cramped(grid: &Grid, c: Cell) -> f32 {
    let (comfort, least) = (grid.config.comfort_clearance, grid.config.body_radius);
    if comfort <= least {
        return 0.0;
    }
    ((comfort - grid.clearance_of(c)) / (comfort - least)).clamp(0.0, 1.0)
}

#[derive(Clone, Debug)]
pub enum Destination {
    Point(Vec3),
    /// The walkable place nearest to a point, within a radius (where an action's standing
    /// point is under a table, the walk ends beside it and the transition does the rest).
    Around(Vec3, f32),
    /// Any place within `reach` of one of these objects' footprints.
    NearObjects {
        objects: Vec<usize>,
        reach: f32,
    },
}

#[derive(Clone, Debug, PartialEq)]
pub enum NavError {
    /// Nothing walkable within reach of the start (it is inside furniture or off the floor).
    StartBlocked { at: Vec3 },
    /// The destination point is inside furniture, too close to it, or off the floor.
    DestinationBlocked { at: Vec3, blocker: Option<usize> },
    /// No obstacle-free way between the two.
    NoPath { from: Vec3 },
}

/// A grid path: cells from start to end, and which object was reached (for `NearObjects`).
pub struct CellPath {
    pub cells: Vec<Cell>,
    pub reached: Option<usize>,
}

/// The free cell nearest to `p` within `radius` metres.
pub fn nearest_free(grid: &Grid, p: Vec3, radius: f32) -> Option<Cell> {
    let c = grid.cell_of(p);
    if grid.is_free(c) {
        return Some(c);
    }
    let r = (radius / grid.config.cell).ceil() as i32;
    let mut best: Option<(f32, Cell)> = None;
    for di in -r..=r {
        for dj in -r..=r {
            let q = (c.0 + di, c.1 + dj);
            if grid.is_free(q) {
                let d = grid.center(q).distance_squared(p);
                if d <= radius * radius && best.is_none_or(|b| d < b.0) {
                    best = Some((d, q));
                }
            }
        }
    }
    best.map(|b| b.1)
}

/// Farthest a walk's end or start is moved to give the body standing room.
pub const STANDING_NUDGE: f32 = 0.12;

/// Where a body asked to stand at `p` stands: `p` itself where it has the grid's
/// `standing_clearance`, else the nearest point that has it within [`STANDING_NUDGE`], else
/// `p` (a tight spot stays tight rather than move far from where the script said).
pub fn standing_spot(grid: &Grid, p: Vec3) -> Vec3 {
    let need = grid.config.standing_clearance;
    if grid.clearance_at(p) >= need {
        return p;
    }
    let c = grid.cell_of(p);
    let r = (STANDING_NUDGE / grid.config.cell).ceil() as i32;
    let mut best: Option<(f32, Vec3)> = None;
    for di in -r..=r {
        for dj in -r..=r {
            let q = (c.0 + di, c.1 + dj);
            if grid.is_free(q) && grid.clearance_of(q) >= need {
                let at = grid.center(q).with_y(p.y);
                let d = at.distance(p);
                if d <= STANDING_NUDGE && best.is_none_or(|b| d < b.0) {
                    best = Some((d, at));
                }
            }
        }
    }
    best.map_or(p, |b| b.1)
}

pub fn search(
    grid: &Grid,
    scene: &Scene,
    from: Vec3,
    to: &Destination,
) -> Result<CellPath, NavError> {
    let start = nearest_free(grid, from, 1.0).ok_or(NavError::StartBlocked { at: from })?;
    let cell = grid.config.cell;
    let cost_per_metre = STRAIGHT as f32 / cell;
    match to {
        Destination::Point(p) | Destination::Around(p, _) => {
            let radius = if let Destination::Around(_, r) = to { *r } else { 0.5 };
            let goal = nearest_free(grid, *p, radius).ok_or(NavError::DestinationBlocked {
                at: *p,
                blocker: grid.blocker_near(*p, 0.6),
            })?;
            let goal_c = grid.center(goal);
            let result = pathfinding::directed::astar::astar(
                &start,
                |c| neighbours(grid, *c),
                |c| (grid.center(*c).distance(goal_c) * cost_per_metre * 0.999) as u32,
                |c| *c == goal,
            );
            result
                .map(|(cells, _)| CellPath { cells, reached: None })
                .ok_or(NavError::NoPath { from })
        }
        Destination::NearObjects { objects, reach } => {
            // Goal cells: free cells within `reach` of an object's real footprint.
            let mut goals: std::collections::HashMap<Cell, usize> = Default::default();
            for &o in objects {
                let b = scene.objects[o].aabb;
                let lo = grid.cell_of(Vec3::new(b.min.x - reach, 0.0, b.min.z - reach));
                let hi = grid.cell_of(Vec3::new(b.max.x + reach, 0.0, b.max.z + reach));
                for i in lo.0..=hi.0 {
                    for j in lo.1..=hi.1 {
                        let c = (i, j);
                        if grid.is_free(c) && scene.distance_to_object(o, grid.center(c)) <= *reach
                        {
                            goals.entry(c).or_insert(o);
                        }
                    }
                }
            }
            if goals.is_empty() {
                return Err(NavError::DestinationBlocked {
                    at: scene.objects[objects[0]].aabb.center(),
                    blocker: None,
                });
            }
            let rects: Vec<(Vec2, Vec2)> = objects
                .iter()
                .map(|&o| {
                    let b = scene.objects[o].aabb;
                    (Vec2::new(b.min.x, b.min.z), Vec2::new(b.max.x, b.max.z))
                })
                .collect();
            let h = |c: &Cell| {
                let p = grid.center(*c);
                let p = Vec2::new(p.x, p.z);
                let d = rects
                    .iter()
                    .map(|(lo, hi)| (p.clamp(*lo, *hi) - p).length() - reach)
                    .fold(f32::INFINITY, f32::min)
                    .max(0.0);
                (d * cost_per_metre * 0.999) as u32
            };
            let result = pathfinding::directed::astar::astar(
                &start,
                |c| neighbours(grid, *c),
                h,
                |c| goals.contains_key(c),
            );
            let (cells, _) = result.ok_or(NavError::NoPath { from })?;
            let reached = cells.last().and_then(|c| goals.get(c)).copied();
            Ok(CellPath { cells, reached })
        }
    }
}

fn neighbours(grid: &Grid, c: Cell) -> impl Iterator<Item = (Cell, u32)> + '_ {
    const STEPS: [(i32, i32); 8] =
        [(1, 0), (-1, 0), (0, 1), (0, -1), (1, 1), (1, -1), (-1, 1), (-1, -1)];
    STEPS.into_iter().filter_map(move |(di, dj)| {
        let n = (c.0 + di, c.1 + dj);
        if !grid.is_free(n) {
            return None;
        }
        let step = if di != 0 && dj != 0 {
            // No corner cutting between two blocked cells.
            if !grid.is_free((c.0 + di, c.1)) || !grid.is_free((c.0, c.1 + dj)) {
                return None;
            }
            DIAGONAL
        } else {
            STRAIGHT
        };
        Some((n, step + (step as f32 * CRAMPED_COST * cramped(grid, n)) as u32))
    })
}
