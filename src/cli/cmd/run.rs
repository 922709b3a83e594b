//! `choreo run SCRIPT`: compile, solve the anchors, run the engine, write the file.

use super::{compile, exit, report};
use crate::body::mesh::BodyMesh;
use crate::cli::args::{EngineArgs, ScriptArgs, Weights};
use crate::engine::run::run_reporting;
use crate::engine::run::{EngineParams, Models};
use crate::engine::transition::TransModel;
use crate::engine::walk::WalkModel;
use crate::export::{self, Take};
use crate::files::write_atomically;
use crate::plan::Plan;
use crate::scene::Scene;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

/// Checkpoint folders' WalkNet and TransNet where given, else the shipped ones.
pub fn load_model(weights: &Weights) -> Result<Models, String> {
    let walk = match weights.walknet.as_deref() {
        Some(dir) => WalkModel::load(dir)
            .map_err(|e| format!("WalkNet weights in `{}`: {e}", dir.display()))?,
        None => WalkModel::shipped().map_err(|e| format!("the shipped WalkNet: {e}"))?,
    };
    let trans = match weights.transnet.as_deref() {
        Some(dir) => Some(
            TransModel::load(dir)
                .map_err(|e| format!("TransNet weights in `{}`: {e}", dir.display()))?,
        ),
        None => Some(TransModel::shipped().map_err(|e| format!("the shipped TransNet: {e}"))?),
    };
    Ok(Models { walk, trans })
}

#[derive(clap::Args)]
pub struct Args {
    #[command(flatten)]
    pub script: ScriptArgs,
    /// Output file; its extension picks the format. Default: <script>.usda.
    #[arg(short, long)]
    pub output: Option<PathBuf>,
    /// Random seed; overrides the script's `seed`.
    #[arg(long)]
    pub seed: Option<u64>,
    #[command(flatten)]
    pub weights: Weights,
    #[command(flatten)]
    pub engine: EngineArgs,
}

pub fn run(a: Args) -> ExitCode {
    let params = match a.engine.params() {
        Ok(p) => p,
        Err(e) => return super::fail(e),
    };
    let out = compile(&a.script, true);
    report(&out, a.script.format);
    let Some(plan) = &out.plan else { return exit(&out) };
    let output = a.output.unwrap_or_else(|| a.script.script.with_extension("usda"));
    let seed = a.seed.unwrap_or(plan.seed);
    eprintln!("compiled: {} (seed {seed})", plan.summary());
    perform(plan, &a.weights, &output, out.scene.as_ref(), params)
}

/// The engine on a compiled plan, then the file.
fn perform(
    plan: &Plan,
    weights: &Weights,
    output: &Path,
    scene: Option<&Scene>,
    params: EngineParams,
) -> ExitCode {
    if !export::writable(output) {
        eprintln!("error: `{}`: choreo writes .usda, .bvh, .npz and .html", output.display());
        return ExitCode::from(1);
    }
    let model = match load_model(weights) {
        Ok(m) => m,
        Err(e) => {
            eprintln!("error: {e}");
            return ExitCode::from(1);
        }
    };
    let t = std::time::Instant::now();
    let bar = indicatif::ProgressBar::new(plan.steps.len() as u64);
    bar.set_style(
        indicatif::ProgressStyle::with_template("{elapsed:>4} [{bar:30}] {pos}/{len} {msg}")
            .expect("a valid template")
            .progress_chars("=> "),
    );
    // The arms keep clear of the scene the plan was compiled against.
    let grid = scene.map(|s| crate::nav::Grid::build(s, crate::nav::NavConfig::default()));
    let result = run_reporting(plan, &model, params, grid.as_ref(), |i, n| {
        bar.set_position(i as u64);
        bar.set_message(match plan.steps.get(i) {
            Some(step) => format!("line {}: {}", step.line(), step.describe()),
            None if i == n => "smoothing, sidestep, foot contacts, arm clearance".to_string(),
            None => String::new(),
        });
    });
    bar.finish_and_clear();
    let motion = match result {
        Ok(p) => p.motion,
        Err(e) => {
            eprintln!("error: {e}; nothing was written to `{}`", output.display());
            return ExitCode::from(1);
        }
    };
    let took = t.elapsed().as_secs_f64();
    let take = Take {
        motion: &motion,
        mesh: Some(BodyMesh::get()),
        scene,
        doc: format!("choreo run ({})", plan.summary()),
    };
    let bytes = export::encode(&take, output).expect("checked by `writable`");
    if let Err(e) = write_atomically(output, &bytes) {
        eprintln!("error: cannot write `{}`: {e}", output.display());
        return ExitCode::from(1);
    }
    eprintln!(
        "{}: {} frames ({:.1} s) in {took:.1} s (real-time ×{:.1})",
        output.display(),
        motion.len(),
        motion.duration(),
        motion.duration() as f64 / took.max(1e-9)
    );
    ExitCode::SUCCESS
}
