//! The body choreo animates. For now its proportions (what the compiler needs to tell a
//! reachable keypoint from an impossible one); the skeleton and skinned mesh come with the
//! body issue and must agree with these numbers.

pub mod dimensions;
pub mod joints;
