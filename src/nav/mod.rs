//! Navigation: where a body can walk in a scene, and the obstacle-free route to a place.

pub mod grid;
pub mod path;
pub mod search;

pub use grid::{Grid, NavConfig};
pub use path::{Goal, Route};
pub use search::{Destination, NavError};

use crate::scene::Scene;
use glam::Vec3;

/// A planned walk: the route and which object it ended at.
pub struct Walk {
    pub route: Route,
    pub reached: Option<usize>,
    pub end: Vec3,
}

/// Plan a walk from `from` to `to`, through `via` points in order. A point destination is
/// moved a few centimetres where that gives the body standing room ([`search::standing_spot`]).
pub fn plan_walk(
    grid: &Grid,
    scene: &Scene,
    from: Vec3,
    via: &[Vec3],
    to: &Destination,
    end_facing: impl Fn(Vec3, Option<usize>) -> Option<Vec3>,
) -> Result<Walk, (usize, NavError)> {
    let mut points: Vec<Vec3> = vec![from];
    let mut cur = from;
    for (k, v) in via.iter().enumerate() {
        let cells =
            search::search(grid, scene, cur, &Destination::Point(*v)).map_err(|e| (k, e))?;
        let leg = path::smooth(grid, &cells.cells, cur, *v);
        cur = *leg.last().unwrap_or(v);
        points.extend(leg);
    }
    let roomy;
    let to = match to {
        Destination::Point(p) => {
            roomy = Destination::Point(search::standing_spot(grid, *p));
            &roomy
        }
        other => other,
    };
    let cells = search::search(grid, scene, cur, to).map_err(|e| (via.len(), e))?;
    let target = match to {
        Destination::Point(p) | Destination::Around(p, _) => *p,
        Destination::NearObjects { .. } => {
            cells.cells.last().map(|c| grid.center(*c)).unwrap_or(cur)
        }
    };
    let leg = path::smooth(grid, &cells.cells, cur, target);
    points.extend(leg);
    if points.len() == 1 {
        points.push(points[0]);
    }
    points.dedup_by(|a, b| a.distance(*b) < 1e-4);
    let end = *points.last().unwrap();
    let facing = end_facing(end, cells.reached);
    let goals = path::sample_goals(&points, grid.config.goal_spacing, facing);
    let length = path::length(&points);
    Ok(Walk { route: Route { points, goals, length }, reached: cells.reached, end })
}
