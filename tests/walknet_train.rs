//! WalkNet training on the real walking fixture with a tiny network: the cache builds, one
//! step reaches every parameter, steps lower the loss, and a checkpointed run resumes where
//! it stopped.

use choreo::data::dataset;
use choreo::nets::walknet::WalkNetConfig;
use choreo::train::walknet::{Options, Trainer};
use std::path::Path;

fn fixture_dataset() -> dataset::Dataset {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/fixtures/mocap/bandai");
    let (ds, summary) = dataset::build(&dir, |_, _| {}).unwrap();
    assert_eq!(summary.clips, 1);
    assert_eq!(ds.clips(), 2, "the clip and its mirror");
    // Each clip ends at the origin facing +Z.
    for c in 0..ds.clips() {
        let last = ds.clip(c).last().unwrap();
        assert!(last[0].abs() < 1e-4 && last[2].abs() < 1e-4);
    }
    ds
}

fn opts(dir: &Path) -> Options {
    Options {
        config: WalkNetConfig::TINY,
        steps: 0,
        batch: 8,
        lr: 1e-3,
        dir: dir.to_path_buf(),
        checkpoint_every: 5,
        validate_every: 5,
        seed: 3,
        input_noise: 0.0,
        rollout: 0,
        foot_weight: 0.0,
        contact_weight: 0.0,
        clip_grad_norm: None,
    }
}

#[test]
fn a_training_step_reaches_every_parameter_and_steps_lower_the_loss() {
    let mut ds = fixture_dataset();
    ds.validation = vec![false, true];
    let dir = std::env::temp_dir().join(format!("choreo-walknet-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let mut t = Trainer::new(&opts(&dir), &ds).unwrap();
    let before = t.validate(&ds).unwrap();
    let (_, touched) = t.step(&ds).unwrap();
    assert_eq!(touched, t.adam.var_count(), "every parameter receives a gradient");
    for _ in 0..120 {
        t.step(&ds).unwrap();
    }
    let after = t.validate(&ds).unwrap();
    assert!(after < before * 0.8, "validation loss {before:.4} → {after:.4}");

    // Stop, resume: the state and the weights come back.
    t.checkpoint(&dir).unwrap();
    let step = t.state.step;
    let resumed = Trainer::new(&opts(&dir), &ds).unwrap();
    assert_eq!(resumed.state.step, step);
    let mut resumed = resumed;
    let again = resumed.validate(&ds).unwrap();
    assert!((again - after).abs() < 1e-4 * after.abs().max(1.0), "{again} vs {after}");
}

#[test]
fn training_on_its_own_rollouts_reaches_every_parameter_and_lowers_the_rollout_loss() {
    let mut ds = fixture_dataset();
    ds.validation = vec![false, true];
    let dir = std::env::temp_dir().join(format!("choreo-walknet-rollout-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let mut t = Trainer::new(&Options { rollout: 4, ..opts(&dir) }, &ds).unwrap();
    let before = t.validate_rollout(&ds).unwrap();
    let (_, touched) = t.step(&ds).unwrap();
    assert_eq!(
        touched,
        t.adam.var_count(),
        "the rolled-out frames carry no gradient, the loss on what follows does"
    );
    for _ in 0..80 {
        t.step(&ds).unwrap();
    }
    let after = t.validate_rollout(&ds).unwrap();
    assert!(
        after < before * 0.8,
        "validation loss after {} own frames {before:.4} → {after:.4}",
        choreo::train::walknet::VALIDATION_ROLLOUT
    );
    t.checkpoint(&dir).unwrap();
    let state: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("state.json")).unwrap()).unwrap();
    assert_eq!(state["rollout"], 4, "the checkpoint records how it was trained");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn the_foot_terms_reach_every_parameter_and_keep_planted_feet_stiller_than_the_feature_loss_alone()
{
    let mut ds = fixture_dataset();
    ds.validation = vec![false, true];
    let slide_after = |foot: bool| {
        let dir =
            std::env::temp_dir().join(format!("choreo-walknet-feet-{foot}-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        let o = if foot {
            Options { foot_weight: 1.0, contact_weight: 5.0, ..opts(&dir) }
        } else {
            opts(&dir)
        };
        let mut t = Trainer::new(&o, &ds).unwrap();
        let (_, touched) = t.step(&ds).unwrap();
        assert_eq!(
            touched,
            t.adam.var_count(),
            "every parameter receives a gradient (foot terms {foot})"
        );
        for _ in 0..80 {
            t.step(&ds).unwrap();
        }
        let slide = t.validate_planted_slide(&ds).unwrap();
        t.checkpoint(&dir).unwrap();
        let state: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(dir.join("state.json")).unwrap())
                .unwrap();
        assert_eq!(
            state["contact_weight"],
            if foot { 5.0 } else { 0.0 },
            "the checkpoint records the loss it trained with"
        );
        let _ = std::fs::remove_dir_all(&dir);
        slide
    };
    let (plain, with_feet) = (slide_after(false), slide_after(true));
    eprintln!(
        "planted feet slide: {plain:.2} cm (feature loss), {with_feet:.2} cm (with the foot terms)"
    );
    assert!(
        with_feet < plain * 0.9,
        "planted feet slide {plain:.2} cm with the feature loss alone, {with_feet:.2} cm with the foot terms"
    );
}

#[test]
fn a_root_velocity_net_trains_every_parameter() {
    let mut ds = fixture_dataset();
    ds.validation = vec![false, true];
    let dir = std::env::temp_dir().join(format!("choreo-walknet-steps-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let config = WalkNetConfig { root_velocity: true, ..WalkNetConfig::TINY };
    let mut t = Trainer::new(&Options { config, ..opts(&dir) }, &ds).unwrap();
    let before = t.validate(&ds).unwrap();
    let (_, touched) = t.step(&ds).unwrap();
    assert_eq!(touched, t.adam.var_count(), "every parameter receives a gradient");
    for _ in 0..120 {
        t.step(&ds).unwrap();
    }
    let after = t.validate(&ds).unwrap();
    assert!(after < before * 0.8, "validation loss {before:.4} → {after:.4}");
    let _ = std::fs::remove_dir_all(&dir);
}
