//! Executing a plan (paper §3.7): each `Walk` step's goals are followed with WalkNet from a
//! seed walk placed at the start; each action is a TransNet transition from the last frames
//! into its anchor pose, the hold, and a transition out — into a walking pose from the data
//! placed `WALK_OUT` along the next path, straight into the next anchor when the next action
//! follows at the same place, or into a standing pose before a wait and at the end. Models
//! without TransNet refuse a plan with actions or waits before any work, not fake it.

use super::passes::{self, Passes};
use super::transition::TransModel;
use super::walk::{WalkModel, WalkParams, follow, place_seed, seed_walk};
use crate::motion::Motion;
use crate::nav::{Goal, Grid};
use crate::plan::{Plan, Step};
use glam::{Quat, Vec3};

#[derive(Debug, thiserror::Error)]
pub enum EngineError {
    #[error(
        "line {line}: {what} needs TransNet (transitions into and out of poses), and these models have none"
    )]
    NotBuilt { line: usize, what: String },
    #[error("line {line}: `{action}` has no anchor pose in the plan (compiled without anchors?)")]
    NoAnchor { line: usize, action: String },
    #[error("line {line}: WalkNet did not reach goal {goal} of {goals} of this walk")]
    Stuck { line: usize, goal: usize, goals: usize },
    #[error("{0}")]
    Net(#[from] candle_core::Error),
    #[error("{0}")]
    Model(#[from] crate::nets::error::ModelError),
}

/// The motion of a plan, and which frames animate which statement.
pub struct Performance {
    pub motion: Motion,
    pub segments: Vec<Segment>,
    /// The same frames, finer: what the engine did in each stretch.
    pub phases: Vec<Phase>,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum PhaseKind {
    Walk,
    /// TransNet into an action's anchor (its infilled frames, then the anchor frame).
    Into,
    Hold,
    /// TransNet out of a hold or a standstill: into walking, or into a standing pose.
    Out,
    Wait,
    /// A walk too short for WalkNet, from a standstill: TransNet into a standing pose at its end.
    Step,
    /// TransNet from a walk into standing poses turning to the next walk's way, then into that
    /// walk's first steps, where it sets off back the way the body came (`SHARP_TURN`): a turn
    /// on the spot.
    Turn,
}

impl PhaseKind {
    /// Whether TransNet made these frames (the paper's §4.3 measures transitions' skate apart).
    pub fn is_transition(self) -> bool {
        matches!(self, PhaseKind::Into | PhaseKind::Out | PhaseKind::Step | PhaseKind::Turn)
    }
}

#[derive(Clone, Debug)]
pub struct Phase {
    pub line: usize,
    pub kind: PhaseKind,
    pub frames: std::ops::Range<usize>,
}

/// Frames `frames` of the motion perform the statement on `line`.
#[derive(Clone, Debug)]
pub struct Segment {
    pub line: usize,
    pub frames: std::ops::Range<usize>,
}

/// How the engine runs: how WalkNet is aimed and corrected as it walks (`walk`), then the
/// passes over the generated frames (`passes`, [`passes::apply`]). Every field has its default,
/// so an `--engine` file names only what it changes.
#[derive(Clone, Copy, Debug, Default, serde::Serialize, serde::Deserialize, PartialEq)]
#[serde(default, deny_unknown_fields)]
pub struct EngineParams {
    pub walk: WalkParams,
    pub passes: Passes,
}

impl EngineParams {
    /// Read an `--engine` file: RON, e.g. `(passes: (sidestep: None), walk: (lookahead: 1.2))`.
    pub fn load(path: &std::path::Path) -> Result<EngineParams, String> {
        let text = std::fs::read_to_string(path).map_err(|e| format!("{}: {e}", path.display()))?;
        ron::from_str(&text).map_err(|e| format!("{}: {e}", path.display()))
    }

    pub fn to_ron(&self) -> String {
        ron::ser::to_string_pretty(self, ron::ser::PrettyConfig::default()).unwrap_or_default()
    }
}

/// The networks a plan runs on.
pub struct Models {
    pub walk: WalkModel,
    /// Needed for actions and waits.
    pub trans: Option<TransModel>,
}

/// How far along the next path (metres, at most half the walk) a transition out ends: in the
/// first frame of the seed walk, whose second of real walking then follows along the path's
/// direction there. WalkNet keeps the pace of the frames it is given: handed the transition's
/// own frames (a start from standing), it slowed to 0.3 m/s and stayed there.
pub const WALK_OUT: f32 = 0.8;

/// Walks shorter than this (metres) that start from a standstill are a TransNet transition
/// into a standing pose at their end, not WalkNet: a transition out into walking and WalkNet's
/// second of data walking already cover 2 m, and a person takes a few steps, not a walk, to go
/// 2 m.
pub const SHORT_WALK: f32 = 2.5;

/// A walk that sets off more than this far (radians) from the way the body faces, after a walk
/// (or the seed walk, at the start) or after an action, starts with a turn on the spot
/// (`turn_on_the_spot`), then the walk's first steps as after any action; a short walk after a
/// walk is instead one step into a standing pose at its end. Handed a goal behind it, WalkNet
/// walks a loop to face it: on `scripts/tour.choreo`, from the kitchen table back towards the
/// fridge, a 2.7 m walk covered 5.6 m and swung 0.56 m off its path into the kitchen chairs.
pub const SHARP_TURN: f32 = 2.1; // 120°

/// How far along the next path (metres) its direction is taken for `SHARP_TURN` after a walk:
/// past the first cells, whose steps round the corner the walk ends at. (After an action the
/// turn is judged on the direction the walking starts in; judged that way after a walk, the
/// tour missed one of its four turns: 4 walking frames in geometry again, deviation 0.60 m.)
const TURN_LOOK: f32 = 1.0;

/// The way the last frame of `all` faces, horizontally.
fn heading(all: &Motion) -> Vec3 {
    (all.rotations[all.len() - 1][0] * Vec3::Z).with_y(0.0).normalize_or(Vec3::Z)
}

/// The way the walk `w` sets off from where the last frame of `all` stands: towards the point
/// `TURN_LOOK` along it.
fn setting_off(all: &Motion, w: &crate::plan::Walk) -> Vec3 {
    let (ahead, _) = along_path(w, TURN_LOOK.min(w.length), heading(all));
    (ahead - all.root[all.len() - 1]).with_y(0.0).normalize_or(heading(all))
}

/// The angle (radians) between the way the last frame of `all` faces and the way the walk `w`
/// sets off.
fn turn_into(all: &Motion, w: &crate::plan::Walk) -> f32 {
    heading(all).angle_between(setting_off(all, w))
}

/// The point `distance` along a walk's path (metres, following its corners) and the path's
/// horizontal direction there (`fallback` for a path with no length).
fn along_path(w: &crate::plan::Walk, distance: f32, fallback: Vec3) -> (Vec3, Vec3) {
    let mut points: Vec<Vec3> = w.path.iter().map(|p| Vec3::from_array(*p)).collect();
    if points.is_empty() {
        points.push(Vec3::from_array(w.from));
    }
    let mut left = distance;
    for seg in points.windows(2) {
        let d = (seg[1] - seg[0]).with_y(0.0);
        let len = d.length();
        if len < 1e-6 {
            continue;
        }
        if left <= len {
            return (seg[0] + d * (left / len), d / len);
        }
        left -= len;
    }
    let end = *points.last().expect("at least one point");
    let dir = points
        .windows(2)
        .rev()
        .map(|s| (s[1] - s[0]).with_y(0.0))
        .find(|d| d.length() > 1e-6)
        .map_or(fallback, |d| d.normalize());
    (end, dir)
}

/// How a walk starts from a pose that is not walking: a transition into the first frame of a
/// second of real walking placed `WALK_OUT` along the path, then that second.
struct WalkStart {
    transition: Motion,
    walking: Motion,
}

fn start_walking(
    all: &Motion,
    trans: &TransModel,
    walking: &Motion,
    w: &crate::plan::Walk,
    facing: Vec3,
) -> Result<WalkStart, EngineError> {
    // WalkNet goes on from a window of the data's walking, at its pace.
    let (at, along) = along_path(w, WALK_OUT.min(0.5 * w.length), facing);
    let stride = walking.root[walking.len() - 1].with_y(0.0).distance(walking.root[0].with_y(0.0));
    let placed = place_seed(walking, at + along * stride, along);
    let transition = trans.transition(all, placed.root[0], &placed.rotations[0])?;
    Ok(WalkStart {
        transition,
        walking: Motion {
            fps: placed.fps,
            root: placed.root[1..].to_vec(),
            rotations: placed.rotations[1..].to_vec(),
        },
    })
}

/// A pose in the scene: pelvis position and local rotations.
type Pose = (Vec3, [Quat; crate::body::JOINTS]);

fn anchor_pose(a: &crate::plan::Act) -> Result<Pose, EngineError> {
    let anchor = a
        .anchor
        .as_ref()
        .ok_or_else(|| EngineError::NoAnchor { line: a.line, action: a.action.clone() })?;
    let mut rot = [Quat::IDENTITY; crate::body::JOINTS];
    for (j, q) in anchor.rotations.iter().take(crate::body::JOINTS).enumerate() {
        rot[j] = Quat::from_xyzw(q[0], q[1], q[2], q[3]).normalize();
    }
    Ok((Vec3::from_array(anchor.root), rot))
}

/// A standing pose where the body is, facing the way it faces.
fn standing_pose(m: &Motion, floor: f32) -> Result<Pose, EngineError> {
    let last = m.len() - 1;
    standing_pose_at(m.root[last], heading(m), floor)
}

/// A standing pose at `at` (horizontally) facing `facing`: the inverse-kinematics anchor of
/// the feet under the hips and the pelvis at standing height.
fn standing_pose_at(at: Vec3, facing: Vec3, floor: f32) -> Result<Pose, EngineError> {
    let here = Vec3::new(at.x, floor, at.z);
    let facing = facing.with_y(0.0).normalize_or(Vec3::Z);
    let right = Vec3::Y.cross(facing).normalize_or(Vec3::X) * -1.0;
    let b = crate::body::dimensions::MAKEHUMAN;
    let keypoints = vec![
        (0, here + Vec3::Y * b.pelvis_height),
        (10, here - right * 0.11),
        (11, here + right * 0.11),
    ];
    let prior = crate::ik::Prior::shipped()?;
    let s = crate::ik::solve(
        prior,
        &crate::ik::Problem { keypoints, facing, floor, seat: None, seed: None },
        &crate::ik::Options::default(),
    )?;
    Ok((s.root, s.rotations))
}

/// The most a transition into a standing pose turns the body on the spot: a turn further than
/// this goes through as many standing poses as it takes. TransNet makes a big turn early and
/// fast (from a standing hold, 37–62° in a frame when it turned 160° in one transition); a
/// quarter turn at a time, every turn on the spot of the scripts in `scripts/` stays within
/// 4° a frame (`ALL=1 cargo run --release -p choreo-lab --bin probe_turns -- SCRIPT`). Transitions into
/// an action that faces back the way the body came still turn fast (up to 33° a frame); a turn
/// on the spot before them made the body sink 8 cm below the seat as it sat down.
const TURN_PER_POSE: f32 = std::f32::consts::FRAC_PI_2;

/// Turn the body where it stands at `at`, from facing `from` to facing `to`, with TransNet
/// transitions into standing poses a quarter turn or less apart, the way it is shortest.
fn turn_on_the_spot(
    all: &mut Motion,
    trans: &TransModel,
    at: Vec3,
    from: Vec3,
    to: Vec3,
    floor: f32,
) -> Result<(), EngineError> {
    let (from, to) = (from.with_y(0.0).normalize_or(Vec3::Z), to.with_y(0.0).normalize_or(Vec3::Z));
    let angle = from.cross(to).y.signum() * from.angle_between(to);
    let poses = (angle.abs() / TURN_PER_POSE).ceil().max(1.0) as usize;
    for p in 1..=poses {
        let facing = if p == poses {
            to
        } else {
            Quat::from_rotation_y(angle * p as f32 / poses as f32) * from
        };
        let (r, q) = standing_pose_at(at, facing, floor)?;
        let t = trans.transition(all, r, &q)?;
        append(all, t);
    }
    Ok(())
}

fn append(all: &mut Motion, m: Motion) {
    all.root.extend(m.root);
    all.rotations.extend(m.rotations);
}

/// The motion of `plan`. `obstacles`, the walking grid of the plan's scene, is what the arms
/// keep clear of (the plan's paths already keep the body clear of it).
pub fn run(
    plan: &Plan,
    models: &Models,
    params: EngineParams,
    obstacles: Option<&Grid>,
) -> Result<Performance, EngineError> {
    run_reporting(plan, models, params, obstacles, |_, _| {})
}

/// `run`, calling `progress(i, steps)` as it starts the plan's step `i` (and with `i = steps`
/// when only the passes over the frames are left).
pub fn run_reporting(
    plan: &Plan,
    models: &Models,
    params: EngineParams,
    obstacles: Option<&Grid>,
    mut progress: impl FnMut(usize, usize),
) -> Result<Performance, EngineError> {
    // Refuse before spending any time on the walks.
    if models.trans.is_none() {
        for step in &plan.steps {
            match step {
                Step::Act(a) => {
                    return Err(EngineError::NotBuilt {
                        line: a.line,
                        what: format!("`{}`", a.action),
                    });
                }
                Step::Wait(w) => {
                    return Err(EngineError::NotBuilt { line: w.line, what: "`wait`".into() });
                }
                Step::Walk(_) => {}
            }
        }
    }
    for step in &plan.steps {
        if let Step::Act(a) = step {
            anchor_pose(a)?;
        }
    }
    let start = Vec3::from_array(plan.start.position);
    let facing = Vec3::from_array(plan.start.facing);
    let walking = seed_walk();
    let seed = place_seed(&walking, start, facing);
    let mut all = seed.clone();
    let k = seed.len();
    let mut segments = Vec::new();
    let floor = plan.scene.floor_height;
    let fps = all.fps;
    // Whether the body ends in a standing pose, and whether it is walking (the seed walks).
    let mut standing = false;
    let mut moving = true;
    let mut phases: Vec<Phase> = Vec::new();
    let mark = |phases: &mut Vec<Phase>, line: usize, kind: PhaseKind, from: usize, to: usize| {
        if to > from {
            phases.push(Phase { line, kind, frames: from - k..to - k });
        }
    };
    for (i, step) in plan.steps.iter().enumerate() {
        progress(i, plan.steps.len());
        let begin = all.len();
        // Back the way it came, a body that walked here (the seed walk, or the walk before)
        // turns on the spot first (after an action, the transition out already set off along
        // this walk).
        let walked_here = i == 0 || matches!(plan.steps[i - 1], Step::Walk(_));
        let turns = match step {
            Step::Walk(w) => moving && walked_here && turn_into(&all, w) > SHARP_TURN,
            _ => false,
        };
        match step {
            Step::Walk(w)
                if (!moving || turns) && w.length < SHORT_WALK && models.trans.is_some() =>
            {
                let trans = models.trans.as_ref().expect("matched");
                let (r, q) =
                    standing_pose_at(Vec3::from_array(w.to), Vec3::from_array(w.facing), floor)?;
                let t = trans.transition(&all, r, &q)?;
                append(&mut all, t);
                mark(&mut phases, w.line, PhaseKind::Step, begin, all.len());
                segments.push(Segment { line: w.line, frames: begin - k..all.len() - k });
                standing = true;
                moving = false;
            }
            Step::Walk(w) => {
                // From a standstill (a wait, the end of a pose) a walk starts as a walk after
                // an action does: WalkNet handed still frames does not walk off from them.
                let mut walking_from = begin;
                if (!moving || turns)
                    && let Some(trans) = models.trans.as_ref()
                {
                    if turns {
                        // Round to face the way the walking it turns into will go.
                        let (_, along) = along_path(w, WALK_OUT.min(0.5 * w.length), heading(&all));
                        let (at, from) = (all.root[all.len() - 1], heading(&all));
                        turn_on_the_spot(&mut all, trans, at, from, along, floor)?;
                    }
                    let facing = heading(&all);
                    let walk = start_walking(&all, trans, &walking, w, facing)?;
                    append(&mut all, walk.transition);
                    mark(
                        &mut phases,
                        w.line,
                        if turns { PhaseKind::Turn } else { PhaseKind::Out },
                        begin,
                        all.len(),
                    );
                    walking_from = all.len();
                    append(&mut all, walk.walking);
                }
                let goals = walking_goals(w);
                let (m, reached) = follow(&models.walk, &all, &goals, params.walk)?;
                append(&mut all, m);
                mark(&mut phases, w.line, PhaseKind::Walk, walking_from, all.len());
                segments.push(Segment { line: w.line, frames: begin - k..all.len() - k });
                if reached < goals.len() {
                    return Err(EngineError::Stuck {
                        line: w.line,
                        goal: reached + 1,
                        goals: goals.len(),
                    });
                }
                standing = false;
                moving = true;
            }
            Step::Act(a) => {
                let trans = models.trans.as_ref().expect("checked above");
                moving = false;
                let (root, rot) = anchor_pose(a)?;
                let into = trans.transition(&all, root, &rot)?;
                append(&mut all, into);
                mark(&mut phases, a.line, PhaseKind::Into, begin, all.len());
                let held = all.len();
                for _ in 0..(a.hold * fps).round() as usize {
                    all.push(root, rot);
                }
                mark(&mut phases, a.line, PhaseKind::Hold, held, all.len());
                let out_from = all.len();
                // Where the real walking that ends a transition out begins, if it does.
                let mut walk_in = None;
                // Out: into the next walk's first steps, or standing if nothing follows here.
                match plan.steps.get(i + 1) {
                    // A short walk from here steps there itself (`SHORT_WALK`).
                    Some(Step::Walk(next)) if next.length < SHORT_WALK => standing = false,
                    Some(Step::Walk(next)) => {
                        // A walk that sets off behind the action's facing starts with a turn on
                        // the spot where the body stands.
                        let facing =
                            Vec3::from_array(a.facing).with_y(0.0).normalize_or(heading(&all));
                        let (_, along) = along_path(next, WALK_OUT.min(0.5 * next.length), facing);
                        if facing.angle_between(along) > SHARP_TURN {
                            turn_on_the_spot(
                                &mut all,
                                trans,
                                Vec3::from_array(a.stand),
                                facing,
                                along,
                                floor,
                            )?;
                        }
                        let walk =
                            start_walking(&all, trans, &walking, next, Vec3::from_array(a.facing))?;
                        append(&mut all, walk.transition);
                        mark(&mut phases, a.line, PhaseKind::Out, out_from, all.len());
                        walk_in = Some(all.len());
                        append(&mut all, walk.walking);
                        standing = false;
                        moving = true;
                    }
                    Some(Step::Act(_)) => standing = false,
                    _ => {
                        let (r, q) = standing_pose(&all, floor)?;
                        let t = trans.transition(&all, r, &q)?;
                        append(&mut all, t);
                        standing = true;
                    }
                }
                match walk_in {
                    None => mark(&mut phases, a.line, PhaseKind::Out, out_from, all.len()),
                    Some(w) => mark(&mut phases, a.line, PhaseKind::Walk, w, all.len()),
                }
                segments.push(Segment { line: a.line, frames: begin - k..all.len() - k });
            }
            Step::Wait(w) => {
                let trans = models.trans.as_ref().expect("checked above");
                moving = false;
                if !standing {
                    let (r, q) = standing_pose(&all, floor)?;
                    let t = trans.transition(&all, r, &q)?;
                    append(&mut all, t);
                    standing = true;
                    mark(&mut phases, w.line, PhaseKind::Out, begin, all.len());
                }
                let last = all.len() - 1;
                let (r, q) = (all.root[last], all.rotations[last]);
                let waited = all.len();
                for _ in 0..(w.duration * fps).round() as usize {
                    all.push(r, q);
                }
                mark(&mut phases, w.line, PhaseKind::Wait, waited, all.len());
                segments.push(Segment { line: w.line, frames: begin - k..all.len() - k });
            }
        }
    }
    // A script that ends walking ends standing: where its last walk was going (the walk's end
    // is bent onto it, `arrival`), facing the way the plan says.
    if !standing && let Some(trans) = models.trans.as_ref() {
        let (r, q) = match plan.steps.last() {
            Some(Step::Walk(w)) => {
                standing_pose_at(Vec3::from_array(w.to), Vec3::from_array(w.facing), floor)?
            }
            _ => standing_pose(&all, floor)?,
        };
        let t = trans.transition(&all, r, &q)?;
        let from = all.len();
        append(&mut all, t);
        let line = plan.steps.last().map(|s| s.line()).unwrap_or(0);
        mark(&mut phases, line, PhaseKind::Out, from, all.len());
        if let Some(s) = segments.last_mut() {
            s.frames.end = all.len() - k;
        }
    }
    progress(plan.steps.len(), plan.steps.len());
    let lead_in = Motion {
        fps: all.fps,
        root: all.root[..k].to_vec(),
        rotations: all.rotations[..k].to_vec(),
    };
    let generated = Motion {
        fps: all.fps,
        root: all.root[k..].to_vec(),
        rotations: all.rotations[k..].to_vec(),
    };
    let mut held = vec![false; generated.len()];
    for ph in phases.iter().filter(|ph| ph.kind == PhaseKind::Hold) {
        held[ph.frames.clone()].iter_mut().for_each(|h| *h = true);
    }
    let engine_placed = engine_placed(&phases, generated.len());
    let cx = passes::Context {
        lead_in: &lead_in,
        floor: plan.scene.floor_height,
        obstacles,
        held: &held,
        engine_placed: &engine_placed,
    };
    let motion = passes::apply(generated, &cx, &params.passes);
    Ok(Performance { motion, segments, phases })
}

/// The frames the clearance passes may move, where the engine placed the body: all but an
/// action's approach and hold, and the transition out of a hold, where the body and hands
/// are where the action put them (on the seat, on the shelf).
fn engine_placed(phases: &[Phase], frames: usize) -> Vec<bool> {
    let mut may = vec![true; frames];
    for (i, ph) in phases.iter().enumerate() {
        let after_hold = i > 0 && phases[i - 1].kind == PhaseKind::Hold;
        if matches!(ph.kind, PhaseKind::Into | PhaseKind::Hold)
            || (ph.kind == PhaseKind::Out && after_hold)
        {
            may[ph.frames.clone()].iter_mut().for_each(|m| *m = false);
        }
    }
    may
}

/// The goals WalkNet follows for a walk. The plan's last goal faces the way the body should end
/// up (towards the object it walked to), which can be across the path; WalkNet arrives along
/// the path instead, and turning to face the object is the transition's job.
fn walking_goals(w: &crate::plan::Walk) -> Vec<Goal> {
    let mut goals: Vec<Goal> = w
        .goals
        .iter()
        .map(|g| Goal {
            position: Vec3::from_array(g.position),
            tangent: Vec3::from_array(g.tangent),
        })
        .collect();
    let from = goals.len().checked_sub(2).map_or(Vec3::from_array(w.from), |i| goals[i].position);
    if let Some(last) = goals.last_mut() {
        let along = (last.position - from).with_y(0.0);
        if along.length() > 1e-3 {
            last.tangent = along.normalize();
        }
    }
    goals
}
