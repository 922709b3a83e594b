//! TransNet training on the real mocap fixtures with a tiny network: the cache takes every
//! clip, one step reaches every parameter, steps lower the masked-frame loss, the curriculum
//! grows the mask to every infilled frame, and a checkpointed run resumes where it stopped.

use choreo::data::dataset;
use choreo::nets::transnet::TransNetConfig;
use choreo::train::transnet::{Options, Trainer};
use std::path::Path;

fn fixture_dataset() -> dataset::Dataset {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/fixtures/mocap");
    let (mut ds, summary) =
        dataset::build_all(&dir, TransNetConfig::TINY.frames, |_, _| {}).unwrap();
    assert_eq!(summary.clips, 3, "the walk, the reach and the grab");
    // Hold out the HDM05 grab (and its mirror).
    ds.validation = ds.names.iter().map(|n| n.starts_with("HDM")).collect();
    ds
}

fn opts(dir: &Path) -> Options {
    Options {
        config: TransNetConfig::TINY,
        steps: 0,
        batch: 8,
        lr: 2e-3,
        dir: dir.to_path_buf(),
        checkpoint_every: 5,
        seed: 3,
        curriculum: 60,
        input_noise: 0.0,
        velocity_weight: 1.0,
        foot_weight: 0.0,
        contact_weight: 0.0,
    }
}

#[test]
fn a_transnet_step_reaches_every_parameter_and_steps_lower_the_loss() {
    let ds = fixture_dataset();
    let dir = std::env::temp_dir().join(format!("choreo-transnet-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let mut t = Trainer::new(&opts(&dir), &ds).unwrap();
    assert!(
        t.masked_at(0) < t.masked_at(30) && t.masked_at(30) < t.masked_at(60),
        "the mask grows"
    );
    assert_eq!(
        t.masked_at(60),
        TransNetConfig::TINY.infilled().len(),
        "and ends covering every infilled frame"
    );
    // Measured on the windows it trains on: a tiny network on three clips does not generalize.
    let mut trained_on = ds.clone();
    trained_on.validation = ds.validation.iter().map(|v| !v).collect();
    let before = t.validate(&trained_on).unwrap();
    assert!(
        (before.loss - before.interpolation_loss).abs() < 0.05 * before.interpolation_loss,
        "an untrained network answers with the interpolation: {before:?}"
    );
    let (_, touched) = t.step(&ds).unwrap();
    assert_eq!(touched, t.adam.var_count(), "every parameter receives a gradient");
    for _ in 0..150 {
        t.step(&ds).unwrap();
    }
    let after = t.validate(&trained_on).unwrap();
    assert!(after.loss < before.loss * 0.7, "loss {:.4} → {:.4}", before.loss, after.loss);

    t.checkpoint(&dir).unwrap();
    let mut resumed = Trainer::new(&opts(&dir), &ds).unwrap();
    assert_eq!(resumed.state.step, t.state.step);
    let again = resumed.validate(&trained_on).unwrap();
    assert!(
        (again.loss - after.loss).abs() < 1e-4 * after.loss.abs().max(1.0),
        "{again:?} vs {after:?}"
    );
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn the_foot_terms_reach_every_parameter_and_keep_the_infilled_planted_feet_stiller() {
    let ds = fixture_dataset();
    let mut trained_on = ds.clone();
    trained_on.validation = ds.validation.iter().map(|v| !v).collect();
    let slide_after = |feet: bool| {
        let dir = std::env::temp_dir()
            .join(format!("choreo-transnet-feet-{feet}-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        let o = if feet {
            Options { foot_weight: 10.0, contact_weight: 50.0, ..opts(&dir) }
        } else {
            opts(&dir)
        };
        let mut t = Trainer::new(&o, &ds).unwrap();
        let (_, touched) = t.step(&ds).unwrap();
        assert_eq!(
            touched,
            t.adam.var_count(),
            "every parameter receives a gradient (foot terms {feet})"
        );
        for _ in 0..100 {
            t.step(&ds).unwrap();
        }
        let v = t.validate(&trained_on).unwrap();
        t.checkpoint(&dir).unwrap();
        let state: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(dir.join("state.json")).unwrap())
                .unwrap();
        assert_eq!(
            state["contact_weight"],
            if feet { 50.0 } else { 0.0 },
            "the checkpoint records the loss it trained with"
        );
        let _ = std::fs::remove_dir_all(&dir);
        v.planted_slide_cm.unwrap()
    };
    let (plain, with_feet) = (slide_after(false), slide_after(true));
    eprintln!(
        "infilled planted feet slide: {plain:.2} cm (feature loss), {with_feet:.2} cm (with the foot terms)"
    );
    assert!(
        with_feet < plain * 0.9,
        "planted feet slide {plain:.2} cm without the foot terms, {with_feet:.2} cm with them"
    );
}
