//! The WalkNet training cache (`choreo data build`): Bandai forward-walking clips (`walk`,
//! `walk-turn-left`, `walk-turn-right`, all styles; not `walk-back` or the side steps, whose
//! heading is not their direction of travel), retargeted at 30 fps, mirrored, each clip
//! canonicalized so its last frame stands at the origin facing +Z (paper eq. 1), as 219-feature
//! frames. Split into train and validation by clip (every tenth source clip, mirror included,
//! is validation), with normalization statistics from the training frames.

use super::DataError;
use crate::motion::Motion;
use crate::motion::canonical::Canonical;
use crate::motion::features::{FEATURES, encode};
use crate::motion::mirror::mirror;
use std::path::Path;

#[derive(Clone)]
pub struct Dataset {
    /// All frames, clip after clip.
    pub frames: Vec<[f32; FEATURES]>,
    /// Clip `c` is `frames[starts[c]..starts[c + 1]]`.
    pub starts: Vec<usize>,
    pub validation: Vec<bool>,
    pub names: Vec<String>,
    pub mean: Vec<f32>,
    pub std: Vec<f32>,
}

#[derive(Debug, Default)]
pub struct Summary {
    pub clips: usize,
    pub minutes: f32,
    pub speed_range: (f32, f32),
    pub turn_range_deg_per_s: (f32, f32),
    pub train_clips: usize,
    pub validation_clips: usize,
}

pub fn is_forward_walk(name: &str) -> bool {
    let n = name.to_ascii_lowercase();
    n.contains("_walk_") || n.contains("_walk-turn-left_") || n.contains("_walk-turn-right_")
}

fn clip_stats(m: &Motion) -> (f32, f32) {
    let n = m.len();
    let d = m.root[n - 1].with_y(0.0).distance(m.root[0].with_y(0.0));
    let yaw = |i: usize| crate::motion::canonical::yaw_of(m.rotations[i][0]);
    let mut turn = 0.0;
    for i in 1..n {
        let mut dy = yaw(i) - yaw(i - 1);
        while dy > std::f32::consts::PI {
            dy -= std::f32::consts::TAU;
        }
        while dy < -std::f32::consts::PI {
            dy += std::f32::consts::TAU;
        }
        turn += dy;
    }
    let t = m.duration();
    (d / t, turn.to_degrees() / t)
}

pub fn build(dir: &Path, progress: impl Fn(usize, usize)) -> Result<(Dataset, Summary), DataError> {
    let files: Vec<_> = super::report::motion_files(dir)
        .into_iter()
        .filter(|p| p.file_name().is_some_and(|n| is_forward_walk(&n.to_string_lossy())))
        .collect();
    if files.is_empty() {
        return Err(DataError::new(
            dir.display().to_string(),
            "no Bandai walking clips (`*_walk_*`, `*_walk-turn-*`) under it",
        ));
    }
    let mut ds = Dataset {
        frames: Vec::new(),
        starts: vec![0],
        validation: Vec::new(),
        names: Vec::new(),
        mean: Vec::new(),
        std: Vec::new(),
    };
    let mut summary = Summary {
        speed_range: (f32::MAX, f32::MIN),
        turn_range_deg_per_s: (f32::MAX, f32::MIN),
        ..Default::default()
    };
    for (i, f) in files.iter().enumerate() {
        progress(i, files.len());
        let m = super::load_motion(f, false)?.motion;
        if m.len() < 61 {
            continue;
        }
        ds.add_clip(
            &mut summary,
            &f.file_name().unwrap_or_default().to_string_lossy(),
            &m,
            i % 10 == 9,
        );
    }
    ds.measure();
    Ok((ds, summary))
}

/// Per-feature mean and standard deviation of some frames (each std at least 1e-3, so that a
/// constant feature still normalizes).
pub fn mean_and_std<'a>(
    frames: impl IntoIterator<Item = &'a [f32; FEATURES]>,
) -> (Vec<f32>, Vec<f32>) {
    let (mut sum, mut sq, mut n) = (vec![0.0f64; FEATURES], vec![0.0f64; FEATURES], 0.0f64);
    for f in frames {
        for k in 0..FEATURES {
            sum[k] += f[k] as f64;
            sq[k] += (f[k] as f64).powi(2);
        }
        n += 1.0;
    }
    let n = n.max(1.0);
    let mean = sum.iter().map(|s| (s / n) as f32).collect();
    let std = sq
        .iter()
        .zip(&sum)
        .map(|(q, s)| ((q / n - (s / n).powi(2)).max(0.0).sqrt() as f32).max(1e-3))
        .collect();
    (mean, std)
}

impl Dataset {
    /// A clip and its mirror, each canonicalized to its last frame, counted in the summary.
    fn add_clip(&mut self, summary: &mut Summary, name: &str, m: &Motion, validation: bool) {
        let (speed, turn) = clip_stats(m);
        summary.speed_range = (summary.speed_range.0.min(speed), summary.speed_range.1.max(speed));
        summary.turn_range_deg_per_s =
            (summary.turn_range_deg_per_s.0.min(turn), summary.turn_range_deg_per_s.1.max(turn));
        summary.minutes += m.duration() / 60.0;
        summary.clips += 1;
        for (k, clip) in [m.clone(), mirror(m)].into_iter().enumerate() {
            let c = Canonical::of_frame(&clip, clip.len() - 1).apply(&clip);
            self.frames.extend(encode(&c));
            self.starts.push(self.frames.len());
            self.validation.push(validation);
            self.names.push(format!("{name}{}", if k == 1 { " (mirrored)" } else { "" }));
        }
        if validation { summary.validation_clips += 1 } else { summary.train_clips += 1 }
    }

    /// Normalization over the training frames.
    fn measure(&mut self) {
        let training: Vec<&[f32; FEATURES]> = (0..self.validation.len())
            .filter(|&c| !self.validation[c])
            .flat_map(|c| &self.frames[self.starts[c]..self.starts[c + 1]])
            .collect();
        (self.mean, self.std) = mean_and_std(training);
    }

    pub fn save(&self, path: &Path) -> Result<(), DataError> {
        use safetensors::tensor::{Dtype, TensorView};
        let f = |v: &[f32]| v.iter().flat_map(|x| x.to_le_bytes()).collect::<Vec<u8>>();
        let frames: Vec<f32> = self.frames.iter().flatten().copied().collect();
        let starts: Vec<f32> = self.starts.iter().map(|&s| s as f32).collect();
        let val: Vec<f32> = self.validation.iter().map(|&v| v as u8 as f32).collect();
        let data = [
            ("frames", f(&frames), vec![self.frames.len(), FEATURES]),
            ("starts", f(&starts), vec![starts.len()]),
            ("validation", f(&val), vec![val.len()]),
            ("mean", f(&self.mean), vec![FEATURES]),
            ("std", f(&self.std), vec![FEATURES]),
        ];
        let views: Vec<(String, TensorView)> = data
            .iter()
            .map(|(n, b, s)| (n.to_string(), TensorView::new(Dtype::F32, s.clone(), b).unwrap()))
            .collect();
        let meta = std::collections::HashMap::from([("names".to_string(), self.names.join("\n"))]);
        let bytes = safetensors::tensor::serialize(views, Some(meta))
            .map_err(|e| DataError::new(path.display().to_string(), e.to_string()))?;
        if let Some(d) = path.parent() {
            let _ = std::fs::create_dir_all(d);
        }
        crate::files::write_atomically(path, &bytes)
            .map_err(|e| DataError::new(path.display().to_string(), e.to_string()))
    }

    pub fn load(path: &Path) -> Result<Dataset, DataError> {
        let name = path.display().to_string();
        let bytes = std::fs::read(path).map_err(|e| {
            DataError::new(&name, format!("cannot read ({e}); build it with `choreo data build`"))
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
        let flat = get("frames")?;
        let frames = flat.chunks_exact(FEATURES).map(|c| c.try_into().unwrap()).collect();
        let starts = get("starts")?.into_iter().map(|s| s as usize).collect();
        let validation = get("validation")?.into_iter().map(|v| v > 0.5).collect();
        let (_, meta) = safetensors::SafeTensors::read_metadata(&bytes)
            .map_err(|e| DataError::new(&name, e.to_string()))?;
        let names = meta
            .metadata()
            .as_ref()
            .and_then(|m| m.get("names"))
            .map(|s| s.lines().map(String::from).collect())
            .unwrap_or_default();
        Ok(Dataset { frames, starts, validation, names, mean: get("mean")?, std: get("std")? })
    }

    pub fn clip(&self, c: usize) -> &[[f32; FEATURES]] {
        &self.frames[self.starts[c]..self.starts[c + 1]]
    }

    pub fn clips(&self) -> usize {
        self.validation.len()
    }
}

/// Whether a clip is one of the CMU sit-down/stand-up takes, the scarce material for sitting.
pub fn is_sitting(name: &str) -> bool {
    ["75_17_", "75_18_", "75_20_", "143_18_", "143_19_", "141_17_"]
        .iter()
        .any(|c| name.starts_with(c))
}

/// The TransNet cache (`choreo data transitions`): every clip under `dir` of at least
/// `min_frames` frames (walks, reaches, squats, floor reaches, lie-downs, the sit clips),
/// retargeted at 30 fps and mirrored, each canonicalized to its last frame; split by source clip
/// (every tenth is validation); statistics over the training frames (the trainer measures its
/// own over windows).
pub fn build_all(
    dir: &Path,
    min_frames: usize,
    progress: impl Fn(usize, usize) + Sync,
) -> Result<(Dataset, Summary), DataError> {
    let files = super::report::motion_files(dir);
    if files.is_empty() {
        return Err(DataError::new(
            dir.display().to_string(),
            "no motion files (.bvh, .amc, gzip or not) under it",
        ));
    }
    let loaded = super::load_all(&files, &progress);
    let mut ds = Dataset {
        frames: Vec::new(),
        starts: vec![0],
        validation: Vec::new(),
        names: Vec::new(),
        mean: Vec::new(),
        std: Vec::new(),
    };
    let mut summary = Summary {
        speed_range: (f32::MAX, f32::MIN),
        turn_range_deg_per_s: (f32::MAX, f32::MIN),
        ..Default::default()
    };
    for (i, (f, m)) in files.iter().zip(loaded).enumerate() {
        let m = m?;
        if m.len() < min_frames {
            continue;
        }
        ds.add_clip(
            &mut summary,
            &f.file_name().unwrap_or_default().to_string_lossy(),
            &m,
            i % 10 == 9,
        );
    }
    ds.measure();
    Ok((ds, summary))
}
