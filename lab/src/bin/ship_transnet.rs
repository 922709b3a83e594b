//! Ship a TransNet checkpoint (developers): writes `assets/models/transnet.safetensors` (the
//! network and its normalization statistics) and the card `assets/models/transnet.ron`.
//! `cargo run --release -p choreo-lab --bin ship_transnet -- CHECKPOINT_DIR [METRICS.ron]`, where the
//! metrics file maps a name to a measured figure (what `chain_metrics` printed).
use choreo::engine::transition::TransCard;
use std::collections::BTreeMap;
use std::path::Path;

fn main() {
    let mut args = std::env::args().skip(1);
    let dir = args.next().expect("checkpoint dir");
    let dir = Path::new(&dir);
    let metrics: BTreeMap<String, String> = args
        .next()
        .map(|f| ron::from_str(&std::fs::read_to_string(f).unwrap()).unwrap())
        .unwrap_or_default();
    let state: choreo::train::transnet::State =
        serde_json::from_str(&std::fs::read_to_string(dir.join("state.json")).unwrap()).unwrap();
    let mut t = BTreeMap::new();
    t.insert("steps".into(), state.step.to_string());
    t.insert("batch".into(), state.batch.to_string());
    t.insert("learning rate".into(), format!("{:e}", state.lr));
    t.insert(
        "curriculum".into(),
        format!(
            "mask grown from the 4 frames before the anchor to all {} over {} steps",
            state.config.infilled().len(),
            state.curriculum
        ),
    );
    t.insert("loss".into(), format!("weighted L2 on the masked frames' normalized features + {} × the same on their frame-to-frame differences", state.velocity_weight));
    t.insert(
        "sampling".into(),
        "sit clips 20×, other clips that are not walking 3×, walking 1×".into(),
    );
    t.insert("train loss".into(), format!("{:.4}", state.train_loss));
    if let Some(v) = state.validation {
        t.insert(
            "validation".into(),
            format!(
                "{:.4} on all infilled frames of held-out windows; linear interpolation {:.4}",
                v.loss, v.interpolation_loss
            ),
        );
    }
    t.insert("command".into(), format!("choreo data transitions && choreo train transnet --size small --steps {} --out checkpoints/transnet", state.step));
    let card = TransCard {
        name: "TransNet (choreo, small)".into(),
        config: state.config,
        training: t,
        data: "every clip of at least 40 frames under ../shared/mocap (Bandai-Namco Research Motion Dataset, CMU sit/stand and pick-up clips, HDM05), retargeted to SMPL-24, mirrored; windows canonicalized to their last frame; every tenth clip held out (`choreo data transitions`)".into(),
        licence: "CC BY-NC 4.0 (trained on the Bandai-Namco Research Motion Dataset among others); see assets/models/LICENSE.md".into(),
        metrics,
    };
    let out = Path::new(choreo_lab::ROOT).join("assets/models");
    std::fs::create_dir_all(&out).unwrap();
    std::fs::write(
        out.join("transnet.safetensors"),
        choreo::nets::card::checkpoint_with_stats(dir).unwrap(),
    )
    .unwrap();
    std::fs::write(out.join("transnet.ron"), card.to_text("What assets/models/transnet.safetensors is. Written by `cargo run --release -p choreo-lab --bin ship_transnet`.")).unwrap();
    println!("shipped {} (step {}) to {}", dir.display(), state.step, out.display());
}
