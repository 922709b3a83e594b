//! Joint maps: which joint of a source skeleton stands for each SMPL joint, and the source's
//! units. A map leaves a joint out (`None`) when the source has nothing there; retargeting
//! then derives it (the middle spine from its neighbours, leaves from their parents).

use crate::body::JOINTS;

#[derive(Clone, Debug)]
pub struct JointMap {
    pub name: &'static str,
    /// File units → metres.
    pub metres_per_unit: f32,
    /// Source joint per SMPL joint, in SMPL order.
    pub joints: [Option<&'static str>; JOINTS],
    /// Source joint beyond the wrist, giving the hand's direction, per side (left, right).
    pub hand_tips: [Option<&'static str>; 2],
    /// The first frame is a reference pose, not motion (CMU).
    pub drop_first_frame: bool,
}

/// Bandai Namco Research Motion (dataset 1 and 2): 22 joints, cm, Y up.
pub const BANDAI: JointMap = JointMap {
    name: "bandai",
    metres_per_unit: 0.01,
    joints: [
        Some("Hips"),
        Some("UpperLeg_L"),
        Some("UpperLeg_R"),
        Some("Spine"),
        Some("LowerLeg_L"),
        Some("LowerLeg_R"),
        None,
        Some("Foot_L"),
        Some("Foot_R"),
        Some("Chest"),
        Some("Toes_L"),
        Some("Toes_R"),
        Some("Neck"),
        Some("Shoulder_L"),
        Some("Shoulder_R"),
        Some("Head"),
        Some("UpperArm_L"),
        Some("UpperArm_R"),
        Some("LowerArm_L"),
        Some("LowerArm_R"),
        Some("Hand_L"),
        Some("Hand_R"),
        None,
        None,
    ],
    hand_tips: [None, None],
    drop_first_frame: false,
};

/// CMU mocap in the cgspeed BVH conversion: 31 joints, ~5.64 cm units (1/0.45 in), Y up.
pub const CMU: JointMap = JointMap {
    name: "cmu",
    metres_per_unit: 0.0254 / 0.45,
    joints: [
        Some("Hips"),
        Some("LeftUpLeg"),
        Some("RightUpLeg"),
        Some("Spine"),
        Some("LeftLeg"),
        Some("RightLeg"),
        None,
        Some("LeftFoot"),
        Some("RightFoot"),
        Some("Spine1"),
        Some("LeftToeBase"),
        Some("RightToeBase"),
        Some("Neck1"),
        Some("LeftShoulder"),
        Some("RightShoulder"),
        Some("Head"),
        Some("LeftArm"),
        Some("RightArm"),
        Some("LeftForeArm"),
        Some("RightForeArm"),
        Some("LeftHand"),
        Some("RightHand"),
        None,
        None,
    ],
    // `LowerBack`, `Neck`, `*FingerBase` sit at their parents (zero offsets): not usable.
    hand_tips: [Some("LeftHandIndex1"), Some("RightHandIndex1")],
    drop_first_frame: true,
};

/// HDM05 (and CMU) ASF/AMC: positions are bone ends, named by bone; 120 fps; the ASF
/// `units` give metres. The collars start where the thorax ends.
pub const ASF: JointMap = JointMap {
    name: "asf",
    metres_per_unit: 1.0,
    joints: [
        Some("root"),
        Some("lhipjoint"),
        Some("rhipjoint"),
        Some("lowerback"),
        Some("lfemur"),
        Some("rfemur"),
        None,
        Some("ltibia"),
        Some("rtibia"),
        Some("upperback"),
        Some("lfoot"),
        Some("rfoot"),
        Some("thorax"),
        Some("thorax"),
        Some("thorax"),
        Some("upperneck"),
        Some("lclavicle"),
        Some("rclavicle"),
        Some("lhumerus"),
        Some("rhumerus"),
        Some("lradius"),
        Some("rradius"),
        None,
        None,
    ],
    hand_tips: [Some("lhand"), Some("rhand")],
    drop_first_frame: false,
};

pub const ALL: [&JointMap; 3] = [&BANDAI, &CMU, &ASF];

/// The map whose joint names a skeleton has.
pub fn detect(names: impl Fn(&str) -> bool) -> Option<&'static JointMap> {
    ALL.into_iter().find(|m| m.joints.iter().flatten().all(|j| names(j)))
}
