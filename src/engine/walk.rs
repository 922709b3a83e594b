//! Path following with WalkNet: the last K frames are canonicalized to the current goal
//! (its position at the origin, its tangent along +Z), the network predicts the next K, the
//! first is kept (stride 1, as the paper), brought back to the scene, appended; the goal
//! advances when the body is within the switching radius.
//!
//! Stride 1 throws away K − 1 of every K predicted frames, yet each of them is a forecast of a
//! frame that a later call predicts again. With `blend` > 0 the kept frame is the weighted
//! mean, in scene space, of every forecast made of it (weight e^(−h/blend) for a forecast h
//! frames ahead). Each call's small independent error then averages out instead of showing up
//! as frame-to-frame jitter and sliding feet.

use crate::motion::Motion;
use crate::motion::canonical::Canonical;
use crate::motion::features::{FEATURES, decode_frame, encode_frame};
use crate::nav::Goal;
use crate::nets::error::ModelError;
use crate::nets::loader;
use crate::nets::walknet::{WalkNet, WalkNetConfig};
use candle_core::{Device, Result, Tensor};
use candle_nn::VarMap;
use std::path::Path;

#[derive(Clone, Copy, Debug, serde::Serialize, serde::Deserialize, PartialEq)]
#[serde(default, deny_unknown_fields)]
pub struct WalkParams {
    /// Distance (horizontal, metres) at which the next goal takes over.
    pub switch_radius: f32,
    /// Frames allowed per goal before giving up on it (a network that does not converge).
    pub max_frames_per_goal: usize,
    /// Time constant, in frames of forecast horizon, of the blend of overlapping forecasts
    /// (module doc); 0 keeps each call's first frame only.
    pub blend: f32,
    /// Frames kept from each forecast (the paper: 1). Frames are still blended where
    /// forecasts overlap; a goal switch starts a new forecast at once.
    pub stride: usize,
    /// How far ahead along the goals WalkNet is aimed (metres; `pursuit`): the pace it keeps.
    /// 0 aims at the next goal itself.
    pub lookahead: f32,
    /// How far ahead along the goals WalkNet is steered (metres; `pursuit::steer_through`):
    /// it heads for that point, with its goal still `lookahead` away. 0 steers at the
    /// lookahead itself.
    pub steer_lookahead: f32,
    /// Slowest pace (m/s, over the last second) WalkNet may fall to away from the walk's end
    /// before it reads a second of the seed walk again instead of its own frames (0: never).
    /// Its data has slow walks too, and a walk that slowed into one stayed in it: on a 200 m
    /// loop the pace held 1.3–1.5 m/s for 155 s, then fell to 0.2–0.4 m/s for good.
    pub pace_floor: f32,
    /// The fastest (m/s) the pelvis may move across its heading from one generated frame to
    /// the next, on the frames WalkNet reads back too (0: as fast as the network moves it).
    /// WalkNet's own frames jitter sideways by ±1–9 m/s, and at a corner the jitter can add up
    /// to a skid: its heading turns while its pelvis slides on the old way, 0.4–0.6 m off the
    /// path and into a table or through a door's jamb (`walk_metrics` seeds 123 and 89). Real
    /// walking never moves the pelvis across its heading faster than 0.98 m/s over the 175
    /// Bandai walking clips (`lab/src/bin/body_extent.rs`). "Across" is taken on the mean of the
    /// two frames' headings: on the new frame's alone, a fast turn counted the old way's
    /// forward motion as sideways and held it back (one 200 m loop of 24 stalled at a corner).
    pub max_sideways: f32,
    /// Metres of walking over which a walk's end is bent onto its last goal
    /// (`arrival::arrive`; 0: it ends where WalkNet's nearest frame to the goal is).
    pub arrival: f32,
}

impl Default for WalkParams {
    fn default() -> Self {
        WalkParams {
            switch_radius: 0.5,
            max_frames_per_goal: 300,
            blend: 0.0,
            stride: 1,
            lookahead: 1.5,
            steer_lookahead: 0.75,
            pace_floor: 0.8,
            max_sideways: 1.0,
            arrival: 1.0,
        }
    }
}

const SEED: &[u8] = include_bytes!("../../assets/motion/seed_walk.npz");

/// The seed walk (one second of real walking, last frame at the origin facing +Z): where
/// every walk starts from, and what a stalled walk reads again (`WalkParams::pace_floor`).
pub fn seed_walk() -> Motion {
    static WALK: std::sync::OnceLock<Motion> = std::sync::OnceLock::new();
    WALK.get_or_init(|| crate::data::amass::from_bytes("assets/motion/seed_walk.npz", SEED, false).expect("assets/motion/seed_walk.npz is built by `cargo run --release -p choreo-lab --bin make_seed`")).clone()
}

const SHIPPED_WEIGHTS: &[u8] = include_bytes!("../../assets/models/walknet.safetensors");
const SHIPPED_CARD: &str = include_str!("../../assets/models/walknet.ron");

/// What the shipped weights are: `assets/models/walknet.ron`.
pub type ModelCard = crate::nets::card::Card<WalkNetConfig>;

impl ModelCard {
    pub fn shipped() -> std::result::Result<ModelCard, ModelError> {
        ModelCard::parse("assets/models/walknet.ron", SHIPPED_CARD)
    }
}

pub struct WalkModel {
    pub net: WalkNet,
    mean: Vec<f32>,
    std: Vec<f32>,
    device: Device,
}

impl WalkModel {
    /// From a training checkpoint folder (`model.safetensors`, `stats.safetensors`, `state.json`).
    pub fn load(dir: &Path) -> std::result::Result<WalkModel, ModelError> {
        let mut w = loader::checkpoint::<WalkNet>(dir)?;
        let (mean, std) = loader::stats(&mut w.extra)?;
        Ok(WalkModel { net: w.net, mean, std, device: Device::Cpu })
    }

    /// The weights that ship in the binary (`assets/models/walknet.safetensors`, described by
    /// `walknet.ron`; trained on Bandai data, CC BY-NC 4.0).
    pub fn shipped() -> std::result::Result<WalkModel, ModelError> {
        let card = ModelCard::shipped()?;
        Self::from_bytes(card.config, SHIPPED_WEIGHTS)
    }

    /// A shipped-format model: the network's tensors plus `stats.mean` and `stats.std`.
    pub fn from_bytes(
        config: WalkNetConfig,
        bytes: &[u8],
    ) -> std::result::Result<WalkModel, ModelError> {
        let mut w = loader::shipped::<WalkNet>(config, bytes, &["stats.mean", "stats.std"])?;
        let (mean, std) = loader::stats(&mut w.extra)?;
        Ok(WalkModel { net: w.net, mean, std, device: Device::Cpu })
    }

    /// A model with fresh weights (always the same ones) and unit statistics (tests).
    pub fn untrained(config: WalkNetConfig) -> std::result::Result<WalkModel, ModelError> {
        let device = Device::Cpu;
        let varmap = VarMap::new();
        let net = WalkNet::new(config, crate::nets::seeded::var_builder(&varmap, 1, &device))?;
        Ok(WalkModel { net, mean: vec![0.0; FEATURES], std: vec![1.0; FEATURES], device })
    }

    /// The next frame after the last K frames of `m`, walking toward `goal`.
    pub fn next_frame(
        &self,
        m: &Motion,
        goal: &Goal,
    ) -> Result<(glam::Vec3, [glam::Quat; crate::body::JOINTS])> {
        let f = self.forecast(m, goal, 1)?;
        Ok(decode_frame(&f[0]))
    }

    /// The first `frames` (≤ K) of the K frames after the last K frames of `m`, walking toward
    /// `goal`, as scene-space features (rotation matrices not yet re-orthonormalized). Only
    /// those are brought back to the scene: this runs once per generated frame.
    pub fn forecast(&self, m: &Motion, goal: &Goal, frames: usize) -> Result<Vec<[f32; FEATURES]>> {
        let k = self.net.config.frames;
        let c = Canonical::of_goal(goal.position, goal.tangent);
        let start = m.len() - k;
        let window = Motion {
            fps: m.fps,
            root: m.root[start..].to_vec(),
            rotations: m.rotations[start..].to_vec(),
        };
        let canon = c.apply(&window);
        let mut data = Vec::with_capacity(k * FEATURES);
        for i in 0..k {
            let f = encode_frame(canon.root[i], &canon.rotations[i]);
            data.extend((0..FEATURES).map(|j| (f[j] - self.mean[j]) / self.std[j]));
        }
        let x = Tensor::from_vec(data, (1, k, FEATURES), &self.device)?;
        let y = self.net.forward(&x)?.get(0)?.narrow(0, 0, frames.clamp(1, k))?.to_vec2::<f32>()?;
        Ok(y.iter()
            .map(|row| {
                let mut f = [0.0; FEATURES];
                for j in 0..FEATURES {
                    f[j] = row[j] * self.std[j] + self.mean[j];
                }
                c.invert_features(&mut f);
                f
            })
            .collect())
    }
}

/// `root`, the pelvis one frame after `previous`, moved back along the body's sideways axis
/// (of `facing`, the root rotation) to within `max` metres of it that way (`max` 0: as it is).
fn capped_sideways(
    previous: glam::Vec3,
    root: glam::Vec3,
    facing: glam::Quat,
    max: f32,
) -> glam::Vec3 {
    if max <= 0.0 {
        return root;
    }
    let across = glam::Vec3::Y.cross((facing * glam::Vec3::Z).with_y(0.0)).normalize_or_zero();
    let sideways = (root - previous).dot(across);
    root - across * (sideways - sideways.clamp(-max, max))
}

/// A goal the body has walked past counts as reached within this distance (metres).
const PASSED_RADIUS: f32 = 1.0;

/// Goals this close behind the seed's last frame (along their tangents) count as walked.
const START_PASSED_RADIUS: f32 = 2.5;

/// How close the walk must come to its last goal to end there (metres).
const FINAL_REACH: f32 = 0.5;

/// How far past the last goal WalkNet is aimed (metres): a goal spacing.
const FINAL_LOOKAHEAD: f32 = 1.0;

/// A stalled walk this close to its end (metres) walks on as it is: it is arriving.
const REFRESH_CLEAR_OF_END: f32 = 2.0;

/// How far past its closest approach to the final goal a walk goes before it is cut there
/// (enough that the noise of a few frames does not end the walk early).
const FINAL_OVERSHOOT: f32 = 0.25;

/// Goals more than this far round from the body's heading are out of WalkNet's reach: its
/// data turns at most ~50 °/s while walking, and has no turning on the spot.
const MAX_GOAL_ANGLE: f32 = std::f32::consts::FRAC_PI_3;

/// A goal the network can walk to: the goal itself, or, when it lies too far round (behind
/// the body after a walk that ended facing elsewhere), a stand-in 1.2 m ahead turned
/// `MAX_GOAL_ANGLE` towards it, so that the body turns on an arc instead of stalling.
fn steer(m: &Motion, goal: Goal) -> Goal {
    let last = m.len() - 1;
    let here = m.root[last].with_y(0.0);
    let heading = (m.rotations[last][0] * glam::Vec3::Z).with_y(0.0).normalize_or(glam::Vec3::Z);
    let to_goal = (goal.position.with_y(0.0) - here).normalize_or(heading);
    let angle = heading.cross(to_goal).y.atan2(heading.dot(to_goal));
    // Near a goal, its direction swings as the body passes: only far goals are steered to.
    if angle.abs() <= MAX_GOAL_ANGLE || here.distance(goal.position.with_y(0.0)) < 1.0 {
        return goal;
    }
    let dir = glam::Quat::from_rotation_y(MAX_GOAL_ANGLE * angle.signum()) * heading;
    Goal { position: here + dir * 1.2, tangent: dir }
}

/// Walk from a seed (at least K frames, already placed in the scene) through the goals.
/// Returns the generated frames (without the seed) and how many goals were reached.
pub fn follow(
    model: &WalkModel,
    seed: &Motion,
    goals: &[Goal],
    params: WalkParams,
) -> Result<(Motion, usize)> {
    let k = model.net.config.frames;
    if seed.len() < k {
        return Err(candle_core::Error::Msg(format!(
            "the seed motion has {} frames; WalkNet needs {k}",
            seed.len()
        )));
    }
    let mut m = seed.clone();
    let start = seed.root[seed.len() - 1];
    // Goals the seed has already walked past (a walk that begins with real walking placed
    // along its path): aimed at, they would turn the body round.
    let mut reached = 0;
    while reached + 1 < goals.len() {
        let g = &goals[reached];
        let behind = (start - g.position).with_y(0.0);
        if behind.dot(g.tangent) > 0.0 && behind.length() < START_PASSED_RADIUS {
            reached += 1;
        } else {
            break;
        }
    }
    let mut on_goal = 0;
    // Weighted sums of the forecasts of each coming frame, and their total weights.
    let mut sums = vec![[0.0f32; FEATURES]; k];
    let mut weights = vec![0.0f32; k];
    // Nearest distance to the final goal so far, of the mean of the last frames; and of a
    // single frame, with the walk's length up to that frame.
    let mut closest = f32::MAX;
    let mut nearest = (f32::MAX, 0);
    let stride = params.stride.clamp(1, k);
    // What the network reads: the last frames of `m`, or, after a stall, real walking; and
    // the fade from the stalled frames into what the network makes of it.
    let mut feed = Motion {
        fps: m.fps,
        root: m.root[m.len() - k..].to_vec(),
        rotations: m.rotations[m.len() - k..].to_vec(),
    };
    let mut since_refresh = 0usize;
    let mut refreshed = false;
    let mut carry: Option<super::continuity::Carry> = None;
    'walk: while reached < goals.len() {
        if params.pace_floor > 0.0 && m.len() > 31 && since_refresh >= 60 {
            let n = m.len();
            let here = m.root[n - 1];
            let pace = here.with_y(0.0).distance(m.root[n - 31].with_y(0.0)) * m.fps / 30.0;
            let to_end = here.with_y(0.0).distance(goals[goals.len() - 1].position.with_y(0.0));
            if pace < params.pace_floor && to_end > REFRESH_CLEAR_OF_END {
                let heading =
                    (m.rotations[n - 1][0] * glam::Vec3::Z).with_y(0.0).normalize_or(glam::Vec3::Z);
                feed = place_seed(&seed_walk(), here, heading);
                since_refresh = 0;
                refreshed = true;
                carry = None;
            }
        }
        let g = &goals[reached];
        // The walk ends at the last goal, but WalkNet aims a little past it: it walks through
        // a goal well and has never learned to arrive at one (its goals are ahead of it).
        let aim = if params.lookahead > 0.0 {
            let from = if reached == 0 { start } else { goals[reached - 1].position };
            let body = m.root[m.len() - 1];
            if params.steer_lookahead > 0.0 && params.steer_lookahead < params.lookahead {
                let [near, far] = super::pursuit::aims(
                    body,
                    from,
                    goals,
                    reached,
                    [params.steer_lookahead, params.lookahead],
                    FINAL_LOOKAHEAD,
                );
                super::pursuit::steer_through(body, &near, &far)
            } else {
                super::pursuit::aim(body, from, goals, reached, params.lookahead, FINAL_LOOKAHEAD)
            }
        } else if reached + 1 == goals.len() {
            Goal {
                position: g.position + g.tangent.with_y(0.0).normalize_or_zero() * FINAL_LOOKAHEAD,
                tangent: g.tangent,
            }
        } else {
            g.clone()
        };
        let aim = steer(&m, aim);
        // Only the forecast frames that carry weight: all K when blending, else the stride.
        let forecast = model.forecast(&feed, &aim, if params.blend > 0.0 { k } else { stride })?;
        for (h, f) in forecast.iter().enumerate() {
            let w = if params.blend > 0.0 {
                (-(h as f32) / params.blend).exp()
            } else if h < stride {
                1.0
            } else {
                0.0
            };
            for j in 0..FEATURES {
                sums[h][j] += w * f[j];
            }
            weights[h] += w;
        }
        for _ in 0..stride {
            let mean: Vec<f32> = sums[0].iter().map(|v| v / weights[0].max(1e-12)).collect();
            sums.remove(0);
            sums.push([0.0; FEATURES]);
            weights.remove(0);
            weights.push(0.0);
            let (root, rot) = decode_frame(&mean);
            let root = capped_sideways(
                feed.root[feed.len() - 1],
                root,
                feed.rotations[feed.len() - 1][0].slerp(rot[0], 0.5),
                params.max_sideways / feed.fps,
            );
            feed.push(root, rot);
            let (mut root, mut rot) = (root, rot);
            if std::mem::take(&mut refreshed) {
                carry = super::continuity::Carry::new(&m, (root, &rot));
            }
            if let Some(c) = carry.as_mut()
                && !c.correct(&mut root, &mut rot)
            {
                carry = None;
            }
            m.push(root, rot);
            if feed.len() > 4 * k {
                feed.root.drain(..2 * k);
                feed.rotations.drain(..2 * k);
            }
            since_refresh += 1;
            on_goal += 1;
            let distance = root.with_y(0.0).distance(goals[reached].position.with_y(0.0));
            if reached + 1 == goals.len() {
                // When to stop is judged on the mean of the last few frames (single frames are
                // noisy); where, on single frames: the walk ends on the frame nearest the goal
                // among those near it, so that its noise lands the end closer, not further.
                let recent = &m.root[m.len() - 5..];
                let mean = (recent.iter().sum::<glam::Vec3>() / 5.0)
                    .with_y(0.0)
                    .distance(goals[reached].position.with_y(0.0));
                if mean < FINAL_REACH && distance < nearest.0 {
                    nearest = (distance, m.len());
                }
                if mean < closest {
                    closest = mean;
                } else if closest < FINAL_REACH && mean > closest + FINAL_OVERSHOOT {
                    m.root.truncate(nearest.1);
                    m.rotations.truncate(nearest.1);
                    reached += 1;
                    break 'walk;
                }
            } else if distance < params.switch_radius
                || (distance < PASSED_RADIUS
                    && (root - goals[reached].position).with_y(0.0).dot(goals[reached].tangent)
                        > 0.0)
            {
                // Within the radius, or already past the goal (ahead of it along its tangent,
                // not far off the path): a body that overshoots a corner goes on to the next
                // goal instead of circling back to this one.
                reached += 1;
                on_goal = 0;
                // A new goal: forecasts made for the old one no longer apply.
                break;
            }
            if on_goal >= params.max_frames_per_goal {
                break 'walk;
            }
        }
    }
    let mut out = Motion {
        fps: m.fps,
        root: m.root[seed.len()..].to_vec(),
        rotations: m.rotations[seed.len()..].to_vec(),
    };
    if reached == goals.len()
        && let Some(last) = goals.last()
    {
        super::arrival::arrive(&mut out, last.position, params.arrival);
    }
    Ok((out, reached))
}

/// Place a seed clip so that its last frame stands at `position` facing `facing`.
pub fn place_seed(seed: &Motion, position: glam::Vec3, facing: glam::Vec3) -> Motion {
    let last = seed.len() - 1;
    let c = Canonical::of_frame(seed, last);
    let at_origin = c.apply(seed);
    let target = Canonical::of_goal(position, facing);
    target.invert(&at_origin)
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::{Quat, Vec3};

    #[test]
    fn a_sideways_slide_is_capped_and_walking_forward_is_not() {
        let facing = Quat::IDENTITY; // +Z
        let from = Vec3::new(1.0, 0.9, 2.0);
        let slid = capped_sideways(from, from + Vec3::new(0.1, 0.0, 0.05), facing, 0.03);
        assert!((slid - (from + Vec3::new(0.03, 0.0, 0.05))).length() < 1e-6, "{slid}");
        let back = capped_sideways(from, from + Vec3::new(-0.1, 0.01, 0.05), facing, 0.03);
        assert!((back - (from + Vec3::new(-0.03, 0.01, 0.05))).length() < 1e-6, "{back}");
        let forward = from + Vec3::new(0.01, 0.0, 0.05);
        assert_eq!(capped_sideways(from, forward, facing, 0.03), forward);
        assert_eq!(capped_sideways(from, from + Vec3::X, facing, 0.0), from + Vec3::X);
    }
}
