//! The shipped TransNet recovers masked frames of clips it never trained on
//! (`tests/fixtures/held_out`, in the transitions cache's validation split) better than linear
//! interpolation of the same frames: windows every 5 frames, all 59 frames between the 30-frame
//! seed and the anchor masked, judged by the joints' world positions.
//!
//! On a walk the network knows what happens between seed and anchor (steps), and must beat
//! interpolation clearly (shipped weights: 3.51 cm against 11.14). Setting something on the
//! floor is the known weak spot: whether, when and how deep the body bends inside the masked
//! 2 s is not in the seed or the anchor, and there the shipped network is worse than
//! interpolation (18.70 cm against 15.22); the test keeps it from getting worse still.

use choreo::body::{JOINTS, Skeleton};
use choreo::engine::transition::TransModel;
use choreo::motion::Motion;
use std::path::Path;

fn mean_joint_error(a: &Motion, b: &Motion) -> f32 {
    let s = Skeleton::get();
    let (pa, pb) = (a.positions(s), b.positions(s));
    let total: f32 = pa
        .iter()
        .zip(&pb)
        .map(|(x, y)| (0..JOINTS).map(|j| x[j].distance(y[j])).sum::<f32>())
        .sum();
    total / (pa.len() * JOINTS) as f32
}

/// Mean joint error (m) of TransNet's and of linear interpolation's frames over the clip's
/// windows.
fn recovery(clip: &str) -> (f32, f32) {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/fixtures/held_out").join(clip);
    let m = choreo::data::load_motion(&path, false).unwrap().motion;
    let model = TransModel::shipped().unwrap();
    let c = model.net.config;
    let infilled = c.infilled().len();
    assert!(m.len() >= c.frames, "{clip} has {} frames", m.len());
    let (mut net, mut linear, mut windows) = (0.0, 0.0, 0);
    for start in (0..=m.len() - c.frames).step_by(5) {
        let seed = Motion {
            fps: m.fps,
            root: m.root[start..start + c.seed].to_vec(),
            rotations: m.rotations[start..start + c.seed].to_vec(),
        };
        let anchor = start + c.frames - 1;
        let truth = Motion {
            fps: m.fps,
            root: m.root[start + c.seed..anchor].to_vec(),
            rotations: m.rotations[start + c.seed..anchor].to_vec(),
        };
        let mut out = model.transition(&seed, m.root[anchor], &m.rotations[anchor]).unwrap();
        assert_eq!(out.len(), infilled + 1, "the infilled frames, then the anchor");
        out.root.pop();
        out.rotations.pop();
        // The root in a line, each rotation by slerp, from the last seed frame to the anchor.
        let (r0, q0) = (m.root[start + c.seed - 1], m.rotations[start + c.seed - 1]);
        let mut lerp = Motion::new(m.fps);
        for i in 1..=infilled {
            let t = i as f32 / (infilled + 1) as f32;
            lerp.push(
                r0.lerp(m.root[anchor], t),
                std::array::from_fn(|j| q0[j].slerp(m.rotations[anchor][j], t)),
            );
        }
        net += mean_joint_error(&out, &truth);
        linear += mean_joint_error(&lerp, &truth);
        windows += 1;
    }
    let (net, linear) = (net / windows as f32, linear / windows as f32);
    println!(
        "{clip}, {windows} windows: TransNet {:.2} cm, linear interpolation {:.2} cm per joint",
        net * 100.0,
        linear * 100.0
    );
    (net, linear)
}

#[test]
fn masked_frames_of_a_held_out_walk_come_back_much_closer_than_linear_interpolation() {
    let (net, linear) = recovery("bandai/dataset-2_walk_normal_019.bvh.gz");
    assert!(net < 0.8 * linear, "TransNet {net} m against interpolation's {linear} m per joint");
}

#[test]
fn masked_frames_of_a_held_out_floor_reach_stay_within_30_percent_of_linear_interpolation() {
    let (net, linear) = recovery("hdm05/HDM_bk_depositFloorR_010_120.amc.gz");
    assert!(net < 1.3 * linear, "TransNet {net} m against interpolation's {linear} m per joint");
}
