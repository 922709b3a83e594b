//! Geometric queries on scene objects: the floor, seats, top surfaces, the face of an object
//! toward a point. These are the measurements the standard library's heuristics are written
//! against; each one is computed from the mesh, not from the bounding box, where it matters.

use super::geometry::{Aabb, Triangle, closest_point_in_triangle_2d};
use super::{Scene, SceneObject};
use glam::{Vec2, Vec3};

/// A triangle counts as horizontal and facing up when its normal is within ~18° of +Y.
const UP_DOT: f32 = 0.95;
/// The band of heights (above the floor) whose geometry blocks a walking body.
pub const SLAB_LOW: f32 = 0.1;
pub const SLAB_HIGH: f32 = 1.75;
/// Seats: a horizontal surface in this height range, at least this big.
pub const SEAT_MIN_HEIGHT: f32 = 0.3;
pub const SEAT_MAX_HEIGHT: f32 = 0.8;
pub const SEAT_MIN_AREA: f32 = 0.08;

/// The floor height: the top of an object called floor if there is one, otherwise the lowest
/// height holding a large share of the scene's upward-facing area.
pub fn floor_height(objects: &[SceneObject], bounds: &Aabb) -> f32 {
    let floors: Vec<&SceneObject> =
        objects.iter().filter(|o| o.category.contains("floor")).collect();
    let candidates: Vec<&SceneObject> =
        if floors.is_empty() { objects.iter().collect() } else { floors };
    let bin = 0.02;
    let mut bins: std::collections::BTreeMap<i32, (f32, f32)> = Default::default();
    for o in &candidates {
        for t in &o.triangles {
            if t.normal().y < UP_DOT {
                continue;
            }
            let y = t.centroid().y;
            let e = bins.entry((y / bin).floor() as i32).or_insert((0.0, 0.0));
            e.0 += t.area();
            e.1 += t.area() * y;
        }
    }
    let max_area = bins.values().map(|b| b.0).fold(0.0, f32::max);
    if max_area <= 0.0 {
        return bounds.min.y;
    }
    bins.values().find(|b| b.0 >= 0.25 * max_area).map(|b| b.1 / b.0).unwrap_or(bounds.min.y)
}

/// A hint when the geometry looks like it has the other up axis: floors and table tops are
/// horizontal, so the true up axis carries most of the area of axis-facing triangles.
pub fn up_axis_warning(scene: &Scene) -> Option<String> {
    let mut facing = Vec3::ZERO;
    for o in &scene.objects {
        for t in &o.triangles {
            let n = t.normal().abs();
            let a = t.area();
            if n.y > UP_DOT {
                facing.y += a;
            }
            if n.z > UP_DOT {
                facing.z += a;
            }
        }
    }
    // In world terms, +Y is what we took as up; +Z is the other candidate (the file's Y or Z).
    if facing.z > 1.5 * facing.y && facing.z > 1.0 {
        let other = match scene.up.axis {
            super::UpAxis::Y => "z",
            super::UpAxis::Z => "y",
        };
        let how = if scene.up.explicit { "as asked" } else { "by default" };
        Some(format!(
            "the scene is read with up = {} ({how}), but its geometry looks {other}-up: \
             {:.0} m² of it faces along {other}, {:.0} m² along {}",
            scene.up.axis, facing.z, facing.y, scene.up.axis
        ))
    } else {
        None
    }
}

/// One blocking triangle on the floor plane, with its bounds for quick rejection.
#[derive(Clone, Copy, Debug)]
pub struct FootprintTriangle {
    pub xz: [Vec2; 3],
    pub min: Vec2,
    pub max: Vec2,
}

/// The object's triangles inside the walking slab (or all of them, for objects wholly above or
/// below it: a carpet, a ceiling lamp), projected on the floor: what a body can bump into.
pub fn footprint(o: &SceneObject, floor: f32) -> Vec<FootprintTriangle> {
    let lo = floor + SLAB_LOW;
    let hi = floor + SLAB_HIGH;
    let inside: Vec<&Triangle> =
        o.triangles.iter().filter(|t| t.max_y() >= lo && t.min_y() <= hi).collect();
    let chosen: Vec<&Triangle> =
        if inside.is_empty() { o.triangles.iter().collect() } else { inside };
    chosen
        .into_iter()
        .map(|t| {
            let xz = t.xz();
            FootprintTriangle {
                xz,
                min: xz[0].min(xz[1]).min(xz[2]),
                max: xz[0].max(xz[1]).max(xz[2]),
            }
        })
        .collect()
}

/// The point of the object's footprint nearest to `p`, at floor height.
pub fn nearest_footprint_point(scene: &Scene, object: usize, p: Vec3) -> Vec3 {
    let o = &scene.objects[object];
    let q = Vec2::new(p.x, p.z);
    let mut best = Vec2::new(o.aabb.center().x, o.aabb.center().z);
    let mut best_d = f32::INFINITY;
    for t in &o.footprint {
        // Distance to the triangle's bounds is a lower bound of the distance to it.
        let d_box = (t.min - q).max(q - t.max).max(Vec2::ZERO).length_squared();
        if d_box >= best_d {
            continue;
        }
        let c = closest_point_in_triangle_2d(q, t.xz);
        let d = c.distance_squared(q);
        if d < best_d {
            best_d = d;
            best = c;
            if d == 0.0 {
                break;
            }
        }
    }
    Vec3::new(best.x, scene.floor_height, best.y)
}

/// An oriented box on the floor plane, from the principal axes of a point set.
#[derive(Clone, Copy, Debug)]
pub struct FloorBox {
    pub centre: Vec2,
    pub axes: [Vec2; 2],
    pub half: [f32; 2],
}

impl FloorBox {
    /// The smallest-area rectangle around the points, its orientation searched in half-degree
    /// steps (principal axes would tilt an L-shaped sofa by 45°).
    pub fn of_points(pts: &[Vec2]) -> FloorBox {
        let mut best: Option<(f32, FloorBox)> = None;
        for step in 0..180 {
            let angle = (step as f32 * 0.5).to_radians();
            let u = Vec2::new(angle.cos(), angle.sin());
            let v = u.perp();
            let (mut lo, mut hi) = (Vec2::splat(f32::INFINITY), Vec2::splat(f32::NEG_INFINITY));
            for p in pts {
                let q = Vec2::new(p.dot(u), p.dot(v));
                lo = lo.min(q);
                hi = hi.max(q);
            }
            let area = (hi.x - lo.x) * (hi.y - lo.y);
            // Ties (squares, circles) keep the first, axis-aligned, orientation.
            if best.as_ref().is_none_or(|b| area < b.0 * 0.999) {
                let mid = (lo + hi) * 0.5;
                let b = FloorBox {
                    centre: u * mid.x + v * mid.y,
                    axes: [u, v],
                    half: [(hi.x - lo.x) * 0.5, (hi.y - lo.y) * 0.5],
                };
                best = Some((area, b));
            }
        }
        best.map(|b| b.1).unwrap_or(FloorBox {
            centre: Vec2::ZERO,
            axes: [Vec2::X, Vec2::Y],
            half: [0.0, 0.0],
        })
    }

    /// The side that `p` is most clearly outside of: its outward normal and which axis it is on.
    pub fn side_toward(&self, p: Vec2) -> (Vec2, usize) {
        let f = p - self.centre;
        let mut best = (f32::NEG_INFINITY, Vec2::X, 0usize);
        for (k, axis) in self.axes.iter().enumerate() {
            for sign in [1.0f32, -1.0] {
                let n = *axis * sign;
                let score = f.dot(n) / self.half[k].max(0.05);
                if score > best.0 {
                    best = (score, n, k);
                }
            }
        }
        (best.1, best.2)
    }
}

/// The object's footprint as an oriented box.
pub fn footprint_box(o: &SceneObject) -> FloorBox {
    let pts: Vec<Vec2> = o.triangles.iter().flat_map(|t| t.xz()).collect();
    FloorBox::of_points(&pts)
}

/// The point at height `h` on the side of the object that faces `from`, in front of `from`,
/// and that side's outward horizontal normal. The side is a face of the footprint's oriented
/// box (furniture is box-like; one panel edge must not turn the whole shelf); the point is
/// pushed in to the real surface when the mesh is recessed there (an open shelf).
pub fn face_at_height(scene: &Scene, object: usize, from: Vec3, h: f32) -> (Vec3, Vec3) {
    let o = &scene.objects[object];
    let y = scene.floor_height + h;
    let b = footprint_box(o);
    let (n, k) = b.side_toward(Vec2::new(from.x, from.z));
    let along = b.axes[1 - k];
    let margin = (b.half[1 - k] - 0.1).max(0.0);
    let t = (Vec2::new(from.x, from.z) - b.centre).dot(along).clamp(-margin, margin);
    let on_face = b.centre + n * b.half[k] + along * t;
    // Recessed mesh: cast back into the object from in front of the face.
    let origin = Vec3::new(on_face.x + n.x * 0.3, y, on_face.y + n.y * 0.3);
    let dir = Vec3::new(-n.x, 0.0, -n.y);
    let hit =
        o.triangles.iter().filter_map(|tr| tr.ray_hit(origin, dir)).fold(f32::INFINITY, f32::min);
    let depth = if hit.is_finite() { (hit - 0.3).clamp(0.0, 0.35) } else { 0.0 };
    let p = on_face - n * depth;
    (Vec3::new(p.x, y, p.y), Vec3::new(n.x, 0.0, n.y))
}

/// A horizontal surface of an object: its height above the floor and its triangles.
#[derive(Clone, Debug)]
pub struct Surface {
    pub height: f32,
    pub area: f32,
    pub triangles: Vec<Triangle>,
}

impl Surface {
    /// The point of the surface nearest to `p` (horizontally), at the surface's height.
    pub fn nearest_point(&self, p: Vec3, floor: f32) -> Vec3 {
        let q = Vec2::new(p.x, p.z);
        let mut best = q;
        let mut best_d = f32::INFINITY;
        for t in &self.triangles {
            let c = closest_point_in_triangle_2d(q, t.xz());
            let d = c.distance_squared(q);
            if d < best_d {
                best_d = d;
                best = c;
            }
        }
        Vec3::new(best.x, floor + self.height, best.y)
    }

    pub fn contains_xz(&self, p: Vec2) -> bool {
        self.triangles.iter().any(|t| super::geometry::point_in_triangle_2d(p, t.xz()))
    }
}

/// Upward-facing surfaces of an object: its up-facing triangles clustered by height (a gap of
/// more than 4 cm starts a new surface, so a seat made of cushions at 0.48 and 0.51 m is one
/// seat), largest first.
pub fn horizontal_surfaces(scene: &Scene, object: usize) -> Vec<Surface> {
    let o = &scene.objects[object];
    let mut tris: Vec<(f32, Triangle)> = o
        .triangles
        .iter()
        .filter(|t| t.normal().y >= UP_DOT && t.area() >= 1e-6)
        .map(|t| (t.centroid().y - scene.floor_height, *t))
        .collect();
    tris.sort_by(|a, b| a.0.total_cmp(&b.0));
    let mut out: Vec<Surface> = Vec::new();
    let mut last_h = f32::NEG_INFINITY;
    for (h, t) in tris {
        if h - last_h > 0.04 || out.is_empty() {
            out.push(Surface { height: 0.0, area: 0.0, triangles: Vec::new() });
        }
        last_h = h;
        let s = out.last_mut().unwrap();
        s.height += h * t.area();
        s.area += t.area();
        s.triangles.push(t);
    }
    for s in &mut out {
        s.height /= s.area;
    }
    out.sort_by(|a, b| b.area.total_cmp(&a.area));
    out
}

/// The largest horizontal surface of the object within a height range above the floor.
pub fn surface_in_range(
    scene: &Scene,
    object: usize,
    lo: f32,
    hi: f32,
    min_area: f32,
) -> Option<Surface> {
    horizontal_surfaces(scene, object)
        .into_iter()
        .find(|s| s.height >= lo && s.height <= hi && s.area >= min_area)
}

/// The highest horizontal surface with some area (a table top, a shelf top).
pub fn top_surface(scene: &Scene, object: usize) -> Option<Surface> {
    horizontal_surfaces(scene, object)
        .into_iter()
        .filter(|s| s.area >= 0.02)
        .max_by(|a, b| a.height.total_cmp(&b.height))
}

/// Where to sit on an object, seen from an approach point.
#[derive(Clone, Debug)]
pub struct Seat {
    /// Point on the seat surface under the pelvis.
    pub point: Vec3,
    /// Seat height above the floor.
    pub height: f32,
    /// Horizontal unit direction a sitter faces: away from the backrest.
    pub facing: Vec3,
    /// The seat's front edge along `facing`, at floor height.
    pub front: Vec3,
    pub has_backrest: bool,
}

/// Find a seat: the largest horizontal surface at sitting height; on it, the point nearest the
/// approach that keeps some margin from the surface's edges; the backrest is the object's
/// geometry rising above the seat near that point.
pub fn seat(scene: &Scene, object: usize, from: Vec3) -> Option<Seat> {
    let s = surface_in_range(scene, object, SEAT_MIN_HEIGHT, SEAT_MAX_HEIGHT, SEAT_MIN_AREA)?;
    // Candidate points on a 4 cm lattice over the surface, each with its clearance to the edge.
    let mut lo = Vec2::splat(f32::INFINITY);
    let mut hi = Vec2::splat(f32::NEG_INFINITY);
    for t in &s.triangles {
        for v in t.xz() {
            lo = lo.min(v);
            hi = hi.max(v);
        }
    }
    let step = 0.04;
    let nx = (((hi.x - lo.x) / step).ceil() as usize).clamp(1, 150);
    let nz = (((hi.y - lo.y) / step).ceil() as usize).clamp(1, 150);
    let mut inside = vec![false; nx * nz];
    for i in 0..nx {
        for j in 0..nz {
            let p = Vec2::new(lo.x + (i as f32 + 0.5) * step, lo.y + (j as f32 + 0.5) * step);
            inside[i * nz + j] = s.contains_xz(p);
        }
    }
    // Seat surface covered by the object's own geometry less than 0.6 m above it (the part of
    // a cushion box under the back cushions, under an armrest) is not where one sits.
    let floor = scene.floor_height;
    for t in &scene.objects[object].triangles {
        let h = t.min_y() - floor;
        if h <= s.height + 0.03 || h >= s.height + 0.6 {
            continue;
        }
        let xz = t.xz();
        let (tlo, thi) = (xz[0].min(xz[1]).min(xz[2]), xz[0].max(xz[1]).max(xz[2]));
        let i0 = (((tlo.x - lo.x) / step).floor().max(0.0) as usize).min(nx);
        let i1 = (((thi.x - lo.x) / step).ceil().max(0.0) as usize).min(nx);
        let j0 = (((tlo.y - lo.y) / step).floor().max(0.0) as usize).min(nz);
        let j1 = (((thi.y - lo.y) / step).ceil().max(0.0) as usize).min(nz);
        for i in i0..i1 {
            for j in j0..j1 {
                let p = Vec2::new(lo.x + (i as f32 + 0.5) * step, lo.y + (j as f32 + 0.5) * step);
                if super::geometry::point_in_triangle_2d(p, xz) {
                    inside[i * nz + j] = false;
                }
            }
        }
    }
    let clearance = |i: usize, j: usize| -> f32 {
        // Distance to the nearest lattice point outside the surface (or beyond its bounds).
        let mut best = f32::INFINITY;
        let r = 12i64;
        for di in -r..=r {
            for dj in -r..=r {
                let (a, b) = (i as i64 + di, j as i64 + dj);
                let outside = a < 0
                    || b < 0
                    || a >= nx as i64
                    || b >= nz as i64
                    || !inside[a as usize * nz + b as usize];
                if outside {
                    best = best.min(((di * di + dj * dj) as f32).sqrt() * step);
                }
            }
        }
        best.min(r as f32 * step)
    };
    let from2 = Vec2::new(from.x, from.z);
    let mut cands: Vec<(Vec2, f32)> = Vec::new();
    for i in 0..nx {
        for j in 0..nz {
            if inside[i * nz + j] {
                let p = Vec2::new(lo.x + (i as f32 + 0.5) * step, lo.y + (j as f32 + 0.5) * step);
                cands.push((p, clearance(i, j)));
            }
        }
    }
    let max_clear = cands.iter().map(|c| c.1).fold(0.0, f32::max);
    let want = (0.8 * max_clear).min(0.2);
    cands.retain(|c| c.1 >= want - 1e-4);
    cands.sort_by(|a, b| a.0.distance_squared(from2).total_cmp(&b.0.distance_squared(from2)));
    // Try the places nearest the approach first (up to 64, 15 cm apart); take the first with
    // room for the legs in front of it.
    let mut tried: Vec<Vec2> = Vec::new();
    let mut first: Option<Seat> = None;
    for (p, _) in cands {
        if tried.iter().any(|q| q.distance(p) < 0.15) {
            continue;
        }
        if tried.len() >= 64 {
            break;
        }
        tried.push(p);
        let seat = seat_at(scene, object, &s, p, from2);
        if leg_room(scene, object, &seat) {
            return Some(seat);
        }
        first.get_or_insert(seat);
    }
    first
}

/// Facing and front edge for a sitter at `p` on surface `s`.
fn seat_at(scene: &Scene, object: usize, s: &Surface, p: Vec2, from2: Vec2) -> Seat {
    let floor = scene.floor_height;
    // Backrest: the nearest geometry of the object around the sitter's back, found with
    // horizontal rays 0.3 and 0.4 m above the seat (above armrests, below the top of a
    // backrest) in 10° steps.
    let o = &scene.objects[object];
    let mut hits: Vec<(f32, Vec2)> = Vec::new();
    for k in 0..36 {
        let a = k as f32 * std::f32::consts::TAU / 36.0;
        let dir = Vec2::new(a.cos(), a.sin());
        let mut best = f32::INFINITY;
        for lift in [0.3, 0.4] {
            let origin = Vec3::new(p.x, floor + s.height + lift, p.y);
            let d3 = Vec3::new(dir.x, 0.0, dir.y);
            for t in &o.triangles {
                if let Some(d) = t.ray_hit(origin, d3) {
                    best = best.min(d);
                }
            }
        }
        if best < 0.8 {
            hits.push((best, dir));
        }
    }
    let nearest = hits.iter().map(|h| h.0).fold(f32::INFINITY, f32::min);
    let back: Vec2 = hits.iter().filter(|h| h.0 <= nearest + 0.05).map(|h| h.1).sum();
    let seat_box =
        FloorBox::of_points(&s.triangles.iter().flat_map(|t| t.xz()).collect::<Vec<_>>());
    let (facing, has_backrest) = if nearest.is_finite() && back.length() > 1e-3 {
        // Furniture is box-like: square the facing to the seat's sides (a corner between a
        // backrest and an arm would otherwise face diagonally).
        let raw = -back.normalize();
        let square = [seat_box.axes[0], -seat_box.axes[0], seat_box.axes[1], -seat_box.axes[1]]
            .into_iter()
            .max_by(|a, b| a.dot(raw).total_cmp(&b.dot(raw)))
            .unwrap_or(raw);
        (square, true)
    } else {
        // No backrest (stool, bench, bed edge): sit facing out over the seat's edge on the
        // side we came from.
        (seat_box.side_toward(from2).0, false)
    };
    // Walk from the seat point along the facing until we leave the surface: the front edge.
    let mut front = p;
    for k in 1..60 {
        let q = p + facing * (k as f32 * 0.02);
        if !s.contains_xz(q) {
            break;
        }
        front = q;
    }
    Seat {
        point: Vec3::new(p.x, floor + s.height, p.y),
        height: s.height,
        facing: Vec3::new(facing.x, 0.0, facing.y),
        front: Vec3::new(front.x, floor, front.y),
        has_backrest,
    }
}

/// Whether the shins and knees of someone sitting here hit other objects: horizontal rays
/// from the seat point along the facing, every 5 cm from the ankles up to the knees.
fn leg_room(scene: &Scene, object: usize, seat: &Seat) -> bool {
    let reach = seat.point.with_y(0.0).distance(seat.front.with_y(0.0)) + 0.45;
    let mut lifts = Vec::new();
    let mut h = 0.1;
    while h < seat.height - 0.04 {
        lifts.push(h);
        h += 0.05;
    }
    for lift in lifts {
        let origin = Vec3::new(seat.point.x, scene.floor_height + lift, seat.point.z);
        for side in [-0.12f32, 0.12] {
            let o = origin + seat.facing.cross(Vec3::Y) * side;
            for (k, other) in scene.objects.iter().enumerate() {
                if k == object || other.aabb.distance_xz(Vec2::new(o.x, o.z)) > reach {
                    continue;
                }
                if other
                    .triangles
                    .iter()
                    .any(|t| t.ray_hit(o, seat.facing).is_some_and(|d| d < reach))
                {
                    return false;
                }
            }
        }
    }
    true
}
