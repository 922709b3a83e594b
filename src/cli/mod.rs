//! Commands: `check`, `plan`, `run`, `scene`, `convert`, `eval`, `data`, `train`. Each reads its
//! inputs, calls the library and reports; nothing here knows how a step works inside.

/// Standard output that tolerates a closed pipe (`choreo plan x | head`): `println!` would
/// panic there.
macro_rules! out {
    ($($t:tt)*) => {{
        use std::io::Write as _;
        let _ = write!(std::io::stdout().lock(), $($t)*);
    }};
}
macro_rules! outln {
    ($($t:tt)*) => {{
        use std::io::Write as _;
        let _ = writeln!(std::io::stdout().lock(), $($t)*);
    }};
}

mod bench;
mod convert;
mod eval_cli;
mod run_cli;
mod train_cli;
mod scene_listing;

use crate::lang::{self, Output};
use crate::scene::UpAxis;
use clap::{Parser, Subcommand, ValueEnum};
use std::io::{IsTerminal, Write};
use std::path::{Path, PathBuf};
use std::process::ExitCode;

#[derive(Parser)]
#[command(name = "choreo", version, about = "Script human motion in 3D scenes", long_about = None)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Clone, Copy, ValueEnum)]
enum Up {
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
enum Format {
    Human,
    Json,
}

#[derive(clap::Args)]
struct Common {
    /// The choreography script (.choreo).
    script: PathBuf,
    /// Scene OBJ file; overrides the script's `scene`. Default: the embedded small house.
    #[arg(long)]
    scene: Option<PathBuf>,
    /// Up axis of the scene file; overrides the script and the scene's .ron sidecar.
    #[arg(long, value_enum)]
    up: Option<Up>,
    /// How to print diagnostics: for people, or as JSON for editors.
    #[arg(long, value_enum, default_value = "human")]
    format: Format,
}

/// How the engine runs (`choreo run`, `choreo eval SCRIPT`).
#[derive(clap::Args)]
struct EngineArgs {
    /// Leave the network's foot contacts as they are (no pinning of planted feet).
    #[arg(long)]
    no_foot_lock: bool,
    /// Leave swinging feet as low as the network has them (no lifting of toes that skim the
    /// floor to the clearance real walking keeps at their speed).
    #[arg(long)]
    no_swing_lift: bool,
    /// Leave the arms as the network swung them, even where a hand passes through a wall or
    /// furniture (no turning in at the shoulder).
    #[arg(long)]
    no_arm_clearance: bool,
    /// Leave the body where the network put it, even where a leg or the hips pass through
    /// furniture (no moving the whole body aside).
    #[arg(long)]
    no_sidestep: bool,
    /// σ in frames of the Gaussian that smooths the generated motion (0: the network's frames).
    #[arg(long, default_value_t = crate::engine::run::DEFAULT_SMOOTHING)]
    smoothing: f32,
    /// Metres from the next goal at which the walk switches to the one after.
    #[arg(long, default_value_t = crate::engine::walk::WalkParams::default().switch_radius)]
    switch_radius: f32,
    /// Blend of WalkNet's overlapping forecasts, in frames (0: keep each call's first frame).
    #[arg(long, default_value_t = crate::engine::walk::WalkParams::default().blend)]
    blend: f32,
    /// Metres ahead along the path at which WalkNet is aimed: its pace (1 m walks at about
    /// 1.2 m/s, 1.5 m at 1.4; 0 aims at the next goal itself).
    #[arg(long, default_value_t = crate::engine::walk::WalkParams::default().lookahead)]
    lookahead: f32,
    /// Metres ahead along the path that WalkNet heads for, its goal still --lookahead away:
    /// smaller follows corners more tightly (0: heads for the --lookahead point itself).
    #[arg(long, default_value_t = crate::engine::walk::WalkParams::default().steer_lookahead)]
    steer_lookahead: f32,
    /// Slowest pace (m/s over a second) a walk may fall to before it starts again from real
    /// walking (0: never).
    #[arg(long, default_value_t = crate::engine::walk::WalkParams::default().pace_floor)]
    pace_floor: f32,
    /// Fastest (m/s) the pelvis may move across the body's heading between walking frames
    /// (0: as fast as WalkNet moves it).
    #[arg(long, default_value_t = crate::engine::walk::WalkParams::default().max_sideways)]
    max_sideways: f32,
    /// Metres of walking over which a walk's end is bent onto its goal, where WalkNet's own
    /// walk ends a few centimetres off it (0: not bent).
    #[arg(long, default_value_t = crate::engine::walk::WalkParams::default().arrival)]
    arrival: f32,
    /// TransNet weights: a `choreo train transnet` checkpoint folder (default: the shipped assets/models/transnet.safetensors).
    #[arg(long)]
    transnet: Option<PathBuf>,
}

impl EngineArgs {
    fn params(&self) -> crate::engine::run::EngineParams {
        let d = crate::engine::run::EngineParams::default();
        crate::engine::run::EngineParams {
            walk: crate::engine::walk::WalkParams { switch_radius: self.switch_radius, blend: self.blend, lookahead: self.lookahead, steer_lookahead: self.steer_lookahead, pace_floor: self.pace_floor, max_sideways: self.max_sideways, arrival: self.arrival, ..d.walk },
            smoothing: self.smoothing,
            sidestep: if self.no_sidestep { None } else { d.sidestep },
            foot_lock: if self.no_foot_lock { None } else { d.foot_lock.map(|l| crate::engine::contact::FootLock { swing_lift: !self.no_swing_lift, ..l }) },
            arm_clearance: if self.no_arm_clearance { None } else { d.arm_clearance },
        }
    }
}

#[derive(Subcommand)]
enum Command {
    /// Check a script against its scene; print only diagnostics (exit 1 on errors).
    Check(Common),
    /// Compile a script to its action plan and print it as RON.
    Plan {
        #[command(flatten)]
        common: Common,
        /// Write the plan here instead of standard output.
        #[arg(short, long)]
        output: Option<PathBuf>,
    },
    /// Run a script end to end and write the motion (.usda, .bvh, .npz, .html).
    Run {
        #[command(flatten)]
        common: Common,
        /// Output file; its extension picks the format. Default: <script>.usda.
        #[arg(short, long)]
        output: Option<PathBuf>,
        /// Random seed; overrides the script's `seed`.
        #[arg(long)]
        seed: Option<u64>,
        /// WalkNet weights: a training checkpoint folder (default: the shipped
        /// assets/models/walknet.safetensors).
        #[arg(long)]
        walknet: Option<PathBuf>,
        #[command(flatten)]
        engine: EngineArgs,
    },
    /// Convert one motion clip (BVH, ASF/AMC, AMASS .npz; gzip or not) to our skeleton and
    /// write it (.usda, .bvh, .npz, .html).
    Convert {
        clip: PathBuf,
        #[arg(short, long)]
        output: PathBuf,
        /// The clip is Z-up.
        #[arg(long, value_enum, default_value = "y")]
        up: Up,
    },
    /// Measure a motion file (.usda written by choreo, or any clip `convert` reads): foot
    /// skate, jitter; with --scene, frames inside geometry.
    Eval {
        /// A motion file (.usda that choreo wrote, .bvh, .amc, .npz), or a script (.choreo): the
        /// script is run, and measured against its plan and scene.
        file: PathBuf,
        /// For scripts: WalkNet weights (a checkpoint folder; default: the shipped ones).
        #[arg(long)]
        walknet: Option<PathBuf>,
        #[command(flatten)]
        engine: EngineArgs,
        #[arg(long)]
        scene: Option<PathBuf>,
        #[arg(long, value_enum)]
        up: Option<Up>,
        #[arg(long, value_enum, default_value = "human")]
        format: Format,
    },
    /// Motion data: `choreo data report [DIR]` retargets every clip and measures it.
    Data {
        #[command(subcommand)]
        command: DataCommand,
    },
    /// Time the motion engine on this machine.
    Bench {
        #[command(subcommand)]
        what: BenchCommand,
    },
    /// Train a network; resumes from the checkpoint in --out if there is one.
    Train {
        #[command(subcommand)]
        net: TrainCommand,
    },
    /// List a scene's objects, categories, sizes and the surfaces actions can use.
    Scene {
        /// Scene OBJ file. Default: the embedded small house.
        scene: Option<PathBuf>,
        #[arg(long, value_enum)]
        up: Option<Up>,
        /// Also draw the walkable floor as a text map.
        #[arg(long)]
        map: bool,
    },
}

#[derive(Subcommand)]
enum DataCommand {
    /// Retarget every BVH clip under DIR and report foot skate (source vs retargeted) and the
    /// bone-direction error per joint.
    Report {
        /// Folder of motion files (searched recursively).
        #[arg(default_value = "../shared/mocap")]
        dir: PathBuf,
    },
    /// Build the WalkNet training cache from the walking clips under DIR.
    Build {
        #[arg(default_value = "../shared/mocap")]
        dir: PathBuf,
        #[arg(short, long, default_value = "data/walk.safetensors")]
        output: PathBuf,
    },
    /// Build the pose-prior cache from every clip under DIR.
    Poses {
        #[arg(default_value = "../shared/mocap")]
        dir: PathBuf,
        #[arg(short, long, default_value = "data/poses.safetensors")]
        output: PathBuf,
    },
    /// Build the TransNet cache from every clip under DIR.
    Transitions {
        #[arg(default_value = "../shared/mocap")]
        dir: PathBuf,
        #[arg(short, long, default_value = "data/transitions.safetensors")]
        output: PathBuf,
    },
    /// Rebuild the shipped body mesh from the MakeHuman GLB (developers).
    Body {
        #[arg(long, default_value = "../shared/body/makehuman/mh_hm08_game_engine.glb")]
        glb: PathBuf,
        #[arg(long, default_value = "../shared/body/makehuman/smpl_to_game_engine.json")]
        map: PathBuf,
        #[arg(short, long, default_value = "assets/body/body.safetensors")]
        output: PathBuf,
    },
}

#[derive(Subcommand)]
enum BenchCommand {
    /// Inverse kinematics: time to solve one anchor pose.
    Ik {
        /// Solves of each of the four anchors.
        #[arg(long, default_value_t = 5)]
        runs: usize,
    },
    /// WalkNet: time per generated frame and real-time factor of a walk.
    Walknet {
        /// A training checkpoint folder (default: the shipped weights).
        #[arg(long)]
        checkpoint: Option<PathBuf>,
        /// Random weights of a size instead: tiny, small or paper.
        #[arg(long)]
        size: Option<String>,
        #[arg(long, default_value_t = 60.0)]
        seconds: f32,
    },
}

#[derive(Subcommand)]
enum TrainCommand {
    /// TransNet on the transitions cache (`choreo data transitions`).
    Transnet {
        #[arg(long, default_value = "data/transitions.safetensors")]
        data: PathBuf,
        /// Network size: tiny (tests), small (this machine: M = 90, width 256), paper (M = 120, width 512).
        #[arg(long, default_value = "small")]
        size: String,
        /// Train until this step (counting steps done before a resume).
        #[arg(long, default_value_t = 20000)]
        steps: u64,
        #[arg(long, default_value_t = 16)]
        batch: usize,
        #[arg(long, default_value_t = 3e-4)]
        lr: f64,
        /// Steps until the mask covers every frame between the seed and the anchor.
        #[arg(long, default_value_t = 4000)]
        curriculum: u64,
        /// Checkpoint folder (weights, Adam moments, statistics, state.json, log.csv).
        #[arg(long, default_value = "checkpoints/transnet")]
        out: PathBuf,
        #[arg(long, default_value_t = 250)]
        checkpoint_every: u64,
        #[arg(long, default_value_t = 0.01)]
        input_noise: f32,
        /// Weight of the loss on the infilled frames' velocities (0: per-frame L2 only).
        #[arg(long, default_value_t = 1.0)]
        velocity_weight: f32,
        /// Weight of the infilled foot joints' positions (m², by forward kinematics).
        #[arg(long, default_value_t = 0.0)]
        foot_weight: f32,
        /// Weight of the planted feet's slide over the infilled frames (m² per frame).
        #[arg(long, default_value_t = 0.0)]
        contact_weight: f32,
    },
    /// The pose prior on the pose cache (`choreo data poses`).
    Prior {
        #[arg(long, default_value = "data/poses.safetensors")]
        data: PathBuf,
        /// standard (32 latents, 512 hidden, VPoser's) or tiny (tests).
        #[arg(long, default_value = "standard")]
        size: String,
        /// Train until this step (counting steps done before a resume).
        #[arg(long, default_value_t = 20000)]
        steps: u64,
        #[arg(long, default_value_t = 256)]
        batch: usize,
        #[arg(long, default_value_t = 1e-3)]
        lr: f64,
        /// Checkpoint folder (weights, Adam moments, state.json, log.csv).
        #[arg(long, default_value = "checkpoints/prior")]
        out: PathBuf,
        #[arg(long, default_value_t = 500)]
        checkpoint_every: u64,
        /// Weight of the KL term of the VAE loss.
        #[arg(long, default_value_t = crate::train::prior::KL_WEIGHT)]
        kl: f64,
    },
    /// WalkNet on the walking cache (`choreo data build`).
    Walknet {
        #[arg(long, default_value = "data/walk.safetensors")]
        data: PathBuf,
        /// Network size: tiny (tests), small (this machine), paper (3 × 512).
        #[arg(long, default_value = "small")]
        size: String,
        /// Train until this step (counting steps done before a resume).
        #[arg(long, default_value_t = 20000)]
        steps: u64,
        #[arg(long, default_value_t = 32)]
        batch: usize,
        #[arg(long, default_value_t = 3e-4)]
        lr: f64,
        /// Checkpoint folder (weights, Adam moments, state.json, log.csv).
        #[arg(long, default_value = "checkpoints/walknet")]
        out: PathBuf,
        #[arg(long, default_value_t = 250)]
        checkpoint_every: u64,
        /// Gaussian noise (in standard deviations of each feature) added to the input frames.
        #[arg(long, default_value_t = 0.01)]
        input_noise: f32,
        /// Let the network generate up to this many frames itself before each batch's loss
        /// (0: teacher forcing only, as the paper).
        #[arg(long, default_value_t = 0)]
        rollout: usize,
        /// Weight of the foot joints' positions (m², by forward kinematics) in the loss.
        #[arg(long, default_value_t = 0.0)]
        foot_weight: f32,
        /// Weight of the planted feet's slide (m² per frame) in the loss.
        #[arg(long, default_value_t = 0.0)]
        contact_weight: f32,
        /// Predict each frame as a change from the last input frame (default: absolute
        /// canonical frames, as the paper).
        #[arg(long)]
        residual: bool,
        /// With --residual, also extrapolate the root by its last velocity.
        #[arg(long)]
        extrapolate_root: bool,
    },
}

pub fn main() -> ExitCode {
    let cli = Cli::parse();
    match cli.command {
        Command::Check(c) => {
            let out = compile(&c);
            report(&out, c.format);
            exit(&out)
        }
        Command::Plan { common, output } => {
            let out = compile(&common);
            report(&out, common.format);
            let Some(plan) = &out.plan else { return exit(&out) };
            if common.format == Format::Human {
                for line in plan.anchor_report() {
                    eprintln!("{line}");
                }
            }
            let text = plan.to_ron();
            match output {
                Some(path) => {
                    if let Err(e) = write_atomically(&path, text.as_bytes()) {
                        eprintln!("error: cannot write `{}`: {e}", path.display());
                        return ExitCode::from(1);
                    }
                }
                None => outln!("{text}"),
            }
            ExitCode::SUCCESS
        }
        Command::Run { common, output, seed, walknet, engine } => {
            let out = compile(&common);
            report(&out, common.format);
            let Some(plan) = &out.plan else { return exit(&out) };
            let output = output.unwrap_or_else(|| common.script.with_extension("usda"));
            let seed = seed.unwrap_or(plan.seed);
            eprintln!("compiled: {} (seed {seed})", plan.summary());
            run_cli::run(plan, (walknet.as_deref(), engine.transnet.as_deref()), &output, out.scene.as_ref(), engine.params())
        }
        Command::Bench { what: BenchCommand::Ik { runs } } => bench::ik(runs),
        Command::Bench { what: BenchCommand::Walknet { checkpoint, size, seconds } } => bench::walknet(checkpoint.as_deref(), size.as_deref(), seconds),
        Command::Eval { file, scene, up, format, walknet, engine } if file.extension().is_some_and(|e| e == "choreo") => {
            let common = Common { script: file, scene, up, format };
            let out = compile(&common);
            report(&out, Format::Human);
            let (Some(plan), Some(scene)) = (&out.plan, &out.scene) else { return exit(&out) };
            eval_cli::script(plan, scene, (walknet.as_deref(), engine.transnet.as_deref()), engine.params(), format == Format::Json)
        }
        Command::Eval { file, scene, up, format, .. } => eval_cli::run(&file, scene.as_deref(), up.map(Into::into), format == Format::Json),
        Command::Convert { clip, output, up } => convert::run(&clip, &output, matches!(up, Up::Z)),
        Command::Data { command: DataCommand::Report { dir } } => {
            let files = crate::data::report::motion_files(&dir);
            if files.is_empty() {
                eprintln!("error: no .bvh or .bvh.gz files under `{}`", dir.display());
                return ExitCode::from(1);
            }
            let (mut ok, mut errors) = (Vec::new(), Vec::new());
            for f in &files {
                match crate::data::report::report_clip(f) {
                    Ok(r) => ok.push(r),
                    Err(e) => errors.push(e),
                }
            }
            out!("{}", crate::data::report::render(&ok, &errors));
            if errors.is_empty() { ExitCode::SUCCESS } else { ExitCode::from(1) }
        }
        Command::Data { command: DataCommand::Build { dir, output } } => train_cli::build(&dir, &output),
        Command::Data { command: DataCommand::Poses { dir, output } } => train_cli::poses(&dir, &output),
        Command::Data { command: DataCommand::Transitions { dir, output } } => train_cli::transitions(&dir, &output),
        Command::Train { net: TrainCommand::Transnet { data, size, steps, batch, lr, curriculum, out, checkpoint_every, input_noise, velocity_weight, foot_weight, contact_weight } } => {
            train_cli::transnet(&data, &size, (steps, batch, lr, curriculum, input_noise, velocity_weight), (foot_weight, contact_weight), &out, checkpoint_every)
        }
        Command::Train { net: TrainCommand::Prior { data, size, steps, batch, lr, out, checkpoint_every, kl } } => train_cli::prior(&data, &size, (steps, batch, lr, kl), &out, checkpoint_every),
        Command::Train { net: TrainCommand::Walknet { data, size, steps, batch, lr, out, checkpoint_every, input_noise, rollout, foot_weight, contact_weight, residual, extrapolate_root } } => {
            train_cli::walknet(&data, &size, (residual, extrapolate_root), steps, batch, lr, &out, checkpoint_every, (input_noise, rollout, foot_weight, contact_weight))
        }
        Command::Data { command: DataCommand::Body { glb, map, output } } => {
            let map: std::collections::HashMap<String, String> = match std::fs::read_to_string(&map)
                .map_err(|e| e.to_string())
                .and_then(|t| serde_json::from_str::<serde_json::Value>(&t).map_err(|e| e.to_string()))
                .and_then(|v| serde_json::from_value(v["map"].clone()).map_err(|e| e.to_string()))
            {
                Ok(m) => m,
                Err(e) => {
                    eprintln!("error: {}: {e}", map.display());
                    return ExitCode::from(1);
                }
            };
            match crate::body::mesh::BodyMesh::from_glb(&glb, &map) {
                Ok(mesh) => {
                    if let Err(e) = write_atomically(&output, &mesh.to_safetensors()) {
                        eprintln!("error: cannot write `{}`: {e}", output.display());
                        return ExitCode::from(1);
                    }
                    eprintln!("{}: {} vertices, {} triangles", output.display(), mesh.positions.len(), mesh.triangles.len());
                    ExitCode::SUCCESS
                }
                Err(e) => {
                    eprintln!("error: {e}");
                    ExitCode::from(1)
                }
            }
        }
        Command::Scene { scene, up, map } => scene_listing::run(scene.as_deref(), up.map(Into::into), map),
    }
}

fn compile(c: &Common) -> Output {
    let opts = lang::Options { scene: c.scene.clone(), up: c.up.map(Into::into), ..Default::default() };
    lang::compile_path(&c.script, &opts)
}

fn report(out: &Output, format: Format) {
    match format {
        Format::Json => {
            let v: Vec<_> = out.diagnostics.iter().map(|d| d.to_json(&out.sources)).collect();
            outln!("{}", serde_json::to_string_pretty(&serde_json::json!({ "diagnostics": v })).unwrap_or_default());
        }
        Format::Human => {
            let color = std::io::stderr().is_terminal();
            let mut err = std::io::stderr().lock();
            for d in &out.diagnostics {
                let _ = write!(err, "{}", d.render(&out.sources, color));
            }
            let errors = out.diagnostics.iter().filter(|d| d.is_error()).count();
            if errors > 0 {
                let _ = writeln!(err, "error: {errors} error{} found", if errors == 1 { "" } else { "s" });
            }
        }
    }
}

fn exit(out: &Output) -> ExitCode {
    if out.has_errors() { ExitCode::from(1) } else { ExitCode::SUCCESS }
}

/// Write to a temporary file next to the target and rename it into place, so that a failed
/// or interrupted run never leaves a half-written output.
pub fn write_atomically(path: &Path, bytes: &[u8]) -> std::io::Result<()> {
    let dir = path.parent().filter(|p| !p.as_os_str().is_empty()).unwrap_or(Path::new("."));
    let name = path.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_else(|| "out".into());
    let tmp = dir.join(format!(".{name}.{}.tmp", std::process::id()));
    let result = (|| {
        let mut f = std::fs::File::create(&tmp)?;
        f.write_all(bytes)?;
        f.sync_all()?;
        std::fs::rename(&tmp, path)
    })();
    if result.is_err() {
        let _ = std::fs::remove_file(&tmp);
    }
    result
}
