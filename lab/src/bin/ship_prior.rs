//! Ship a pose-prior checkpoint (developers): writes `assets/models/prior.safetensors` (the
//! VAE and the joint ranges of its training poses) and the card `assets/models/prior.ron`.
//! `cargo run --release -p choreo-lab --bin ship_prior -- CHECKPOINT_DIR [POSES] [METRICS.ron]`, POSES
//! defaulting to `data/poses.safetensors` (`choreo data poses`), METRICS being what
//! `prior_metrics --card FILE` wrote.
use choreo::body::limits::JointRanges;
use choreo::data::poses::{PoseSet, decode_pose};
use choreo::ik::model::{Prior, PriorCard};
use std::collections::BTreeMap;
use std::path::Path;

fn main() {
    let mut args = std::env::args().skip(1);
    let dir = args.next().expect("checkpoint dir");
    let dir = Path::new(&dir);
    let poses = args.next().unwrap_or_else(|| "data/poses.safetensors".into());
    let metrics: BTreeMap<String, String> = args
        .next()
        .map(|f| ron::from_str(&std::fs::read_to_string(f).unwrap()).unwrap())
        .unwrap_or_default();
    let set = PoseSet::load(Path::new(&poses)).unwrap_or_else(|e| panic!("{e}"));
    let training: Vec<_> = (0..set.len())
        .filter(|&i| !set.is_validation(i))
        .map(|i| decode_pose(set.pose(i)))
        .collect();
    let ranges = JointRanges::measure(&training);
    let state: choreo::train::prior::State =
        serde_json::from_str(&std::fs::read_to_string(dir.join("state.json")).unwrap()).unwrap();
    let mut t = BTreeMap::new();
    t.insert("steps".into(), state.step.to_string());
    t.insert("batch".into(), state.batch.to_string());
    t.insert("learning rate".into(), format!("{:e}", state.lr));
    t.insert(
        "loss".into(),
        format!(
            "rotation-matrix L2 + {} × joint-position L2 (m², by FK) + {} × KL",
            choreo::train::prior::POSITION_WEIGHT,
            state.kl_weight
        ),
    );
    t.insert("train loss".into(), format!("{:.4}", state.train_loss));
    if let Some(v) = state.validation {
        t.insert(
            "validation".into(),
            format!(
                "loss {:.4}; joints {:.2} cm, rotations {:.2}°, KL {:.1} nats",
                v.loss, v.joint_error_cm, v.rotation_error_deg, v.kl
            ),
        );
    }
    t.insert(
        "command".into(),
        format!(
            "choreo data poses && choreo train prior --steps {} --out {}",
            state.step,
            dir.display()
        ),
    );
    let card = PriorCard {
        name: "choreo pose prior (VAE, 32 latents)".into(),
        config: state.config,
        training: t,
        data: format!(
            "every clip under ../shared/mocap (Bandai-Namco Research Motion Dataset, CMU sit/stand and pick-up clips, HDM05), retargeted to SMPL-24, mirrored; walking one frame in {}, the rest one in {}; {} training poses; every tenth clip held out (`choreo data poses`). Joint ranges: 0.1/99.9 percentiles of the training poses ± {:.2} rad",
            choreo::data::poses::WALK_STRIDE, choreo::data::poses::OTHER_STRIDE, training.len(), choreo::body::limits::MARGIN
        ),
        licence: "CC BY-NC 4.0 (trained on the Bandai-Namco Research Motion Dataset among others); see assets/models/LICENSE.md".into(),
        metrics,
    };
    let out = Path::new(choreo_lab::ROOT).join("assets/models");
    std::fs::create_dir_all(&out).unwrap();
    std::fs::write(
        out.join("prior.safetensors"),
        Prior::checkpoint_to_bytes(dir, &ranges).unwrap(),
    )
    .unwrap();
    std::fs::write(out.join("prior.ron"), card.to_text("What assets/models/prior.safetensors is. Written by `cargo run --release -p choreo-lab --bin ship_prior`.")).unwrap();
    println!("shipped {} (step {}) to {}", dir.display(), state.step, out.display());
}
