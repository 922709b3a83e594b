//! The pose prior trains on real poses (the mocap fixtures) with a tiny network: the cache
//! builds from every clip, one step reaches every parameter, steps lower the loss, and a
//! checkpointed run resumes where it stopped.

use choreo::data::poses::{self, PoseSet};
use choreo::nets::prior::PriorConfig;
use choreo::train::prior::{Options, Trainer};
use std::path::Path;

fn fixture_poses() -> PoseSet {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/fixtures/mocap");
    let (mut set, summary) = poses::build(&dir, |_, _| {}).unwrap();
    assert_eq!(summary.clips, 3, "the Bandai walk, the CMU reach and the HDM05 grab");
    assert_eq!(set.names.len(), 6, "each clip and its mirror");
    // Hold out the last clip and its mirror.
    set.validation = vec![false, false, false, false, true, true];
    set
}

fn opts(dir: &Path) -> Options {
    Options {
        config: PriorConfig::TINY,
        steps: 0,
        batch: 64,
        lr: 3e-3,
        dir: dir.to_path_buf(),
        checkpoint_every: 5,
        seed: 3,
        kl_weight: 0.05,
    }
}

#[test]
fn a_prior_training_step_reaches_every_parameter_and_steps_lower_the_loss() {
    let set = fixture_poses();
    let dir = std::env::temp_dir().join(format!("choreo-prior-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let mut t = Trainer::new(&opts(&dir), &set).unwrap();
    let before = t.validate(&set, 10_000).unwrap();
    let (_, touched) = t.step(&set).unwrap();
    assert_eq!(touched, t.adam.var_count(), "every parameter receives a gradient");
    for _ in 0..150 {
        t.step(&set).unwrap();
    }
    let after = t.validate(&set, 10_000).unwrap();
    assert!(
        after.loss < before.loss * 0.7,
        "validation loss {:.4} → {:.4}",
        before.loss,
        after.loss
    );
    assert!(
        after.joint_error_cm < before.joint_error_cm,
        "joint error {:.2} → {:.2} cm",
        before.joint_error_cm,
        after.joint_error_cm
    );

    t.checkpoint(&dir).unwrap();
    let mut resumed = Trainer::new(&opts(&dir), &set).unwrap();
    assert_eq!(resumed.state.step, t.state.step);
    let again = resumed.validate(&set, 10_000).unwrap();
    assert!(
        (again.loss - after.loss).abs() < 1e-4 * after.loss.abs().max(1.0),
        "{again:?} vs {after:?}"
    );
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn the_pose_cache_survives_saving() {
    let set = fixture_poses();
    let path =
        std::env::temp_dir().join(format!("choreo-poses-{}.safetensors", std::process::id()));
    set.save(&path).unwrap();
    let back = PoseSet::load(&path).unwrap();
    assert_eq!(back.poses, set.poses);
    assert_eq!(back.clip, set.clip);
    assert_eq!(back.names, set.names);
    let _ = std::fs::remove_file(&path);
    // A truncated file is an error naming it, not a panic.
    std::fs::write(&path, b"not a safetensors file").unwrap();
    let e = PoseSet::load(&path).err().expect("an error");
    assert!(e.to_string().contains(&path.display().to_string()), "{e}");
    let _ = std::fs::remove_file(&path);
}
