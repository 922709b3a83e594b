//! The body choreo animates: the SMPL-24 skeleton with the CC0 MakeHuman proportions, forward
//! kinematics, and the proportions the compiler checks keypoints against.

pub mod dimensions;
pub mod joints;
pub mod limits;
pub mod mesh;
pub mod skeleton;

pub use skeleton::{JOINTS, Skeleton, WorldPose};
