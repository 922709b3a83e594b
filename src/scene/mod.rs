//! Scenes: OBJ geometry with named objects, in choreo's frame (metres, Y up, floor found), and
//! the geometric questions actions ask of them (where is the seat, which face looks at me).

pub mod embedded;
pub mod geometry;
pub mod load;
pub mod naming;
pub mod sidecar;
pub mod surfaces;

use geometry::{Aabb, Triangle};
use glam::{Vec2, Vec3};
pub use load::UpChoice;
pub use sidecar::UpAxis;

#[derive(Debug, thiserror::Error)]
pub enum SceneError {
    #[error("cannot read scene `{path}`: {message}")]
    Io { path: String, message: String },
    #[error("scene `{path}`: {message}")]
    Invalid { path: String, message: String },
    #[error("scene sidecar `{path}`: {message}")]
    Sidecar { path: String, message: String },
}

#[derive(Clone, Debug)]
pub struct SceneObject {
    /// The name scripts use: the OBJ object name, or its sidecar rename.
    pub instance: String,
    /// The name in the OBJ file.
    pub file_name: String,
    pub category: String,
    pub triangles: Vec<Triangle>,
    pub aabb: Aabb,
    /// What a walking body can bump into, projected on the floor (filled in by `Scene::new`).
    pub footprint: Vec<surfaces::FootprintTriangle>,
    /// Named, but not an obstacle (an open door).
    pub passable: bool,
}

#[derive(Clone, Debug)]
pub struct Scene {
    pub name: String,
    pub up: UpChoice,
    pub objects: Vec<SceneObject>,
    pub floor_height: f32,
    pub bounds: Aabb,
    /// Default start point from the sidecar, in the file's horizontal coordinates.
    pub default_start: Option<(f32, f32)>,
    /// Things worth telling the user that do not stop loading (a suspicious up axis).
    pub warnings: Vec<String>,
}

impl Scene {
    fn new(
        name: String,
        up: UpChoice,
        objects: Vec<SceneObject>,
        default_start: Option<(f32, f32)>,
    ) -> Result<Scene, SceneError> {
        let mut bounds = Aabb::empty();
        for o in &objects {
            bounds.union(&o.aabb);
        }
        let floor_height = surfaces::floor_height(&objects, &bounds);
        let mut objects = objects;
        for o in &mut objects {
            o.footprint = surfaces::footprint(o, floor_height);
        }
        let mut scene =
            Scene { name, up, objects, floor_height, bounds, default_start, warnings: Vec::new() };
        if let Some(w) = surfaces::up_axis_warning(&scene) {
            scene.warnings.push(w);
        }
        Ok(scene)
    }

    /// A horizontal point in the scene file's own coordinates → a world point on the floor.
    pub fn floor_point(&self, a: f32, b: f32) -> Vec3 {
        // Script points are metres along the file's own axes (a sidecar `scale` was applied
        // to the geometry at load).
        match self.up.axis {
            UpAxis::Y => Vec3::new(a, self.floor_height, b),
            UpAxis::Z => Vec3::new(a, self.floor_height, -b),
        }
    }

    /// A horizontal direction in the file's coordinates → a world direction.
    pub fn floor_direction(&self, a: f32, b: f32) -> Vec3 {
        match self.up.axis {
            UpAxis::Y => Vec3::new(a, 0.0, b),
            UpAxis::Z => Vec3::new(a, 0.0, -b),
        }
    }

    /// World point → the file's own coordinates (for messages: users think in those).
    pub fn to_file(&self, p: Vec3) -> Vec3 {
        match self.up.axis {
            UpAxis::Y => p,
            UpAxis::Z => Vec3::new(p.x, -p.z, p.y),
        }
    }

    /// World floor point → "(x, y)" in the file's horizontal coordinates.
    pub fn describe_floor_point(&self, p: Vec3) -> String {
        let f = self.to_file(p);
        match self.up.axis {
            UpAxis::Y => format!("({:.2}, {:.2})", f.x, f.z),
            UpAxis::Z => format!("({:.2}, {:.2})", f.x, f.y),
        }
    }

    pub fn object(&self, instance: &str) -> Option<usize> {
        self.objects.iter().position(|o| o.instance == instance)
    }

    /// Sorted, deduplicated categories.
    pub fn categories(&self) -> Vec<String> {
        let mut c: Vec<String> = self.objects.iter().map(|o| o.category.clone()).collect();
        c.sort();
        c.dedup();
        c
    }

    /// Horizontal distance from a point to an object's actual footprint (its triangles in the
    /// walking slab projected on the floor), not to its bounding box: an L-shaped sofa's
    /// inner corner is free space.
    pub fn distance_to_object(&self, object: usize, p: Vec3) -> f32 {
        let q = surfaces::nearest_footprint_point(self, object, p);
        Vec2::new(q.x - p.x, q.z - p.z).length()
    }
}
