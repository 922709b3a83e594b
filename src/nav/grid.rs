//! The walkable floor as an occupancy grid: geometry between `SLAB_LOW` and `SLAB_HIGH` above
//! the floor is an obstacle; a cell is walkable when it has floor under it and the body's
//! radius of clearance around it (exact Euclidean distance transform).

use crate::scene::Scene;
use crate::scene::surfaces::{SLAB_HIGH, SLAB_LOW};
use glam::{Vec2, Vec3};

#[derive(Clone, Copy, Debug)]
pub struct NavConfig {
    /// Cell size, metres.
    pub cell: f32,
    /// Half the body's width at the shoulders: the clearance every path point keeps.
    pub body_radius: f32,
    /// Distance between goals sampled along a path (the engine walks goal to goal).
    pub goal_spacing: f32,
    /// The clearance a path keeps where there is room for it: a walker's hands swing out past
    /// its shoulders, and it rounds corners. Narrow passages still pass at `body_radius`.
    pub comfort_clearance: f32,
    /// The clearance a walk's two ends get where a few centimetres of moving buys it
    /// ([`crate::nav::search::standing_spot`]): the shoulders keep `body_radius`, but the hands
    /// hang and swing past them. Over the Bandai walking clips the joint farthest across the
    /// heading is 0.30 m out in half the frames (`lab/src/bin/body_extent.rs`); walks started or
    /// ended in the tightest free cells (0.22–0.28 m) put a hand or an ankle into the wall
    /// beside them. Passages keep `body_radius`: raising it closes doors of the small house.
    pub standing_clearance: f32,
}

impl Default for NavConfig {
    fn default() -> Self {
        NavConfig {
            cell: 0.05,
            body_radius: 0.22,
            goal_spacing: 1.0,
            comfort_clearance: 0.45,
            standing_clearance: 0.30,
        }
    }
}

pub type Cell = (i32, i32);

#[derive(Clone, Debug)]
pub struct Grid {
    pub config: NavConfig,
    pub origin: Vec2,
    pub nx: i32,
    pub nz: i32,
    pub floor_height: f32,
    /// Cell touched by blocking geometry.
    pub blocked: Vec<bool>,
    /// Floor under the cell.
    pub floor: Vec<bool>,
    /// Distance (metres) from the cell centre to the nearest blocked cell centre.
    pub clearance: Vec<f32>,
    /// Which object blocks each blocked cell (the lowest there), for "what is in the way".
    pub owner: Vec<u32>,
    /// Lowest and highest point of the blocking geometry over each blocked cell (of the
    /// clipped triangles that touch it: an over-estimate), to tell a knee under a table top
    /// from a knee inside a chair.
    pub extent: Vec<[f32; 2]>,
}

const NO_OWNER: u32 = u32::MAX;

impl Grid {
    pub fn build(scene: &Scene, config: NavConfig) -> Grid {
        let margin = 0.5;
        let origin = Vec2::new(scene.bounds.min.x - margin, scene.bounds.min.z - margin);
        let nx = (((scene.bounds.max.x - scene.bounds.min.x + 2.0 * margin) / config.cell).ceil()
            as i32)
            .clamp(1, 4000);
        let nz = (((scene.bounds.max.z - scene.bounds.min.z + 2.0 * margin) / config.cell).ceil()
            as i32)
            .clamp(1, 4000);
        let n = (nx * nz) as usize;
        let mut g = Grid {
            config,
            origin,
            nx,
            nz,
            floor_height: scene.floor_height,
            blocked: vec![false; n],
            floor: vec![false; n],
            clearance: vec![0.0; n],
            owner: vec![NO_OWNER; n],
            extent: vec![[f32::INFINITY, f32::NEG_INFINITY]; n],
        };
        let lo = scene.floor_height + SLAB_LOW;
        let hi = scene.floor_height + SLAB_HIGH;
        let mut floor_area = 0.0;
        for (oi, o) in scene.objects.iter().enumerate() {
            for t in &o.triangles {
                let n = t.normal();
                if n.y > 0.9 && (t.centroid().y - scene.floor_height).abs() < 0.05 {
                    g.fill_polygon(&t.0, |g, i| g.floor[i] = true);
                    floor_area += t.area();
                }
                if o.passable {
                    continue;
                }
                let poly = t.clip_to_slab(lo, hi);
                if poly.len() >= 3 {
                    let (bottom, top) =
                        poly.iter().fold((f32::INFINITY, f32::NEG_INFINITY), |(a, b), p| {
                            (a.min(p.y), b.max(p.y))
                        });
                    g.fill_polygon(&poly, |g, i| {
                        g.blocked[i] = true;
                        g.extent[i] = [g.extent[i][0].min(bottom), g.extent[i][1].max(top)];
                        // The lowest object is the one a body runs into.
                        let lower = g.owner[i] == NO_OWNER
                            || scene.objects[g.owner[i] as usize].aabb.min.y > o.aabb.min.y;
                        if lower {
                            g.owner[i] = oi as u32;
                        }
                    });
                }
            }
        }
        // A scene without floor geometry (furniture only): the whole area counts as floor.
        let total = (nx * nz) as f32 * config.cell * config.cell;
        if floor_area < 0.05 * total {
            g.floor.iter_mut().for_each(|f| *f = true);
        }
        g.clearance = distance_transform(&g.blocked, nx as usize, nz as usize)
            .into_iter()
            .map(|d2| d2.sqrt() * config.cell)
            .collect();
        g
    }

    pub fn index(&self, c: Cell) -> Option<usize> {
        (c.0 >= 0 && c.1 >= 0 && c.0 < self.nx && c.1 < self.nz)
            .then(|| (c.0 * self.nz + c.1) as usize)
    }

    pub fn cell_of(&self, p: Vec3) -> Cell {
        (
            ((p.x - self.origin.x) / self.config.cell).floor() as i32,
            ((p.z - self.origin.y) / self.config.cell).floor() as i32,
        )
    }

    pub fn center(&self, c: Cell) -> Vec3 {
        Vec3::new(
            self.origin.x + (c.0 as f32 + 0.5) * self.config.cell,
            self.floor_height,
            self.origin.y + (c.1 as f32 + 0.5) * self.config.cell,
        )
    }

    /// The clearance a free cell must have so that every point inside it keeps `body_radius`
    /// from any geometry in the blocked cells (both cells' half-diagonals are subtracted).
    fn required_clearance(&self) -> f32 {
        self.config.body_radius + self.config.cell * std::f32::consts::SQRT_2
    }

    /// Whether `p` is inside blocking geometry, as far as the grid can tell: over a blocked
    /// cell and within the height of what blocks it.
    pub fn is_inside(&self, p: Vec3) -> bool {
        self.index(self.cell_of(p)).is_some_and(|i| {
            self.blocked[i] && p.y >= self.extent[i][0] && p.y <= self.extent[i][1]
        })
    }

    pub fn is_free(&self, c: Cell) -> bool {
        self.index(c)
            .is_some_and(|i| self.floor[i] && self.clearance[i] >= self.required_clearance())
    }

    /// Lower bound of the distance from `p` to blocking geometry.
    pub fn clearance_at(&self, p: Vec3) -> f32 {
        self.clearance_of(self.cell_of(p))
    }

    /// Lower bound of the distance from any point of cell `c` to blocking geometry.
    pub fn clearance_of(&self, c: Cell) -> f32 {
        self.index(c)
            .map_or(0.0, |i| self.clearance[i] - self.config.cell * std::f32::consts::SQRT_2)
    }

    /// The object blocking the cell nearest to `p` within `radius`, if any.
    pub fn blocker_near(&self, p: Vec3, radius: f32) -> Option<usize> {
        let c = self.cell_of(p);
        let r = (radius / self.config.cell).ceil() as i32;
        let mut best: Option<(i32, u32)> = None;
        for di in -r..=r {
            for dj in -r..=r {
                if let Some(i) = self.index((c.0 + di, c.1 + dj))
                    && self.owner[i] != NO_OWNER
                {
                    let d = di * di + dj * dj;
                    if best.is_none_or(|b| d < b.0) {
                        best = Some((d, self.owner[i]));
                    }
                }
            }
        }
        best.map(|b| b.1 as usize)
    }

    /// Mark the cells a polygon (in 3-D, projected on the floor) covers: cells whose centre is
    /// inside, plus every cell its edges pass through, so that thin walls seen edge-on count.
    fn fill_polygon(&mut self, poly: &[Vec3], mut mark: impl FnMut(&mut Grid, usize)) {
        let pts: Vec<Vec2> =
            poly.iter().map(|p| (Vec2::new(p.x, p.z) - self.origin) / self.config.cell).collect();
        let (mut lo, mut hi) = (Vec2::splat(f32::INFINITY), Vec2::splat(f32::NEG_INFINITY));
        for p in &pts {
            lo = lo.min(*p);
            hi = hi.max(*p);
        }
        let (i0, i1) = ((lo.x.floor() as i32).max(0), (hi.x.floor() as i32).min(self.nx - 1));
        let (j0, j1) = ((lo.y.floor() as i32).max(0), (hi.y.floor() as i32).min(self.nz - 1));
        if i0 > i1 || j0 > j1 {
            return;
        }
        for k in 1..pts.len().saturating_sub(1) {
            let tri = [pts[0], pts[k], pts[k + 1]];
            for i in i0..=i1 {
                for j in j0..=j1 {
                    let c = Vec2::new(i as f32 + 0.5, j as f32 + 0.5);
                    if crate::scene::geometry::point_in_triangle_2d(c, tri) {
                        let idx = (i * self.nz + j) as usize;
                        mark(self, idx);
                    }
                }
            }
        }
        for k in 0..pts.len() {
            let (a, b) = (pts[k], pts[(k + 1) % pts.len()]);
            let steps = ((b - a).length() * 2.0).ceil().max(1.0) as i32;
            for s in 0..=steps {
                let p = a + (b - a) * (s as f32 / steps as f32);
                if let Some(idx) = self.index((p.x.floor() as i32, p.y.floor() as i32)) {
                    mark(self, idx);
                }
            }
        }
    }

    /// Walkable cells, for tests and listings.
    pub fn free_cells(&self) -> impl Iterator<Item = Cell> + '_ {
        (0..self.nx)
            .flat_map(move |i| (0..self.nz).map(move |j| (i, j)))
            .filter(|c| self.is_free(*c))
    }
}

/// Squared Euclidean distance (in cells) from every cell to the nearest `true` cell
/// (Felzenszwalb & Huttenlocher's separable transform).
fn distance_transform(blocked: &[bool], nx: usize, nz: usize) -> Vec<f32> {
    let inf = 1e12f32;
    let mut d: Vec<f32> = blocked.iter().map(|&b| if b { 0.0 } else { inf }).collect();
    let mut f = vec![0.0f32; nx.max(nz)];
    let mut out = vec![0.0f32; nx.max(nz)];
    // Along z (contiguous), then along x.
    for i in 0..nx {
        for j in 0..nz {
            f[j] = d[i * nz + j];
        }
        dt_1d(&f[..nz], &mut out[..nz]);
        for j in 0..nz {
            d[i * nz + j] = out[j];
        }
    }
    for j in 0..nz {
        for i in 0..nx {
            f[i] = d[i * nz + j];
        }
        dt_1d(&f[..nx], &mut out[..nx]);
        for i in 0..nx {
            d[i * nz + j] = out[i];
        }
    }
    d
}

fn dt_1d(f: &[f32], out: &mut [f32]) {
    // Lower envelope of the parabolas rooted at finite samples; infinite samples root none.
    let n = f.len();
    let mut v: Vec<usize> = Vec::with_capacity(n);
    let mut z: Vec<f64> = Vec::with_capacity(n + 1);
    for q in 0..n {
        if f[q] >= 1e11 {
            continue;
        }
        let fq = f[q] as f64 + (q * q) as f64;
        loop {
            let Some(&p) = v.last() else {
                v.push(q);
                z.push(f64::NEG_INFINITY);
                break;
            };
            let s = (fq - (f[p] as f64 + (p * p) as f64)) / (2.0 * (q as f64 - p as f64));
            if s <= *z.last().unwrap() {
                v.pop();
                z.pop();
                continue;
            }
            v.push(q);
            z.push(s);
            break;
        }
    }
    if v.is_empty() {
        out.iter_mut().for_each(|o| *o = 1e12);
        return;
    }
    let mut k = 0;
    for (q, o) in out.iter_mut().enumerate() {
        while k + 1 < v.len() && z[k + 1] < q as f64 {
            k += 1;
        }
        let p = v[k];
        *o = ((q as f64 - p as f64).powi(2) + f[p] as f64) as f32;
    }
}
