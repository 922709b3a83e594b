//! Proportions of the CC0 MakeHuman body (`../shared/body/makehuman`, 1.666 m), measured from
//! its bone heads mapped to SMPL joints (`smpl_to_game_engine.json`). Bone lengths do not
//! depend on the A-pose, so they hold for our T-pose skeleton.

use serde::Serialize;

#[derive(Clone, Copy, Debug, Serialize)]
pub struct Dimensions {
    /// Standing height, floor to the top of the head.
    pub height: f32,
    /// Pelvis joint above the floor, standing.
    pub pelvis_height: f32,
    /// Hip joint to ankle joint, straight leg.
    pub leg_length: f32,
    /// Ankle joint above the floor.
    pub ankle_height: f32,
    /// Distance between the hip joints.
    pub hip_width: f32,
    /// Shoulder joint above the floor, standing.
    pub shoulder_height: f32,
    /// Shoulder joint to the hand joint (middle finger base), straight arm.
    pub arm_length: f32,
    /// Pelvis to shoulder joint.
    pub torso_length: f32,
    /// Pelvis joint above the seat surface when sitting upright.
    pub pelvis_over_seat: f32,
    /// Highest a hand joint can reach: arm straight up, collar raised, on the toes.
    pub max_reach_height: f32,
}

/// Measured (metres): pelvis (0, 0.889, 0.014); hips ±0.110 at 0.865; knees 0.447; ankles
/// 0.072; shoulders ±0.168 at 1.341; elbows 1.166; wrists 1.062; hands 1.005; head joint 1.514.
/// hip→knee 0.420, knee→ankle 0.381, shoulder→elbow 0.227, elbow→wrist 0.227, wrist→hand 0.095.
pub const MAKEHUMAN: Dimensions = Dimensions {
    height: 1.666,
    pelvis_height: 0.889,
    leg_length: 0.801,
    ankle_height: 0.072,
    hip_width: 0.220,
    shoulder_height: 1.341,
    arm_length: 0.549,
    torso_length: 0.452,
    // The pelvis joint sits about this far above the surface under the ischial tuberosities.
    pelvis_over_seat: 0.10,
    // 1.341 + 0.549 + 0.06 (collar elevation) + 0.08 (rising on the toes).
    max_reach_height: 2.03,
};
