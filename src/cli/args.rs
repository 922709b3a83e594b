//! Arguments several commands share: the script and its scene, how diagnostics are printed, how
//! the engine runs, and which network weights it runs on.

use crate::engine::passes::Smoothing;
use crate::engine::run::EngineParams;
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

/// How the engine runs (`choreo run`, `choreo eval SCRIPT`): every parameter from `--engine`
/// (or the defaults), then the everyday ones given as flags on top.
#[derive(clap::Args)]
pub struct EngineArgs {
    /// Every engine parameter, as RON (`EngineParams`; see docs/engine.md): the fields it names
    /// replace the defaults, the flags below replace both.
    #[arg(long, value_name = "ENGINE.ron")]
    pub engine: Option<PathBuf>,
    /// Leave the network's foot contacts as they are: no pinning of planted feet, and so no
    /// swing lift either (it runs inside the contact pass).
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
    /// σ in frames of the Gaussian that smooths the generated motion (0: the network's frames)
    /// [default: 1.5].
    #[arg(long)]
    pub smoothing: Option<f32>,
    /// Metres from the next goal at which the walk switches to the one after [default: 0.5].
    #[arg(long)]
    pub switch_radius: Option<f32>,
    /// Blend of WalkNet's overlapping forecasts, in frames (0: keep each call's first frame)
    /// [default: 0].
    #[arg(long)]
    pub blend: Option<f32>,
    /// Metres ahead along the path at which WalkNet is aimed: its pace (1 m walks at about
    /// 1.2 m/s, 1.5 m at 1.4; 0 aims at the next goal itself) [default: 1.5].
    #[arg(long)]
    pub lookahead: Option<f32>,
    /// Metres ahead along the path that WalkNet heads for, its goal still --lookahead away:
    /// smaller follows corners more tightly (0: heads for the --lookahead point itself)
    /// [default: 0.75].
    #[arg(long)]
    pub steer_lookahead: Option<f32>,
    /// Slowest pace (m/s over a second) a walk may fall to before it starts again from real
    /// walking (0: never) [default: 0.8].
    #[arg(long)]
    pub pace_floor: Option<f32>,
    /// Fastest (m/s) the pelvis may move across the body's heading between walking frames
    /// (0: as fast as WalkNet moves it) [default: 1].
    #[arg(long)]
    pub max_sideways: Option<f32>,
    /// Metres of walking over which a walk's end is bent onto its goal, where WalkNet's own
    /// walk ends a few centimetres off it (0: not bent) [default: 1].
    #[arg(long)]
    pub arrival: Option<f32>,
}

impl EngineArgs {
    pub fn params(&self) -> Result<EngineParams, String> {
        let mut p = match &self.engine {
            Some(path) => EngineParams::load(path)?,
            None => EngineParams::default(),
        };
        let w = &mut p.walk;
        for (flag, field) in [
            (self.switch_radius, &mut w.switch_radius),
            (self.blend, &mut w.blend),
            (self.lookahead, &mut w.lookahead),
            (self.steer_lookahead, &mut w.steer_lookahead),
            (self.pace_floor, &mut w.pace_floor),
            (self.max_sideways, &mut w.max_sideways),
            (self.arrival, &mut w.arrival),
        ] {
            if let Some(v) = flag {
                *field = v;
            }
        }
        let passes = &mut p.passes;
        match self.smoothing {
            Some(sigma) if sigma <= 0.0 => passes.smoothing = None,
            Some(sigma) => passes.smoothing = Some(Smoothing { sigma }),
            None => {}
        }
        if self.no_sidestep {
            passes.sidestep = None;
        }
        if self.no_foot_lock {
            passes.foot_lock = None;
        }
        if self.no_swing_lift
            && let Some(lock) = &mut passes.foot_lock
        {
            lock.swing_lift = false;
        }
        if self.no_arm_clearance {
            passes.arm_clearance = None;
        }
        Ok(p)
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
