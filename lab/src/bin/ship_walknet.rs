//! Ship a WalkNet checkpoint (developers): writes `assets/models/walknet.safetensors` (the
//! network and its normalization statistics) and the card `assets/models/walknet.ron`.
//! `cargo run --release -p choreo-lab --bin ship_walknet -- CHECKPOINT_DIR [METRICS.ron]`, where the
//! metrics file is a RON map of name to text, written from the output of `walk_metrics`.
use choreo::engine::walk::ModelCard;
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
    let state: choreo::train::walknet::State =
        serde_json::from_str(&std::fs::read_to_string(dir.join("state.json")).unwrap()).unwrap();
    let mut training = BTreeMap::new();
    training.insert("steps".into(), state.step.to_string());
    training.insert("batch".into(), state.batch.to_string());
    training.insert("learning rate".into(), format!("{:e}", state.lr));
    training.insert("goals".into(), state.goals.clone());
    let feet = if state.foot_weight > 0.0 || state.contact_weight > 0.0 {
        format!(
            "; plus foot terms (train::feet): {} × foot joints' positions (m²), {} × planted feet's slide (m²/frame)",
            state.foot_weight, state.contact_weight
        )
    } else {
        String::new()
    };
    training.insert("loss".into(), format!("weighted L2 on normalized features (train::walknet::loss_weights), all K output frames{feet}"));
    if let Some(s) = state.val_planted_slide_cm {
        training.insert("validation planted slide".into(), format!("{s:.2} cm/frame (RMS)"));
    }
    if let Some(r) = state.val_rollout_loss {
        training.insert("validation loss after 10 own frames".into(), format!("{r:.4}"));
    }
    training.insert("train loss".into(), format!("{:.4}", state.train_loss));
    training
        .insert("validation loss".into(), state.val_loss.map_or("-".into(), |v| format!("{v:.4}")));
    training.insert("command".into(), format!("choreo data build && choreo train walknet --size small --steps {} --out {}{}", state.step, dir.display(), if feet.is_empty() { String::new() } else { format!(" --foot-weight {} --contact-weight {} (fine-tuned from step 15,000 of checkpoints/walknet, lr {:e})", state.foot_weight, state.contact_weight, state.lr) }));
    let card = ModelCard {
        name: "WalkNet (choreo, small)".into(),
        config: state.config,
        training,
        data: "Bandai-Namco Research Motion Dataset: forward walks (walk, walk-turn-left/right, all styles), retargeted to SMPL-24, mirrored; every tenth clip held out for validation (`choreo data build`)".into(),
        licence: "CC BY-NC 4.0 (trained on the Bandai-Namco Research Motion Dataset); see assets/models/LICENSE.md".into(),
        metrics,
    };
    let out = Path::new(choreo_lab::ROOT).join("assets/models");
    std::fs::create_dir_all(&out).unwrap();
    std::fs::write(
        out.join("walknet.safetensors"),
        choreo::nets::card::checkpoint_with_stats(dir).unwrap(),
    )
    .unwrap();
    std::fs::write(out.join("walknet.ron"), card.to_text("What assets/models/walknet.safetensors is. Written by `cargo run --release -p choreo-lab --bin ship_walknet`.")).unwrap();
    println!("shipped {} (step {}) to {}", dir.display(), state.step, out.display());
}
