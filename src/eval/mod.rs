//! Metrics of motion (paper §4.3 and beyond): foot skate on the right-toe vertex of the skinned
//! mesh and on the toe joint (`skate`), final goal error, deviation from the planned path,
//! frames where the body is inside scene geometry, jitter, and how much the motion moves like
//! real mocap frame to frame (`naturalness`).

pub mod naturalness;
pub mod skate;

use crate::body::Skeleton;
use crate::body::mesh::BodyMesh;
use crate::motion::Motion;
use crate::nav::Grid;
use glam::{Vec2, Vec3};
use serde::Serialize;

#[derive(Clone, Debug, Default, Serialize)]
pub struct Metrics {
    pub frames: usize,
    /// cm/frame, right-toe vertex of the mesh, floor at the scene's floor (paper §4.3).
    pub foot_skate_vertex: f32,
    /// cm/frame, right toe joint, floor at its 5th-percentile height.
    pub foot_skate_joint: f32,
    /// Horizontal distance from the last frame's pelvis to the final goal, metres.
    pub final_goal_error: Option<f32>,
    pub path_deviation_mean: Option<f32>,
    pub path_deviation_max: Option<f32>,
    /// Frames with a joint inside geometry that blocks walking: over a blocked cell of the walking
    /// grid and within the height of what blocks it (so feet on the floor and knees under a
    /// table top do not count).
    pub penetrating_frames: Option<usize>,
    /// Mean jerk of the joints, m/s³.
    pub jitter: f32,
    /// Pelvis surge, the fastest joint per frame, jerk.
    pub naturalness: naturalness::Naturalness,
}

/// The mesh vertex used for foot skate: the right foot's toe tip.
pub fn right_toe_vertex(mesh: &BodyMesh) -> usize {
    mesh.toe_tip(11)
}

/// Track of one mesh vertex through a motion (skinning only that vertex).
pub fn vertex_track(m: &Motion, mesh: &BodyMesh, skel: &Skeleton, vertex: usize) -> Vec<Vec3> {
    (0..m.len()).map(|f| mesh.skin_vertex(skel, &m.pose(skel, f), vertex)).collect()
}

/// Horizontal distance from `p` to the path `path` (its points' heights ignored): what the
/// path deviation measures, frame by frame.
pub fn distance_to_path(p: Vec3, path: &[Vec3]) -> f32 {
    let xz = |p: Vec3| Vec2::new(p.x, p.z);
    let poly: Vec<Vec2> = path.iter().map(|q| xz(*q)).collect();
    distance_to_polyline(xz(p), &poly)
}

fn distance_to_polyline(p: Vec2, path: &[Vec2]) -> f32 {
    if path.len() == 1 {
        return p.distance(path[0]);
    }
    path.windows(2)
        .map(|w| crate::scene::geometry::closest_point_on_segment_2d(p, w[0], w[1]).distance(p))
        .fold(f32::INFINITY, f32::min)
}

/// Evaluate a motion; the path, goal and grid are optional context.
pub fn evaluate(
    m: &Motion,
    floor: f32,
    path: Option<&[Vec3]>,
    goal: Option<Vec3>,
    grid: Option<&Grid>,
) -> Metrics {
    let skel = Skeleton::get();
    let mesh = BodyMesh::get();
    let positions = m.positions(skel);
    let toe_v = vertex_track(m, mesh, skel, right_toe_vertex(mesh));
    let toe_j: Vec<Vec3> = positions.iter().map(|p| p[11]).collect();
    let xz = |p: Vec3| Vec2::new(p.x, p.z);
    let (dev_mean, dev_max) = match path {
        Some(path) if !m.is_empty() => {
            let poly: Vec<Vec2> = path.iter().map(|p| xz(*p)).collect();
            let d: Vec<f32> = m.root.iter().map(|r| distance_to_polyline(xz(*r), &poly)).collect();
            (
                Some(d.iter().sum::<f32>() / d.len() as f32),
                Some(d.iter().copied().fold(0.0, f32::max)),
            )
        }
        _ => (None, None),
    };
    let penetrating =
        grid.map(|g| positions.iter().filter(|p| p.iter().any(|j| g.is_inside(*j))).count());
    let naturalness = naturalness::of_positions(&positions, &m.root, m.fps);
    Metrics {
        frames: m.len(),
        foot_skate_vertex: skate::foot_skate(&toe_v, floor),
        foot_skate_joint: skate::joint_skate(&toe_j),
        final_goal_error: goal.and_then(|g| m.root.last().map(|r| xz(*r).distance(xz(g)))),
        path_deviation_mean: dev_mean,
        path_deviation_max: dev_max,
        penetrating_frames: penetrating,
        jitter: naturalness.jerk_mean,
        naturalness,
    }
}

impl Metrics {
    pub fn table(&self) -> String {
        let opt =
            |v: Option<f32>, unit: &str| v.map_or("—".to_string(), |x| format!("{x:.3} {unit}"));
        format!(
            "frames                 {}\nfoot skate (toe vertex) {:.3} cm/frame\nfoot skate (toe joint)  {:.3} cm/frame\nfinal goal error        {}\npath deviation mean     {}\npath deviation max      {}\nframes in geometry      {}\njitter (mean jerk)      {:.1} m/s³\n",
            self.frames,
            self.foot_skate_vertex,
            self.foot_skate_joint,
            opt(self.final_goal_error, "m"),
            opt(self.path_deviation_mean, "m"),
            opt(self.path_deviation_max, "m"),
            self.penetrating_frames.map_or("—".into(), |n| n.to_string()),
            self.jitter
        ) + &self.naturalness.table()
    }
}
