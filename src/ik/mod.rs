//! Anchor poses from action keypoints (paper §3.3): search the pose prior's latent space, the
//! root position and the root orientation for the pose whose joints land on the keypoints.
//! Gradients come from candle's autograd through the prior's decoder and forward kinematics.
//!
//! The loss, per candidate: squared keypoint distances (m²) + a pull of the latent toward the
//! prior's origin + a pull of the pelvis toward upright + the floor (no foot joint below its
//! standing height, nothing else below the floor) + the seat (a seated pelvis does not sink
//! below its seat). Several candidates start from different latents, pelvis heights and
//! tilts, are optimized together as one batch, and the best is kept.
//!
//! Foot keypoints (`left_foot`, `right_foot`, ankles) name where the foot stands: the joint is
//! as far above its keypoint as it is above the floor when standing.

pub mod model;
mod solver;

pub use crate::anchors::Verdict;
use crate::body::joints::JOINT_NAMES;
use crate::body::limits::Violation;
use crate::body::{JOINTS, Skeleton};
use crate::nets::adam::Adam;
use crate::nets::fk::{Fk, mat3_mul};
use crate::nets::rotation::about_axis;
use candle_core::{D, DType, Result, Tensor, Var};
use glam::{Mat3, Quat, Vec3};
pub use model::Prior;
pub use solver::AnchorSolver;

#[derive(Clone, Debug)]
pub struct Problem {
    /// Joint index → where it must be (world, metres).
    pub keypoints: Vec<(usize, Vec3)>,
    /// Horizontal direction the body faces.
    pub facing: Vec3,
    pub floor: f32,
    /// The seat surface's height, if the pose sits on something.
    pub seat: Option<f32>,
    /// A pose to start one candidate from (local rotations; e.g. the last walking frame).
    pub seed: Option<[Quat; JOINTS]>,
}

#[derive(Clone, Copy, Debug)]
pub struct Options {
    pub candidates: usize,
    pub iterations: usize,
    /// Largest keypoint error (m) of a met anchor.
    pub threshold: f32,
    /// Weight of the pull of the latent toward the prior's origin (per latent dimension).
    pub latent_weight: f64,
    /// The fraction of `latent_weight` left at the last step.
    pub latent_floor: f64,
    /// Adam's learning rate at the first step; it falls along a cosine to 4% of it.
    pub learning_rate: f64,
}

impl Default for Options {
    fn default() -> Self {
        Options {
            candidates: 8,
            iterations: 200,
            threshold: 0.05,
            latent_weight: W_LATENT,
            latent_floor: 0.1,
            learning_rate: 0.05,
        }
    }
}

#[derive(Clone, Debug)]
pub struct Solution {
    pub root: Vec3,
    /// Local rotations; joint 0's is the root's world orientation.
    pub rotations: [Quat; JOINTS],
    /// Per keypoint (joint index), the distance (m) from its target.
    pub errors: Vec<(usize, f32)>,
    /// Deepest a foot joint goes below its standing height, or any joint below the floor (m, ≥ 0).
    pub below_floor: f32,
    pub violations: Vec<Violation>,
    pub verdict: Verdict,
}

/// Height above the floor of a joint standing in the rest pose, for foot joints; zero otherwise.
pub fn standing_height(joint: usize) -> f32 {
    let s = Skeleton::get();
    if matches!(JOINT_NAMES[joint], "left_foot" | "right_foot" | "left_ankle" | "right_ankle") {
        s.rest[joint].y - s.rest[10].y.min(s.rest[11].y).min(0.0)
    } else {
        0.0
    }
}

const FOOT_JOINTS: [usize; 4] = [7, 8, 10, 11];
/// How far (m) the sole may sink into the floor.
const SOLE_SLACK: f32 = 0.0;

/// Points of the soles, as (joint, offset from the joint in its rest frame): each foot's heel,
/// toe tip and inner and outer edge, from the body mesh's vertices near the floor. A foot joint
/// at its standing height can still be tilted into the floor; these cannot.
pub fn sole_points() -> &'static [(usize, Vec3)] {
    static P: std::sync::OnceLock<Vec<(usize, Vec3)>> = std::sync::OnceLock::new();
    P.get_or_init(|| {
        let mesh = crate::body::mesh::BodyMesh::get();
        let rest = &Skeleton::get().rest;
        let mut out = Vec::new();
        for (ankle, foot) in [(7usize, 10usize), (8, 11)] {
            let sole: Vec<usize> = (0..mesh.positions.len())
                .filter(|&i| {
                    [ankle, foot].contains(&(mesh.joints[i][0] as usize))
                        && mesh.weights[i][0] > 0.5
                        && mesh.positions[i].y < 0.02
                })
                .collect();
            let pick = |key: &dyn Fn(Vec3) -> f32| {
                sole.iter()
                    .copied()
                    .max_by(|&a, &b| key(mesh.positions[a]).total_cmp(&key(mesh.positions[b])))
            };
            for key in [
                &(|p: Vec3| -p.z) as &dyn Fn(Vec3) -> f32,
                &|p: Vec3| p.z,
                &|p: Vec3| p.x,
                &|p: Vec3| -p.x,
            ] {
                if let Some(i) = pick(key) {
                    let j = mesh.joints[i][0] as usize;
                    out.push((j, mesh.positions[i] - rest[j]));
                }
            }
        }
        out
    })
}
/// How far (m) a foot joint may dip below its standing height before it is "below the floor".
const FLOOR_SLACK: f32 = 0.005;
/// Weights of the loss terms (see the module doc).
const W_LATENT: f64 = 1e-3;
const W_TILT: f64 = 1e-3;
const W_FLOOR: f64 = 10.0;
const W_SEAT: f64 = 10.0;
/// The pelvis joint rests at least this far above a seat.
const PELVIS_OVER_SEAT_MIN: f32 = 0.07;
const PELVIS_HEIGHTS: [f32; 4] = [0.88, 0.72, 0.55, 0.42];
const PITCHES: [f32; 4] = [0.0, 0.35, 0.0, 0.7];

fn rng_normal(state: &mut u64) -> f32 {
    let mut u = || {
        *state ^= *state << 13;
        *state ^= *state >> 7;
        *state ^= *state << 17;
        ((*state >> 11) as f64 + 1.0) / (1u64 << 53) as f64
    };
    let (a, b) = (u(), u());
    ((-2.0 * a.ln()).sqrt() * (std::f64::consts::TAU * b).cos()) as f32
}

fn yaw(facing: Vec3) -> f32 {
    facing.x.atan2(facing.z)
}

/// Solve one anchor.
///
/// Its tensors are a few dozen numbers, so it is fastest on one thread: the `choreo` binary
/// sets `RAYON_NUM_THREADS=1` for everything but training (see `main.rs`), and callers that
/// solve many anchors run solves side by side instead (`lang::anchors`).
pub fn solve(prior: &Prior, problem: &Problem, opts: &Options) -> Result<Solution> {
    let dev = &prior.device;
    let n = opts.candidates.max(1);
    let latent = prior.net.config.latent;
    let floor = problem.floor;
    let targets: Vec<(usize, Vec3)> =
        problem.keypoints.iter().map(|&(j, p)| (j, p + Vec3::Y * standing_height(j))).collect();

    // Starting points.
    let mut rng = 0x5EED_1234_u64;
    let mut z0 = vec![0f32; n * latent];
    for c in 1..n {
        for v in &mut z0[c * latent..(c + 1) * latent] {
            *v = 0.8 * rng_normal(&mut rng);
        }
    }
    if let (Some(seed), true) = (&problem.seed, n > 1) {
        let enc = Tensor::from_slice(
            &crate::motion::pose::encode_pose(seed),
            (1, crate::motion::pose::POSE_FEATURES),
            dev,
        )?;
        let mu: Vec<f32> = prior.net.encode(&enc)?.0.flatten_all()?.to_vec1()?;
        z0[latent..2 * latent].copy_from_slice(&mu);
    }
    let pelvis_target = targets.iter().find(|(j, _)| *j == 0).map(|t| t.1);
    let centre = if targets.is_empty() {
        Vec3::ZERO
    } else {
        targets.iter().map(|t| t.1).sum::<Vec3>() / targets.len() as f32
    };
    let feet: Vec<Vec3> =
        targets.iter().filter(|(j, _)| FOOT_JOINTS.contains(j)).map(|t| t.1).collect();
    let base =
        if !feet.is_empty() { feet.iter().sum::<Vec3>() / feet.len() as f32 } else { centre };
    let mut root0 = Vec::with_capacity(n * 3);
    let mut angles0 = Vec::with_capacity(n * 3);
    for c in 0..n {
        let p = match pelvis_target {
            Some(p) => p,
            None => Vec3::new(base.x, floor + PELVIS_HEIGHTS[c % PELVIS_HEIGHTS.len()], base.z),
        };
        root0.extend(p.to_array());
        angles0.extend([yaw(problem.facing), PITCHES[c % PITCHES.len()], 0.0]);
    }
    let z = Var::from_vec(z0, (n, latent), dev)?;
    let root = Var::from_vec(root0, (n, 3), dev)?;
    let angles = Var::from_vec(angles0, (n, 3), dev)?;
    let fk = Fk::new(Skeleton::get(), dev)?;
    let soles = sole_points();
    let sole_joints: Vec<usize> = soles.iter().map(|s| s.0).collect();
    let sole_joint_idx = Tensor::from_vec(
        sole_joints.iter().map(|&j| j as u32).collect::<Vec<_>>(),
        soles.len(),
        dev,
    )?;
    // `[1, s, 1, 3]`: the offsets as rows, to meet row 1 (height) of each joint's rotation.
    let sole_offsets = Tensor::from_vec(
        soles.iter().flat_map(|s| s.1.to_array()).collect::<Vec<_>>(),
        (1, soles.len(), 1, 3),
        dev,
    )?;

    let idx: Vec<u32> = targets.iter().map(|t| t.0 as u32).collect();
    let idx = Tensor::from_vec(idx.clone(), idx.len(), dev)?;
    let goal: Vec<f32> = targets.iter().flat_map(|t| t.1.to_array()).collect();
    let goal = Tensor::from_vec(goal, (1, targets.len(), 3), dev)?;
    // Lowest allowed height of every joint: foot joints their standing height, others 2 cm.
    let lowest: Vec<f32> = (0..JOINTS)
        .map(|j| {
            floor + if FOOT_JOINTS.contains(&j) { standing_height(j) - FLOOR_SLACK } else { 0.02 }
        })
        .collect();
    let lowest = Tensor::from_vec(lowest, (1, JOINTS), dev)?;
    let seat_min = problem.seat.map(|s| s + PELVIS_OVER_SEAT_MIN);

    // Positions `[n, 24, 3]`, sole heights `[n, soles]`, root rotation, local rotations.
    let forward =
        |z: &Tensor, root: &Tensor, angles: &Tensor| -> Result<(Tensor, Tensor, Tensor, Tensor)> {
            let axis = |k: usize, a: usize| about_axis(&angles.narrow(1, k, 1)?.squeeze(1)?, a);
            let r = mat3_mul(&mat3_mul(&axis(0, 1)?, &axis(1, 0)?)?, &axis(2, 2)?)?;
            let local = prior.net.decode(z)?;
            let posed = fk.forward(&r, root, &local)?;
            // Only the soles' heights: row 1 of each joint's rotation times the offset, plus the
            // joint's height.
            let up = posed
                .rotations_of(&sole_joints, dev)?
                .narrow(2, 1, 1)?
                .broadcast_mul(&sole_offsets)?
                .sum(D::Minus1)?
                .squeeze(2)?;
            let sole =
                (posed.positions.index_select(&sole_joint_idx, 1)?.narrow(2, 1, 1)?.squeeze(2)?
                    + up)?;
            Ok((posed.positions, sole, r, local))
        };
    // Per-candidate loss `[n]`.
    let losses = |z: &Tensor,
                  root: &Tensor,
                  angles: &Tensor,
                  latent_weight: f64|
     -> Result<(Tensor, Tensor)> {
        let (pos, sole, _, _) = forward(z, root, angles)?;
        let key = if targets.is_empty() {
            Tensor::zeros(n, DType::F32, dev)?
        } else {
            pos.index_select(&idx, 1)?
                .broadcast_sub(&goal)?
                .sqr()?
                .sum(D::Minus1)?
                .sum(D::Minus1)?
        };
        let lat = (z.sqr()?.sum(D::Minus1)? * (latent_weight / latent as f64))?;
        let tilt = (angles.narrow(1, 1, 2)?.sqr()?.sum(D::Minus1)? * W_TILT)?;
        let heights = pos.narrow(2, 1, 1)?.squeeze(2)?;
        let under = (lowest.broadcast_sub(&heights)?.relu()?.sqr()?.sum(D::Minus1)?
            + (sole.neg()? + (floor - SOLE_SLACK) as f64)?.relu()?.sqr()?.sum(D::Minus1)?)?;
        let mut total = ((&key + lat)? + tilt)?;
        total = (total + (under * W_FLOOR)?)?;
        if let Some(s) = seat_min {
            let sink = (heights.narrow(1, 0, 1)?.squeeze(1)?.neg()? + s as f64)?.relu()?.sqr()?;
            total = (total + (sink * W_SEAT)?)?;
        }
        Ok((total, key))
    };

    let mut adam = Adam::new(
        vec![
            ("z".into(), z.clone()),
            ("root".into(), root.clone()),
            ("angles".into(), angles.clone()),
        ],
        0.05,
    )?;
    let iters = opts.iterations.max(1);
    for i in 0..iters {
        // Cosine decay to 4%: big moves first, then settling onto the keypoints.
        let t = i as f64 / iters as f64;
        adam.lr =
            opts.learning_rate * (0.04 + 0.96 * 0.5 * (1.0 + (std::f64::consts::PI * t).cos()));
        // The pull toward the prior's origin relaxes to a tenth: natural poses first, then
        // the last centimetres to the keypoints.
        let w = opts.latent_weight * (opts.latent_floor + (1.0 - opts.latent_floor) * (1.0 - t));
        let (total, _) = losses(z.as_tensor(), root.as_tensor(), angles.as_tensor(), w)?;
        adam.backward_step(&total.sum_all()?)?;
    }
    let (total, _) = losses(
        z.as_tensor(),
        root.as_tensor(),
        angles.as_tensor(),
        opts.latent_weight * opts.latent_floor,
    )?;
    let total: Vec<f32> = total.to_vec1()?;
    let best = (0..n).min_by(|&a, &b| total[a].total_cmp(&total[b])).unwrap_or(0);

    // The chosen candidate, back in glam.
    let (_, _, r, local) = forward(
        &z.as_tensor().narrow(0, best, 1)?,
        &root.as_tensor().narrow(0, best, 1)?,
        &angles.as_tensor().narrow(0, best, 1)?,
    )?;
    let m: Vec<f32> = r.flatten_all()?.to_vec1()?;
    let local: Vec<f32> = local.flatten_all()?.to_vec1()?;
    let quat_of = |m: &[f32]| {
        // Row-major 3×3 → columns.
        let col = |c: usize| Vec3::new(m[c], m[3 + c], m[6 + c]);
        Quat::from_mat3(&Mat3::from_cols(col(0), col(1), col(2))).normalize()
    };
    let mut rotations = [Quat::IDENTITY; JOINTS];
    rotations[0] = quat_of(&m);
    for j in 1..=21 {
        rotations[j] = quat_of(&local[(j - 1) * 9..j * 9]);
    }
    let root_pos =
        Vec3::from_slice(&root.as_tensor().narrow(0, best, 1)?.flatten_all()?.to_vec1::<f32>()?);
    Ok(judge(prior, problem, opts, root_pos, rotations))
}

/// Errors, floor, joint ranges and the verdict of a pose against its problem.
pub fn judge(
    prior: &Prior,
    problem: &Problem,
    opts: &Options,
    root: Vec3,
    rotations: [Quat; JOINTS],
) -> Solution {
    let world = Skeleton::get().fk(root, &rotations);
    let pos = world.positions;
    let errors: Vec<(usize, f32)> = problem
        .keypoints
        .iter()
        .map(|&(j, p)| (j, pos[j].distance(p + Vec3::Y * standing_height(j))))
        .collect();
    let mut below = (0.0f32, 0usize);
    for j in 0..JOINTS {
        let depth = if FOOT_JOINTS.contains(&j) {
            problem.floor + standing_height(j) - FLOOR_SLACK - pos[j].y
        } else {
            problem.floor - pos[j].y
        };
        if depth > below.0 {
            below = (depth, j);
        }
    }
    for &(j, offset) in sole_points() {
        let depth = problem.floor - SOLE_SLACK - (pos[j] + world.rotations[j] * offset).y;
        if depth > below.0 {
            below = (depth, j);
        }
    }
    let violations = prior.ranges.violations(&rotations);
    let worst = errors.iter().copied().max_by(|a, b| a.1.total_cmp(&b.1));
    let verdict = match (worst, violations.first()) {
        (Some((j, e)), _) if e > opts.threshold => {
            Verdict::Missed { joint: JOINT_NAMES[j], error: e }
        }
        _ if below.0 > 0.02 => Verdict::BelowFloor { joint: JOINT_NAMES[below.1], depth: below.0 },
        (_, Some(v)) => Verdict::Unnatural(v.clone()),
        _ => Verdict::Met,
    };
    Solution { root, rotations, errors, below_floor: below.0, violations, verdict }
}

/// The seat a set of keypoints implies: a pelvis keypoint more than 0.25 m below its standing
/// height, with the feet on the floor, rests on something `pelvis_over_seat` below it.
pub fn seat_of(keypoints: &[(usize, Vec3)], floor: f32) -> Option<f32> {
    let b = crate::body::dimensions::MAKEHUMAN;
    let pelvis = keypoints.iter().find(|k| k.0 == 0)?.1;
    let feet_down =
        keypoints.iter().filter(|k| FOOT_JOINTS.contains(&k.0)).all(|k| k.1.y - floor < 0.05);
    (pelvis.y - floor < b.pelvis_height - 0.25 && feet_down)
        .then_some(pelvis.y - b.pelvis_over_seat)
}
