//! `choreo eval FILE`: the metrics of a motion file (a `.usda` choreo wrote, or any clip
//! `convert` reads), as a table or JSON; with a scene, also the frames inside its geometry.
//! `choreo eval SCRIPT` runs the script and measures the motion against its own plan: the
//! deviation from the planned paths, and how far each walk ends from where it was sent.

use super::{compile, exit, report};
use crate::cli::args::{EngineArgs, Format, ScriptArgs, Up, Weights};
use crate::scene::UpAxis;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

#[derive(clap::Args)]
pub struct Args {
    /// A motion file (.usda that choreo wrote, .bvh, .amc, .npz), or a script (.choreo): the
    /// script is run, and measured against its plan and scene.
    pub file: PathBuf,
    /// For scripts: network weights other than the shipped ones.
    #[command(flatten)]
    pub weights: Weights,
    #[command(flatten)]
    pub engine: EngineArgs,
    #[arg(long)]
    pub scene: Option<PathBuf>,
    #[arg(long, value_enum)]
    pub up: Option<Up>,
    #[arg(long, value_enum, default_value = "human")]
    pub format: Format,
}

pub fn run(a: Args) -> ExitCode {
    if a.file.extension().is_some_and(|e| e == "choreo") {
        let params = match a.engine.params() {
            Ok(p) => p,
            Err(e) => return super::fail(e),
        };
        let script = ScriptArgs { script: a.file, scene: a.scene, up: a.up, format: a.format };
        let out = compile(&script, true);
        report(&out, Format::Human);
        let (Some(plan), Some(scene)) = (&out.plan, &out.scene) else { return exit(&out) };
        return self::script(plan, scene, &a.weights, params, a.format == Format::Json);
    }
    file(&a.file, a.scene.as_deref(), a.up.map(Into::into), a.format == Format::Json)
}

fn file(file: &Path, scene: Option<&Path>, up: Option<UpAxis>, json: bool) -> ExitCode {
    let motion = if file.extension().is_some_and(|e| e == "usda") {
        crate::data::usda::load(file)
    } else {
        crate::data::load_motion(file, false).map(|r| r.motion)
    };
    let motion = match motion {
        Ok(m) => m,
        Err(e) => {
            eprintln!("error: {e}");
            return ExitCode::from(1);
        }
    };
    let scene = match scene.map(|p| crate::scene::load::load_path(p, up)) {
        Some(Ok(s)) => Some(s),
        Some(Err(e)) => {
            eprintln!("error: {e}");
            return ExitCode::from(1);
        }
        None => None,
    };
    let grid = scene.as_ref().map(|s| crate::nav::Grid::build(s, crate::nav::NavConfig::default()));
    let floor = scene.as_ref().map_or(0.0, |s| s.floor_height);
    let m = crate::eval::evaluate(&motion, floor, None, None, grid.as_ref());
    if json {
        outln!("{}", serde_json::to_string_pretty(&m).unwrap_or_default());
    } else {
        out!("{}", m.table());
    }
    ExitCode::SUCCESS
}

/// TransNet's frames: how many, and their foot skate.
#[derive(serde::Serialize)]
struct Transitions {
    frames: usize,
    foot_skate_vertex: f32,
    foot_skate_joint: f32,
    /// The fastest joint of any transition frame (m/s), and the transition frames with a joint
    /// over `eval::naturalness::POP_SPEED`.
    fastest_joint: f32,
    frames_over_pop_speed: usize,
}

/// How far one walk of a script ended from its target.
#[derive(serde::Serialize)]
struct WalkEnd {
    line: usize,
    goal_error: f32,
    /// Planned length (m) and the time the walk took (s).
    length: f32,
    seconds: f32,
}

fn script(
    plan: &crate::plan::Plan,
    scene: &crate::scene::Scene,
    weights: &Weights,
    params: crate::engine::run::EngineParams,
    json: bool,
) -> ExitCode {
    let model = match super::run::load_model(weights) {
        Ok(m) => m,
        Err(e) => {
            eprintln!("error: {e}");
            return ExitCode::from(1);
        }
    };
    let grid = crate::nav::Grid::build(scene, crate::nav::NavConfig::default());
    let done = match crate::engine::run::run(plan, &model, params, Some(&grid)) {
        Ok(p) => p,
        Err(e) => {
            eprintln!("error: {e}");
            return ExitCode::from(1);
        }
    };
    let walks: Vec<&crate::plan::Walk> = plan
        .steps
        .iter()
        .filter_map(|s| if let crate::plan::Step::Walk(w) = s { Some(w) } else { None })
        .collect();
    let path: Vec<glam::Vec3> =
        walks.iter().flat_map(|w| w.path.iter().map(|p| glam::Vec3::from_array(*p))).collect();
    // Where the body should end: the last walk's target, if the script ends walking.
    let goal = match plan.steps.last() {
        Some(crate::plan::Step::Walk(w)) => Some(glam::Vec3::from_array(w.to)),
        _ => None,
    };
    let mut m = crate::eval::evaluate(
        &done.motion,
        scene.floor_height,
        (!path.is_empty()).then_some(&path[..]),
        goal,
        Some(&grid),
    );
    // Sitting on a couch or leaning on a table puts the body where the grid has furniture: only
    // walking frames count as in geometry.
    use crate::engine::run::PhaseKind;
    let skel = crate::body::Skeleton::get();
    let walking: Vec<usize> = done
        .phases
        .iter()
        .filter(|ph| ph.kind == PhaseKind::Walk)
        .flat_map(|ph| ph.frames.clone())
        .collect();
    m.penetrating_frames = Some(
        walking
            .iter()
            .filter(|&&f| done.motion.pose(skel, f).positions.iter().any(|j| grid.is_inside(*j)))
            .count(),
    );
    // Foot skate over the transitions (TransNet's frames), as the paper's §4.3 measures it.
    let transition: Vec<std::ops::Range<usize>> = done
        .phases
        .iter()
        .filter(|ph| ph.kind.is_transition())
        .map(|ph| ph.frames.clone())
        .collect();
    let transitions = (!transition.is_empty()).then(|| {
        let mesh = crate::body::mesh::BodyMesh::get();
        let toe = crate::eval::vertex_track(
            &done.motion,
            mesh,
            skel,
            crate::eval::right_toe_vertex(mesh),
        );
        let joints: Vec<glam::Vec3> =
            (0..done.motion.len()).map(|f| done.motion.pose(skel, f).positions[11]).collect();
        let n: usize = transition.iter().map(|r| r.len()).sum();
        let weighted = |skate: &dyn Fn(std::ops::Range<usize>) -> f32| {
            transition.iter().map(|r| skate(r.clone()) * r.len() as f32).sum::<f32>()
                / n.max(1) as f32
        };
        let positions = done.motion.positions(skel);
        let fastest =
            crate::eval::naturalness::fastest_joint_per_frame(&positions, done.motion.fps);
        // Frame f's speed is fastest[f - 1], from the frame before it.
        let speeds: Vec<f32> = transition
            .iter()
            .flat_map(|r| r.clone())
            .filter_map(|f| f.checked_sub(1).and_then(|i| fastest.get(i)).copied())
            .collect();
        Transitions {
            frames: n,
            foot_skate_vertex: weighted(&|r| {
                crate::eval::skate::foot_skate(&toe[r], scene.floor_height)
            }),
            foot_skate_joint: weighted(&|r| crate::eval::skate::joint_skate(&joints[r])),
            fastest_joint: speeds.iter().copied().fold(0.0, f32::max),
            frames_over_pop_speed: speeds
                .iter()
                .filter(|&&v| v > crate::eval::naturalness::POP_SPEED)
                .count(),
        }
    });
    // One segment per step, in order.
    let ends: Vec<WalkEnd> = done
        .segments
        .iter()
        .zip(&plan.steps)
        .filter_map(|(seg, step)| {
            let crate::plan::Step::Walk(w) = step else { return None };
            let r = done.motion.root.get(seg.frames.end.checked_sub(1)?)?;
            Some(WalkEnd {
                line: seg.line,
                goal_error: r.with_y(0.0).distance(glam::Vec3::from_array(w.to).with_y(0.0)),
                length: w.length,
                seconds: seg.frames.len() as f32 / done.motion.fps,
            })
        })
        .collect();
    if json {
        outln!(
            "{}",
            serde_json::to_string_pretty(
                &serde_json::json!({ "metrics": m, "walks": ends, "transitions": transitions })
            )
            .unwrap_or_default()
        );
    } else {
        out!("{}", m.table());
        if let Some(t) = &transitions {
            outln!(
                "transitions            {} frames; foot skate {:.3} (toe vertex) / {:.3} (toe joint) cm/frame; fastest joint {:.1} m/s, {} frames over {} m/s",
                t.frames,
                t.foot_skate_vertex,
                t.foot_skate_joint,
                t.fastest_joint,
                t.frames_over_pop_speed,
                crate::eval::naturalness::POP_SPEED
            );
        }
        for e in &ends {
            outln!(
                "walk on line {:<3}     ends {:.3} m from its target; {:.1} m in {:.1} s",
                e.line,
                e.goal_error,
                e.length,
                e.seconds
            );
        }
    }
    ExitCode::SUCCESS
}
