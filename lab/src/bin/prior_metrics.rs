//! Evidence that the pose prior is a prior and not a blur: reconstruction of held-out clips
//! from their latent means, and poses decoded from N(0, I) checked against the data's joint
//! ranges (knees bending backwards, legs crossing), next to the held-out data itself.
//! `cargo run --release -p choreo-lab --bin prior_metrics -- [CHECKPOINT_DIR] [--card FILE]`; without a
//! checkpoint, the shipped prior. Needs `data/poses.safetensors` (`choreo data poses`).
use candle_core::Tensor;
use choreo::body::limits::JointRanges;
use choreo::body::{JOINTS, Skeleton};
use choreo::data::poses::{POSE_FEATURES, PoseSet, decode_pose};
use choreo::ik::Prior;
use glam::{Mat3, Quat, Vec3};
use std::collections::BTreeMap;

fn quats(m: &[f32]) -> [Quat; JOINTS] {
    let mut out = [Quat::IDENTITY; JOINTS];
    for j in 1..=21 {
        let r = &m[(j - 1) * 9..j * 9];
        let col = |c: usize| Vec3::new(r[c], r[3 + c], r[6 + c]);
        out[j] = Quat::from_mat3(&Mat3::from_cols(col(0), col(1), col(2))).normalize();
    }
    out
}

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let card = args.iter().position(|a| a == "--card").and_then(|i| args.get(i + 1)).cloned();
    let dir = args.iter().find(|a| !a.starts_with("--") && Some(*a) != card.as_ref()).cloned();
    let set = PoseSet::load(std::path::Path::new("data/poses.safetensors"))
        .unwrap_or_else(|e| panic!("{e}"));
    let owned;
    let prior: &Prior = match &dir {
        Some(d) => {
            let training: Vec<_> = (0..set.len())
                .filter(|&i| !set.is_validation(i))
                .map(|i| decode_pose(set.pose(i)))
                .collect();
            owned = Prior::load(std::path::Path::new(d), JointRanges::measure(&training)).unwrap();
            &owned
        }
        None => Prior::shipped().unwrap(),
    };
    let s = Skeleton::get();
    let held: Vec<usize> = (0..set.len()).filter(|&i| set.is_validation(i)).collect();
    // Reconstruction from the latent means.
    let (mut joint, mut n) = (0.0f64, 0usize);
    let mut max_joint = 0.0f32;
    for chunk in held.chunks(1024) {
        let data: Vec<f32> = chunk.iter().flat_map(|&i| set.pose(i).to_vec()).collect();
        let x = Tensor::from_vec(data, (chunk.len(), POSE_FEATURES), &prior.device).unwrap();
        let (mu, _) = prior.net.encode(&x).unwrap();
        let rec: Vec<f32> =
            prior.net.decode(&mu).unwrap().flatten_all().unwrap().to_vec1().unwrap();
        for (k, &i) in chunk.iter().enumerate() {
            let a = s.fk(Vec3::ZERO, &decode_pose(set.pose(i))).positions;
            let b = s.fk(Vec3::ZERO, &quats(&rec[k * 21 * 9..(k + 1) * 21 * 9])).positions;
            for j in 1..JOINTS {
                let d = a[j].distance(b[j]);
                joint += d as f64;
                max_joint = max_joint.max(d);
                n += 1;
            }
        }
    }
    let mean_joint_cm = 100.0 * joint / n.max(1) as f64;
    // Violations: held-out data, then samples.
    let rate = |poses: &[[Quat; JOINTS]]| -> (f32, BTreeMap<&'static str, usize>) {
        let mut by = BTreeMap::new();
        let mut bad = 0;
        for p in poses {
            let v = prior.ranges.violations(p);
            if !v.is_empty() {
                bad += 1;
            }
            for x in v {
                *by.entry(x.joint).or_insert(0) += 1;
            }
        }
        (100.0 * bad as f32 / poses.len().max(1) as f32, by)
    };
    let held_poses: Vec<_> = held.iter().map(|&i| decode_pose(set.pose(i))).collect();
    let (held_rate, _) = rate(&held_poses);
    let mut rng = 0x1234_5678u64;
    let mut normal = || {
        let mut u = || {
            rng ^= rng << 13;
            rng ^= rng >> 7;
            rng ^= rng << 17;
            ((rng >> 11) as f64 + 1.0) / (1u64 << 53) as f64
        };
        let (a, b) = (u(), u());
        ((-2.0 * a.ln()).sqrt() * (std::f64::consts::TAU * b).cos()) as f32
    };
    let l = prior.net.config.latent;
    let samples = 2000;
    let z: Vec<f32> = (0..samples * l).map(|_| normal()).collect();
    let z = Tensor::from_vec(z, (samples, l), &prior.device).unwrap();
    let dec: Vec<f32> = prior.net.decode(&z).unwrap().flatten_all().unwrap().to_vec1().unwrap();
    let sampled: Vec<_> = (0..samples).map(|k| quats(&dec[k * 189..(k + 1) * 189])).collect();
    let (sample_rate, by) = rate(&sampled);
    // Diversity: mean distance of a sample's joints from the mean sample (a blur has none).
    let pos: Vec<_> = sampled.iter().map(|p| s.fk(Vec3::ZERO, p).positions).collect();
    let mean: Vec<Vec3> =
        (0..JOINTS).map(|j| pos.iter().map(|p| p[j]).sum::<Vec3>() / pos.len() as f32).collect();
    let spread = pos
        .iter()
        .map(|p| (1..JOINTS).map(|j| p[j].distance(mean[j])).sum::<f32>() / 23.0)
        .sum::<f32>()
        / pos.len() as f32;
    let data_pos: Vec<_> = held_poses.iter().map(|p| s.fk(Vec3::ZERO, p).positions).collect();
    let dmean: Vec<Vec3> = (0..JOINTS)
        .map(|j| data_pos.iter().map(|p| p[j]).sum::<Vec3>() / data_pos.len() as f32)
        .collect();
    let dspread = data_pos
        .iter()
        .map(|p| (1..JOINTS).map(|j| p[j].distance(dmean[j])).sum::<f32>() / 23.0)
        .sum::<f32>()
        / data_pos.len() as f32;
    let lines = [
        (
            "held-out reconstruction".to_string(),
            format!(
                "{} poses of held-out clips: mean joint error {mean_joint_cm:.2} cm, max {:.1} cm (from the latent means, root fixed)",
                held.len(),
                100.0 * max_joint
            ),
        ),
        (
            "joint ranges".to_string(),
            format!(
                "{sample_rate:.1}% of {samples} poses decoded from N(0, I) leave the data's joint ranges ({:?}), against {held_rate:.1}% of held-out data poses",
                by
            ),
        ),
        (
            "diversity".to_string(),
            format!(
                "samples spread {:.1} cm per joint around their mean, held-out data {:.1} cm",
                100.0 * spread,
                100.0 * dspread
            ),
        ),
    ];
    for (k, v) in &lines {
        println!("{k}: {v}");
    }
    if let Some(f) = card {
        let m: BTreeMap<String, String> = lines.into_iter().collect();
        std::fs::write(
            f,
            ron::ser::to_string_pretty(&m, ron::ser::PrettyConfig::default()).unwrap(),
        )
        .unwrap();
    }
}
