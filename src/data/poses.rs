//! The pose-prior training cache (`choreo data poses`): body poses from every clip under the
//! mocap folder (walking, reaching, squatting, sitting, lying down …), retargeted, mirrored,
//! as the 21 body joints' local rotations (SMPL joints 1–21; the root and the two hand joints
//! are not part of a pose, as in VPoser) in the 6D form of their first two matrix columns.
//!
//! Walking is most of the data (≈ 1,350 of ≈ 1,700 clips) and its poses repeat every step, so
//! walking clips keep one frame in [`WALK_STRIDE`] and every other clip one in
//! [`OTHER_STRIDE`]: the prior should know a crouch as well as it knows a stride. Split by clip:
//! every tenth clip, mirror included, is validation.

use super::DataError;
use crate::motion::mirror::mirror;
use std::path::Path;

pub use crate::motion::pose::{POSE_FEATURES, POSE_JOINTS, decode_pose, encode_pose};
pub const WALK_STRIDE: usize = 8;
pub const OTHER_STRIDE: usize = 2;

pub struct PoseSet {
    /// `[n, 126]`, pose after pose.
    pub poses: Vec<f32>,
    /// The clip each pose comes from (an index into `names`).
    pub clip: Vec<u32>,
    pub validation: Vec<bool>,
    pub names: Vec<String>,
}

#[derive(Debug, Default)]
pub struct Summary {
    pub clips: usize,
    pub walking_clips: usize,
    pub minutes: f32,
    pub train_poses: usize,
    pub validation_poses: usize,
}

fn is_walking(name: &str) -> bool {
    name.to_ascii_lowercase().contains("_walk")
}

pub fn build(
    dir: &Path,
    progress: impl Fn(usize, usize) + Sync,
) -> Result<(PoseSet, Summary), DataError> {
    let files = super::report::motion_files(dir);
    if files.is_empty() {
        return Err(DataError::new(
            dir.display().to_string(),
            "no motion files (.bvh, .amc, gzip or not) under it",
        ));
    }
    let loaded = super::load_all(&files, &progress);
    let mut set =
        PoseSet { poses: Vec::new(), clip: Vec::new(), validation: Vec::new(), names: Vec::new() };
    let mut summary = Summary::default();
    for (i, (f, m)) in files.iter().zip(loaded).enumerate() {
        let m = m?;
        if m.is_empty() {
            continue;
        }
        let name = f.file_name().map(|n| n.to_string_lossy().to_string()).unwrap_or_default();
        let walking = is_walking(&name);
        let stride = if walking { WALK_STRIDE } else { OTHER_STRIDE };
        let val = i % 10 == 9;
        summary.clips += 1;
        summary.walking_clips += walking as usize;
        summary.minutes += m.duration() / 60.0;
        for (k, clip) in [m.clone(), mirror(&m)].into_iter().enumerate() {
            let c = set.names.len() as u32;
            set.names.push(format!("{name}{}", if k == 1 { " (mirrored)" } else { "" }));
            set.validation.push(val);
            for r in clip.rotations.iter().step_by(stride) {
                set.poses.extend(encode_pose(r));
                set.clip.push(c);
                if val { summary.validation_poses += 1 } else { summary.train_poses += 1 }
            }
        }
    }
    Ok((set, summary))
}

impl PoseSet {
    pub fn len(&self) -> usize {
        self.clip.len()
    }

    pub fn is_empty(&self) -> bool {
        self.clip.is_empty()
    }

    pub fn pose(&self, i: usize) -> &[f32] {
        &self.poses[i * POSE_FEATURES..(i + 1) * POSE_FEATURES]
    }

    pub fn is_validation(&self, i: usize) -> bool {
        self.validation[self.clip[i] as usize]
    }

    pub fn save(&self, path: &Path) -> Result<(), DataError> {
        use safetensors::tensor::{Dtype, TensorView};
        let err = |e: String| DataError::new(path.display().to_string(), e);
        let f = |v: &[f32]| v.iter().flat_map(|x| x.to_le_bytes()).collect::<Vec<u8>>();
        let clip: Vec<f32> = self.clip.iter().map(|&c| c as f32).collect();
        let val: Vec<f32> = self.validation.iter().map(|&v| v as u8 as f32).collect();
        let data = [
            ("poses", f(&self.poses), vec![self.len(), POSE_FEATURES]),
            ("clip", f(&clip), vec![clip.len()]),
            ("validation", f(&val), vec![val.len()]),
        ];
        let views: Vec<(String, TensorView)> = data
            .iter()
            .map(|(n, b, s)| {
                Ok((
                    n.to_string(),
                    TensorView::new(Dtype::F32, s.clone(), b).map_err(|e| err(e.to_string()))?,
                ))
            })
            .collect::<Result<_, DataError>>()?;
        let meta = std::collections::HashMap::from([("names".to_string(), self.names.join("\n"))]);
        let bytes =
            safetensors::tensor::serialize(views, Some(meta)).map_err(|e| err(e.to_string()))?;
        if let Some(d) = path.parent() {
            let _ = std::fs::create_dir_all(d);
        }
        crate::files::write_atomically(path, &bytes).map_err(|e| err(e.to_string()))
    }

    pub fn load(path: &Path) -> Result<PoseSet, DataError> {
        let name = path.display().to_string();
        let bytes = std::fs::read(path).map_err(|e| {
            DataError::new(&name, format!("cannot read ({e}); build it with `choreo data poses`"))
        })?;
        let st = safetensors::SafeTensors::deserialize(&bytes)
            .map_err(|e| DataError::new(&name, e.to_string()))?;
        let get = |n: &str| -> Result<Vec<f32>, DataError> {
            let t = st.tensor(n).map_err(|e| DataError::new(&name, e.to_string()))?;
            Ok(t.data()
                .chunks_exact(4)
                .map(|c| f32::from_le_bytes([c[0], c[1], c[2], c[3]]))
                .collect())
        };
        let poses = get("poses")?;
        let clip: Vec<u32> = get("clip")?.into_iter().map(|c| c as u32).collect();
        if poses.len() != clip.len() * POSE_FEATURES {
            return Err(DataError::new(
                &name,
                format!("{} numbers for {} poses of {POSE_FEATURES}", poses.len(), clip.len()),
            ));
        }
        let validation: Vec<bool> = get("validation")?.into_iter().map(|v| v > 0.5).collect();
        if clip.iter().any(|&c| c as usize >= validation.len()) {
            return Err(DataError::new(&name, "a pose names a clip the file does not have"));
        }
        let (_, meta) = safetensors::SafeTensors::read_metadata(&bytes)
            .map_err(|e| DataError::new(&name, e.to_string()))?;
        let names = meta
            .metadata()
            .as_ref()
            .and_then(|m| m.get("names"))
            .map(|s| s.lines().map(String::from).collect())
            .unwrap_or_default();
        Ok(PoseSet { poses, clip, validation, names })
    }
}
