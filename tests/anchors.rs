//! Anchor poses by inverse kinematics on the shipped pose prior: it recovers real poses from
//! the keypoints they make, tells an impossible configuration from a possible one, and the
//! compiler turns keypoints no pose meets into a diagnostic at the statement.

use choreo::body::{JOINTS, Skeleton};
use choreo::ik::{self, Problem, Verdict, standing_height};
use choreo::lang::compile::{Options, compile_source};
use choreo::motion::canonical::yaw_of;
use glam::{Quat, Vec3};
use std::path::Path;

/// Real poses: frames of the CMU walk-up-and-reach and the HDM05 grab-high fixtures.
fn real_poses() -> Vec<(Vec3, [Quat; JOINTS])> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/fixtures/mocap");
    let mut out = Vec::new();
    for f in ["cmu/69_73_30fps.bvh.gz", "hdm05/HDM_mm_grabHighR_018_120.amc.gz"] {
        let m = choreo::data::load_motion(&dir.join(f), false).unwrap().motion;
        for i in [m.len() / 5, m.len() / 2, 4 * m.len() / 5] {
            out.push((m.root[i], m.rotations[i]));
        }
    }
    out
}

#[test]
fn the_solver_recovers_real_poses_from_their_keypoints() {
    let prior = ik::Prior::shipped().unwrap();
    let s = Skeleton::get();
    for (k, (root, rot)) in real_poses().into_iter().enumerate() {
        let p = s.fk(root, &rot).positions;
        // Two feet and a hand, as `grab` gives; feet keypoints are where the feet stand.
        let joints = [10, 11, 23];
        let keypoints: Vec<(usize, Vec3)> =
            joints.iter().map(|&j| (j, p[j] - Vec3::Y * standing_height(j))).collect();
        let floor = keypoints.iter().filter(|k| k.0 != 23).map(|k| k.1.y).fold(f32::MAX, f32::min);
        let facing = Quat::from_rotation_y(yaw_of(rot[0])) * Vec3::Z;
        let problem = Problem { keypoints, facing, floor, seat: None, seed: None };
        let sol = ik::solve(prior, &problem, &ik::Options::default()).unwrap();
        let errors: Vec<f32> = sol.errors.iter().map(|e| e.1).collect();
        let mean = errors.iter().sum::<f32>() / errors.len() as f32;
        let max = errors.iter().copied().fold(0.0, f32::max);
        assert!(mean <= 0.02 && max <= 0.05, "pose {k}: keypoint errors {errors:?}");
        assert!(sol.below_floor <= 0.02, "pose {k}: {:.3} m below the floor", sol.below_floor);
    }
}

#[test]
fn a_hand_out_of_reach_with_the_feet_wide_apart_is_not_met() {
    let prior = ik::Prior::shipped().unwrap();
    let problem = Problem {
        keypoints: vec![
            (23, Vec3::new(0.0, 2.6, 0.4)),
            (10, Vec3::new(0.75, 0.0, 0.0)),
            (11, Vec3::new(-0.75, 0.0, 0.0)),
        ],
        facing: Vec3::Z,
        floor: 0.0,
        seat: None,
        seed: None,
    };
    let sol = ik::solve(prior, &problem, &ik::Options::default()).unwrap();
    assert!(matches!(sol.verdict, Verdict::Missed { .. }), "{:?}", sol.verdict);
}

#[test]
fn a_hand_on_the_floor_under_a_standing_pelvis_is_a_diagnostic_at_the_pose() {
    let text = "pose at (3.0, -0.5) {\n  pelvis: here + (0, 0.90, 0)\n  right_hand: here + (-0.1, 0, 0.3)\n  left_foot: here + (0.11, 0, 0)\n  right_foot: here + (-0.11, 0, 0)\n}\n";
    let out = crate::common::anchored(compile_source(
        "reach.choreo",
        text.to_string(),
        None,
        &Options::default(),
    ));
    assert!(out.plan.is_none());
    let d = out
        .diagnostics
        .iter()
        .find(|d| d.code == "E0008")
        .unwrap_or_else(|| panic!("{:?}", out.diagnostics));
    assert!(d.message.contains("cannot be posed"), "{}", d.message);
    let span = d.primary.as_ref().expect("a span").span;
    assert_eq!(out.sources.line_col(span.source, span.start).0, 1, "at the pose statement");
}

#[test]
fn every_action_of_the_plan_carries_its_anchor_and_keypoint_errors() {
    let out = crate::common::anchored(compile_source(
        "demo.choreo",
        "walk_to shelf\ngrab at 1.0m\nsit on couch\n".into(),
        None,
        &Options::default(),
    ));
    assert!(!out.has_errors(), "{:?}", out.diagnostics);
    let plan = out.plan.unwrap();
    let acts: Vec<_> = plan
        .steps
        .iter()
        .filter_map(|s| if let choreo::plan::Step::Act(a) = s { Some(a) } else { None })
        .collect();
    assert_eq!(acts.len(), 2);
    for a in acts {
        let anchor = a.anchor.as_ref().expect("an anchor");
        assert_eq!(anchor.rotations.len(), JOINTS);
        assert_eq!(
            anchor.errors.keys().collect::<Vec<_>>(),
            a.keypoints.keys().collect::<Vec<_>>()
        );
        assert!(anchor.errors.values().all(|&e| e <= 0.05), "{}: {:?}", a.action, anchor.errors);
    }
    // And the RON round-trips.
    let ron = plan.to_ron();
    assert!(ron.contains("errors"));
    assert_eq!(choreo::plan::Plan::from_ron(&ron).unwrap(), plan);
}

/// A solver that knows no network: the rest pose at standing height, refusing keypoints higher
/// than `refuse_above` metres. The anchor stage must work with any `PoseSolver`.
struct RestPose {
    refuse_above: f32,
}

impl choreo::anchors::PoseSolver for RestPose {
    fn solve(
        &self,
        keypoints: &[(usize, glam::Vec3)],
    ) -> Result<choreo::anchors::LocalPose, String> {
        let verdict = if keypoints.iter().any(|(_, p)| p.y > self.refuse_above) {
            Verdict::Missed { joint: "right_hand", error: 0.3 }
        } else {
            Verdict::Met
        };
        Ok(choreo::anchors::LocalPose {
            root: glam::Vec3::new(0.0, 0.9, 0.0),
            rotations: [glam::Quat::IDENTITY; choreo::body::JOINTS],
            errors: keypoints.iter().map(|(j, _)| (*j, 0.01)).collect(),
            verdict,
        })
    }
}

#[test]
fn the_anchor_stage_runs_any_pose_solver_and_places_its_pose_where_the_action_is() {
    let script = "walk_to shelf\ngrab at 1.0m\nsit on couch\n";
    let compiled = compile_source("any.choreo", script.into(), None, &Options::default());
    assert_eq!(compiled.anchor_requests.len(), 2, "one request per action");
    let plan = compiled.plan.as_ref().expect("the front end alone compiles it");
    assert!(crate::common::acts(plan).iter().all(|a| a.anchor.is_none()));

    let mut out = compiled;
    choreo::anchors::solve(&mut out, &RestPose { refuse_above: f32::INFINITY });
    let plan = out.plan.expect("every pose met");
    for act in crate::common::acts(&plan) {
        let anchor = act.anchor.as_ref().expect("an anchor on every action");
        // The solver's pose is in the action's frame: the stage puts it at the standing point.
        let (root, stand) = (crate::common::v(anchor.root), crate::common::v(act.stand));
        assert!((root.with_y(0.0) - stand.with_y(0.0)).length() < 1e-3, "{root} at {stand}");
        assert!((root.y - 0.9).abs() < 1e-3);
    }

    // The grab's hand is 1.0 m up, the seated pelvis lower: refusing the grab is its diagnostic.
    let mut out = compile_source("any.choreo", script.into(), None, &Options::default());
    choreo::anchors::solve(&mut out, &RestPose { refuse_above: 0.9 });
    let errors: Vec<_> = out.diagnostics.iter().filter(|d| d.is_error()).collect();
    assert_eq!(
        errors.len(),
        1,
        "{:?}",
        out.diagnostics.iter().map(|d| &d.message).collect::<Vec<_>>()
    );
    assert!(errors[0].message.contains("`grab` cannot be posed"), "{}", errors[0].message);
    assert_eq!(out.sources.slice(errors[0].primary.as_ref().unwrap().span), "grab at 1.0m");
    assert!(out.plan.is_none(), "a plan with a failed anchor is no plan");
}
