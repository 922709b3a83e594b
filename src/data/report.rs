//! The retargeting report: per clip, foot skate of the source and of the retargeted motion
//! (right toe joint, `eval::skate::joint_skate`, both at 30 fps) and the bone-direction error
//! per bone.

use super::DataError;
use super::retarget::retarget;
use crate::body::Skeleton;
use crate::eval::skate::joint_skate;
use std::path::{Path, PathBuf};

#[derive(Clone, Debug)]
pub struct ClipReport {
    pub path: String,
    pub source: &'static str,
    pub frames: usize,
    pub skate_source: f32,
    pub skate_retargeted: f32,
    pub bone_error_deg: Vec<(String, f32)>,
}

impl ClipReport {
    pub fn mean_bone_error(&self) -> f32 {
        let n = self.bone_error_deg.len().max(1) as f32;
        self.bone_error_deg.iter().map(|b| b.1).sum::<f32>() / n
    }

    pub fn is_walk(&self) -> bool {
        let name = Path::new(&self.path)
            .file_name()
            .map(|n| n.to_string_lossy().to_string())
            .unwrap_or_default();
        name.contains("_walk")
    }
}

/// Motion files under a folder, sorted.
pub fn motion_files(dir: &Path) -> Vec<PathBuf> {
    let mut out = Vec::new();
    let mut todo = vec![dir.to_path_buf()];
    while let Some(d) = todo.pop() {
        let Ok(entries) = std::fs::read_dir(&d) else { continue };
        for e in entries.flatten() {
            let p = e.path();
            if p.is_dir() {
                todo.push(p);
            } else {
                let n = p.to_string_lossy();
                if n.ends_with(".bvh")
                    || n.ends_with(".bvh.gz")
                    || n.ends_with(".amc")
                    || n.ends_with(".amc.gz")
                {
                    out.push(p);
                }
            }
        }
    }
    out.sort();
    out
}

pub fn report_clip(path: &Path) -> Result<ClipReport, DataError> {
    let name = path.display().to_string();
    let (clip, map) = super::load_source(path, false)?;
    let r = retarget(&clip, map)?;
    // Skate is per frame: compare both at choreo's 30 fps.
    let motion = r.motion.resample(crate::motion::FPS);
    let toe = clip.joint(map.joints[11].unwrap()).unwrap();
    let step = clip.fps / crate::motion::FPS;
    let src_track: Vec<_> = (0..motion.len())
        .map(|k| {
            let t = k as f32 * step;
            let i = (t.floor() as usize).min(clip.positions.len() - 1);
            let j = (i + 1).min(clip.positions.len() - 1);
            clip.positions[i][toe].lerp(clip.positions[j][toe], t - i as f32)
        })
        .collect();
    let skel = Skeleton::get();
    let ours: Vec<_> = (0..motion.len()).map(|f| motion.pose(skel, f).positions[11]).collect();
    Ok(ClipReport {
        path: name,
        source: map.name,
        frames: motion.len(),
        skate_source: joint_skate(&src_track),
        skate_retargeted: joint_skate(&ours),
        bone_error_deg: r.bone_error_deg,
    })
}

/// The table printed by `choreo data report`, with a summary per source and for walks.
pub fn render(reports: &[ClipReport], errors: &[DataError]) -> String {
    let mut s = String::new();
    s.push_str(&format!(
        "{:<60} {:>7} {:>10} {:>10} {:>8} {:>10}\n",
        "clip", "frames", "skate src", "skate ours", "added", "bone err°"
    ));
    for r in reports {
        let short = r.path.rsplit('/').next().unwrap_or(&r.path);
        s.push_str(&format!(
            "{:<60} {:>7} {:>10.3} {:>10.3} {:>8.3} {:>10.2}\n",
            short,
            r.frames,
            r.skate_source,
            r.skate_retargeted,
            r.skate_retargeted - r.skate_source,
            r.mean_bone_error()
        ));
    }
    let mut groups: Vec<(&str, Vec<&ClipReport>)> = Vec::new();
    for src in ["bandai", "cmu", "asf"] {
        groups.push((src, reports.iter().filter(|r| r.source == src).collect()));
    }
    groups.push(("walking clips", reports.iter().filter(|r| r.is_walk()).collect()));
    s.push_str("\nsummary (skate in cm/frame, right toe joint; bone error in degrees)\n");
    for (name, rs) in groups {
        if rs.is_empty() {
            continue;
        }
        let n = rs.len() as f32;
        let mean = |f: &dyn Fn(&ClipReport) -> f32| rs.iter().map(|r| f(r)).sum::<f32>() / n;
        let max_added = rs
            .iter()
            .map(|r| r.skate_retargeted - r.skate_source)
            .fold(f32::NEG_INFINITY, f32::max);
        s.push_str(&format!(
            "  {name:<14} {:>4} clips  skate src {:.3}  ours {:.3}  added mean {:+.3} max {:+.3}  bone error mean {:.2}\n",
            rs.len(),
            mean(&|r| r.skate_source),
            mean(&|r| r.skate_retargeted),
            mean(&|r| r.skate_retargeted - r.skate_source),
            max_added,
            mean(&|r| r.mean_bone_error())
        ));
    }
    // Per-joint bone error over all clips.
    let mut per: std::collections::BTreeMap<String, (f32, usize)> = Default::default();
    for r in reports {
        for (j, e) in &r.bone_error_deg {
            let x = per.entry(j.clone()).or_default();
            x.0 += e;
            x.1 += 1;
        }
    }
    s.push_str("  bone error per joint (mean over clips):");
    for (j, (e, n)) in per {
        s.push_str(&format!(" {j} {:.1}", e / n as f32));
    }
    s.push('\n');
    for e in errors {
        s.push_str(&format!("error: {e}\n"));
    }
    s
}
