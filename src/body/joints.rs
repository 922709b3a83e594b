//! The SMPL-24 joint names and topology (DESIGN.md): our poses are SMPL pose parameters.

pub const JOINT_NAMES: [&str; 24] = [
    "pelvis",
    "left_hip",
    "right_hip",
    "spine1",
    "left_knee",
    "right_knee",
    "spine2",
    "left_ankle",
    "right_ankle",
    "spine3",
    "left_foot",
    "right_foot",
    "neck",
    "left_collar",
    "right_collar",
    "head",
    "left_shoulder",
    "right_shoulder",
    "left_elbow",
    "right_elbow",
    "left_wrist",
    "right_wrist",
    "left_hand",
    "right_hand",
];

pub const PARENTS: [i32; 24] =
    [-1, 0, 0, 0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 9, 9, 12, 13, 14, 16, 17, 18, 19, 20, 21];

pub fn joint_index(name: &str) -> Option<usize> {
    JOINT_NAMES.iter().position(|j| *j == name)
}

pub fn is_hand(name: &str) -> bool {
    matches!(name, "left_hand" | "right_hand" | "left_wrist" | "right_wrist")
}

pub fn is_foot(name: &str) -> bool {
    matches!(name, "left_foot" | "right_foot" | "left_ankle" | "right_ankle")
}
