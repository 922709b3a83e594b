//! Triangle geometry the scene queries need: areas, normals, horizontal projections, rays.
//! Everything is in choreo's world frame (metres, Y up).

use glam::{Vec2, Vec3};

#[derive(Clone, Copy, Debug)]
pub struct Triangle(pub [Vec3; 3]);

impl Triangle {
    pub fn cross(&self) -> Vec3 {
        let [a, b, c] = self.0;
        (b - a).cross(c - a)
    }

    pub fn area(&self) -> f32 {
        0.5 * self.cross().length()
    }

    /// Unit normal; zero for degenerate triangles.
    pub fn normal(&self) -> Vec3 {
        self.cross().normalize_or_zero()
    }

    pub fn centroid(&self) -> Vec3 {
        (self.0[0] + self.0[1] + self.0[2]) / 3.0
    }

    pub fn min_y(&self) -> f32 {
        self.0.iter().map(|v| v.y).fold(f32::INFINITY, f32::min)
    }

    pub fn max_y(&self) -> f32 {
        self.0.iter().map(|v| v.y).fold(f32::NEG_INFINITY, f32::max)
    }

    /// The triangle projected onto the floor plane, as (x, z).
    pub fn xz(&self) -> [Vec2; 3] {
        self.0.map(|v| Vec2::new(v.x, v.z))
    }

    /// The part of the triangle between two heights, as a polygon (Sutherland–Hodgman against
    /// the two horizontal planes). Empty when the triangle lies wholly outside the slab.
    pub fn clip_to_slab(&self, lo: f32, hi: f32) -> Vec<Vec3> {
        let mut poly: Vec<Vec3> = self.0.to_vec();
        poly = clip_plane(&poly, |p| p.y - lo);
        poly = clip_plane(&poly, |p| hi - p.y);
        poly
    }

    /// Ray hit distance (Möller–Trumbore), either side of the triangle.
    pub fn ray_hit(&self, origin: Vec3, dir: Vec3) -> Option<f32> {
        let [a, b, c] = self.0;
        let e1 = b - a;
        let e2 = c - a;
        let p = dir.cross(e2);
        let det = e1.dot(p);
        if det.abs() < 1e-9 {
            return None;
        }
        let inv = 1.0 / det;
        let s = origin - a;
        let u = s.dot(p) * inv;
        if !(0.0..=1.0).contains(&u) {
            return None;
        }
        let q = s.cross(e1);
        let v = dir.dot(q) * inv;
        if v < 0.0 || u + v > 1.0 {
            return None;
        }
        let t = e2.dot(q) * inv;
        (t > 0.0).then_some(t)
    }
}

fn clip_plane(poly: &[Vec3], side: impl Fn(Vec3) -> f32) -> Vec<Vec3> {
    let mut out = Vec::with_capacity(poly.len() + 2);
    for i in 0..poly.len() {
        let a = poly[i];
        let b = poly[(i + 1) % poly.len()];
        let (da, db) = (side(a), side(b));
        if da >= 0.0 {
            out.push(a);
        }
        if (da >= 0.0) != (db >= 0.0) {
            let t = da / (da - db);
            out.push(a + (b - a) * t);
        }
    }
    out
}

/// Closest point to `p` on the 2-D triangle `t` (inside counts as distance 0).
pub fn closest_point_in_triangle_2d(p: Vec2, t: [Vec2; 3]) -> Vec2 {
    if point_in_triangle_2d(p, t) {
        return p;
    }
    let mut best = t[0];
    let mut best_d = f32::INFINITY;
    for i in 0..3 {
        let q = closest_point_on_segment_2d(p, t[i], t[(i + 1) % 3]);
        let d = q.distance_squared(p);
        if d < best_d {
            best_d = d;
            best = q;
        }
    }
    best
}

/// Inside or on the edge. A degenerate triangle (a wall seen edge-on) has no inside: callers
/// measure its edges.
pub fn point_in_triangle_2d(p: Vec2, t: [Vec2; 3]) -> bool {
    if (t[1] - t[0]).perp_dot(t[2] - t[0]).abs() < 1e-10 {
        return false;
    }
    let s = |a: Vec2, b: Vec2| (b - a).perp_dot(p - a);
    let (d0, d1, d2) = (s(t[0], t[1]), s(t[1], t[2]), s(t[2], t[0]));
    let neg = d0 < 0.0 || d1 < 0.0 || d2 < 0.0;
    let pos = d0 > 0.0 || d1 > 0.0 || d2 > 0.0;
    !(neg && pos)
}

pub fn closest_point_on_segment_2d(p: Vec2, a: Vec2, b: Vec2) -> Vec2 {
    let ab = b - a;
    let len2 = ab.length_squared();
    if len2 < 1e-12 {
        return a;
    }
    a + ab * ((p - a).dot(ab) / len2).clamp(0.0, 1.0)
}

/// Axis-aligned box.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Aabb {
    pub min: Vec3,
    pub max: Vec3,
}

impl Aabb {
    pub fn empty() -> Self {
        Aabb { min: Vec3::splat(f32::INFINITY), max: Vec3::splat(f32::NEG_INFINITY) }
    }

    pub fn grow(&mut self, p: Vec3) {
        self.min = self.min.min(p);
        self.max = self.max.max(p);
    }

    pub fn union(&mut self, other: &Aabb) {
        self.min = self.min.min(other.min);
        self.max = self.max.max(other.max);
    }

    pub fn is_empty(&self) -> bool {
        self.min.x > self.max.x
    }

    pub fn center(&self) -> Vec3 {
        (self.min + self.max) * 0.5
    }

    pub fn size(&self) -> Vec3 {
        self.max - self.min
    }

    /// Horizontal distance from a point to the box's footprint (0 inside).
    pub fn distance_xz(&self, p: Vec2) -> f32 {
        let dx = (self.min.x - p.x).max(p.x - self.max.x).max(0.0);
        let dz = (self.min.z - p.y).max(p.y - self.max.z).max(0.0);
        (dx * dx + dz * dz).sqrt()
    }
}
