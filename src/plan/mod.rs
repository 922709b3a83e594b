//! The action plan: what the engine executes and what users diff. Serialized as RON with
//! millimetre-rounded numbers in choreo's world frame (metres, Y up, floor at the scene's floor
//! height), so small edits to a script give small diffs.

use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;

/// Bumped when the plan's shape changes, so stale plans are recognised.
pub const PLAN_VERSION: u32 = 2;

pub type P3 = [f32; 3];

#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
pub struct Plan {
    pub version: u32,
    pub scene: SceneRef,
    pub seed: u64,
    pub fps: u32,
    pub start: Start,
    pub steps: Vec<Step>,
}

#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
pub struct SceneRef {
    /// The scene file, or `<embedded small_house>`.
    pub name: String,
    /// The up axis the file was read with.
    pub up: String,
    pub floor_height: f32,
}

#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
pub struct Start {
    pub position: P3,
    /// Horizontal unit vector.
    pub facing: P3,
}

#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
pub enum Step {
    Walk(Walk),
    Act(Act),
    Wait(Wait),
}

impl Step {
    pub fn line(&self) -> usize {
        match self {
            Step::Walk(w) => w.line,
            Step::Act(a) => a.line,
            Step::Wait(w) => w.line,
        }
    }

    /// A few words for progress reports: "walk 4.2 m to bed", "sit on", "wait 2 s".
    pub fn describe(&self) -> String {
        match self {
            Step::Walk(w) => format!(
                "walk {:.1} m{}",
                w.length,
                w.target.as_ref().map(|t| format!(" to {t}")).unwrap_or_default()
            ),
            Step::Act(a) => a.action.clone(),
            Step::Wait(w) => format!("wait {} s", w.duration),
        }
    }
}

#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
pub struct Walk {
    /// Script line this step comes from.
    pub line: usize,
    /// The object walked to (instance name), if any.
    pub target: Option<String>,
    pub from: P3,
    pub to: P3,
    /// Facing at arrival (horizontal unit vector).
    pub facing: P3,
    pub length: f32,
    /// Corners of the obstacle-free path.
    pub path: Vec<P3>,
    /// Goals for the walking engine, with their tangents.
    pub goals: Vec<Goal>,
}

#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
pub struct Goal {
    pub position: P3,
    pub tangent: P3,
}

#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
pub struct Act {
    pub line: usize,
    /// The action's name: its pattern's leading words (`sit on`, `grab`, `pose`).
    pub action: String,
    /// The object acted on (instance name), if any.
    pub object: Option<String>,
    /// Where the body stands (floor point) when the action starts.
    pub stand: P3,
    /// Horizontal unit vector the body faces during the action.
    pub facing: P3,
    /// Joint name → target position.
    pub keypoints: BTreeMap<String, P3>,
    /// Seconds the anchor pose is held.
    pub hold: f32,
    /// The full-body pose that meets the keypoints (inverse kinematics on the pose prior).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub anchor: Option<Anchor>,
}

#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
pub struct Anchor {
    /// Pelvis world position.
    pub root: P3,
    /// 24 local rotations as quaternions (x, y, z, w); joint 0's is the world orientation.
    pub rotations: Vec<[f32; 4]>,
    /// Joint → distance (m) of the pose's joint from its keypoint.
    pub errors: BTreeMap<String, f32>,
}

#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
pub struct Wait {
    pub line: usize,
    pub duration: f32,
}

/// Round to the millimetre (and clear negative zero) so the text is stable.
pub fn round(v: f32) -> f32 {
    let r = (v * 1000.0).round() / 1000.0;
    if r == 0.0 { 0.0 } else { r }
}

pub fn p3(v: glam::Vec3) -> P3 {
    [round(v.x), round(v.y), round(v.z)]
}

impl Plan {
    pub fn to_ron(&self) -> String {
        let config = ron::ser::PrettyConfig::new()
            .depth_limit(4)
            .indentor("  ".to_string())
            .struct_names(true);
        ron::ser::to_string_pretty(self, config)
            .unwrap_or_else(|e| format!("// plan could not be serialized: {e}"))
    }

    pub fn from_ron(text: &str) -> Result<Plan, String> {
        ron::from_str(text).map_err(|e| e.to_string())
    }

    /// One line per action: how close its anchor pose comes to each keypoint.
    pub fn anchor_report(&self) -> Vec<String> {
        self.steps
            .iter()
            .filter_map(|s| match s {
                Step::Act(a) => Some(match &a.anchor {
                    Some(anchor) => {
                        let errs: Vec<String> = anchor
                            .errors
                            .iter()
                            .map(|(j, e)| format!("{j} {:.1} cm", e * 100.0))
                            .collect();
                        format!(
                            "line {} `{}`: anchor pose within {}",
                            a.line,
                            a.action,
                            errs.join(", ")
                        )
                    }
                    None => format!("line {} `{}`: no anchor pose solved", a.line, a.action),
                }),
                _ => None,
            })
            .collect()
    }

    /// Total hold and wait time, and walking distance: a one-line summary for the CLI.
    pub fn summary(&self) -> String {
        let (mut walks, mut metres, mut acts, mut hold) = (0, 0.0, 0, 0.0);
        for s in &self.steps {
            match s {
                Step::Walk(w) => {
                    walks += 1;
                    metres += w.length;
                }
                Step::Act(a) => {
                    acts += 1;
                    hold += a.hold;
                }
                Step::Wait(w) => hold += w.duration,
            }
        }
        format!("{walks} walks ({metres:.1} m), {acts} actions, {hold:.1} s of holds and waits")
    }
}
