//! Motion: frames of root translation and 24 local joint rotations at a frame rate, with the
//! paper's 219-feature encoding (`features`) and its goal-centric canonical frame
//! (`canonical`).

pub mod canonical;
pub mod features;
pub mod mirror;
pub mod pose;

use crate::body::{JOINTS, Skeleton, WorldPose};
use glam::{Quat, Vec3};

/// choreo's internal frame rate.
pub const FPS: f32 = 30.0;

#[derive(Clone, Debug, PartialEq)]
pub struct Motion {
    pub fps: f32,
    /// Pelvis world position per frame.
    pub root: Vec<Vec3>,
    /// Local rotations per frame; joint 0's is the global orientation.
    pub rotations: Vec<[Quat; JOINTS]>,
}

impl Motion {
    pub fn new(fps: f32) -> Motion {
        Motion { fps, root: Vec::new(), rotations: Vec::new() }
    }

    pub fn len(&self) -> usize {
        self.root.len()
    }

    pub fn is_empty(&self) -> bool {
        self.root.is_empty()
    }

    pub fn push(&mut self, root: Vec3, rotations: [Quat; JOINTS]) {
        self.root.push(root);
        self.rotations.push(rotations);
    }

    pub fn duration(&self) -> f32 {
        self.len() as f32 / self.fps
    }

    /// World pose of a frame.
    pub fn pose(&self, skeleton: &Skeleton, frame: usize) -> WorldPose {
        skeleton.fk(self.root[frame], &self.rotations[frame])
    }

    /// World joint positions of every frame.
    pub fn positions(&self, skeleton: &Skeleton) -> Vec<[Vec3; JOINTS]> {
        (0..self.len()).map(|f| self.pose(skeleton, f).positions).collect()
    }

    /// The same motion at another frame rate: linear root, spherical rotations.
    pub fn resample(&self, fps: f32) -> Motion {
        if self.is_empty() || (fps - self.fps).abs() < 1e-6 {
            return Motion { fps, ..self.clone() };
        }
        let n = ((self.len() - 1) as f32 * fps / self.fps).floor() as usize + 1;
        let mut out = Motion::new(fps);
        for k in 0..n {
            let t = k as f32 * self.fps / fps;
            let i = (t.floor() as usize).min(self.len() - 1);
            let j = (i + 1).min(self.len() - 1);
            let a = t - i as f32;
            let root = self.root[i].lerp(self.root[j], a);
            let rot = std::array::from_fn(|q| self.rotations[i][q].slerp(self.rotations[j][q], a));
            out.push(root, rot);
        }
        out
    }
}
