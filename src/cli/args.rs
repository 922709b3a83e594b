//! Arguments several commands share: the script and its scene, how diagnostics are printed, how
//! the engine runs, and which network weights it runs on.

use crate::engine::run::EngineParams;
use crate::engine::walk::WalkParams;
use crate::scene::UpAxis;
use clap::ValueEnum;
use std::path::PathBuf;

#[derive(Clone, Copy, ValueEnum)]
pub enum Up {
    Y,
    Z,
}

impl From<Up> for UpAxis {
    fn from(u: Up) -> Self {
        match u {
            Up::Y => UpAxis::Y,
            Up::Z => UpAxis::Z,
        }
    }
}

#[derive(Clone, Copy, ValueEnum, PartialEq)]
pub enum Format {
    Human,
    Json,
}

/// A script, the scene it runs in, and how its diagnostics are printed.
#[derive(clap::Args)]
pub struct ScriptArgs {
    /// The choreography script (.choreo).
    pub script: PathBuf,
    /// Scene OBJ file; overrides the script's `scene`. Default: the embedded small house.
    #[arg(long)]
    pub scene: Option<PathBuf>,
    /// Up axis of the scene file; overrides the script and the scene's .ron sidecar.
    #[arg(long, value_enum)]
    pub up: Option<Up>,
    /// How to print diagnostics: for people, or as JSON for editors.
    #[arg(long, value_enum, default_value = "human")]
    pub format: Format,
}

/// Network weights other than the shipped ones.
#[derive(clap::Args)]
pub struct Weights {
    /// WalkNet weights: a training checkpoint folder (default: the shipped
    /// assets/models/walknet.safetensors).
    #[arg(long)]
    pub walknet: Option<PathBuf>,
    /// TransNet weights: a `choreo train transnet` checkpoint folder (default: the shipped assets/models/transnet.safetensors).
    #[arg(long)]
    pub transnet: Option<PathBuf>,
}

/// How the engine runs (`choreo run`, `choreo eval SCRIPT`).
#[derive(clap::Args)]
pub struct EngineArgs {
    /// Leave the network's foot contacts as they are (no pinning of planted feet).
    #[arg(long)]
    pub no_foot_lock: bool,
    /// Leave swinging feet as low as the network has them (no lifting of toes that skim the
    /// floor to the clearance real walking keeps at their speed).
    #[arg(long)]
    pub no_swing_lift: bool,
    /// Leave the arms as the network swung them, even where a hand passes through a wall or
    /// furniture (no turning in at the shoulder).
    #[arg(long)]
    pub no_arm_clearance: bool,
    /// Leave the body where the network put it, even where a leg or the hips pass through
    /// furniture (no moving the whole body aside).
    #[arg(long)]
    pub no_sidestep: bool,
    /// σ in frames of the Gaussian that smooths the generated motion (0: the network's frames).
    #[arg(long, default_value_t = crate::engine::run::DEFAULT_SMOOTHING)]
    pub smoothing: f32,
    /// Metres from the next goal at which the walk switches to the one after.
    #[arg(long, default_value_t = WalkParams::default().switch_radius)]
    pub switch_radius: f32,
    /// Blend of WalkNet's overlapping forecasts, in frames (0: keep each call's first frame).
    #[arg(long, default_value_t = WalkParams::default().blend)]
    pub blend: f32,
    /// Metres ahead along the path at which WalkNet is aimed: its pace (1 m walks at about
    /// 1.2 m/s, 1.5 m at 1.4; 0 aims at the next goal itself).
    #[arg(long, default_value_t = WalkParams::default().lookahead)]
    pub lookahead: f32,
    /// Metres ahead along the path that WalkNet heads for, its goal still --lookahead away:
    /// smaller follows corners more tightly (0: heads for the --lookahead point itself).
    #[arg(long, default_value_t = WalkParams::default().steer_lookahead)]
    pub steer_lookahead: f32,
    /// Slowest pace (m/s over a second) a walk may fall to before it starts again from real
    /// walking (0: never).
    #[arg(long, default_value_t = WalkParams::default().pace_floor)]
    pub pace_floor: f32,
    /// Fastest (m/s) the pelvis may move across the body's heading between walking frames
    /// (0: as fast as WalkNet moves it).
    #[arg(long, default_value_t = WalkParams::default().max_sideways)]
    pub max_sideways: f32,
    /// Metres of walking over which a walk's end is bent onto its goal, where WalkNet's own
    /// walk ends a few centimetres off it (0: not bent).
    #[arg(long, default_value_t = WalkParams::default().arrival)]
    pub arrival: f32,
}

impl EngineArgs {
    pub fn params(&self) -> EngineParams {
        let d = EngineParams::default();
        EngineParams {
            walk: WalkParams {
                switch_radius: self.switch_radius,
                blend: self.blend,
                lookahead: self.lookahead,
                steer_lookahead: self.steer_lookahead,
                pace_floor: self.pace_floor,
                max_sideways: self.max_sideways,
                arrival: self.arrival,
                ..d.walk
            },
            smoothing: self.smoothing,
            sidestep: if self.no_sidestep { None } else { d.sidestep },
            foot_lock: if self.no_foot_lock { None } else { d.foot_lock.map(|l| crate::engine::contact::FootLock { swing_lift: !self.no_swing_lift, ..l }) },
            arm_clearance: if self.no_arm_clearance { None } else { d.arm_clearance },
        }
    }
}

/// A network's size, as its config names them.
#[derive(Clone, Copy, Debug, ValueEnum, PartialEq, Eq)]
pub enum Size {
    /// For tests: a few thousand parameters.
    Tiny,
    /// What this project trains on two cores.
    Small,
    /// The paper's.
    Paper,
}
