//! Motion capture in: BVH files (`bvh`), read through gzip when compressed (`read`), and
//! retargeted onto choreo's skeleton (`retarget`, with a joint map per source skeleton in
//! `maps`).

pub mod bvh;
pub mod maps;
pub mod read;
pub mod report;
pub mod retarget;

/// A problem with a data file, always naming the file.
#[derive(Debug, thiserror::Error)]
#[error("{path}: {message}")]
pub struct DataError {
    pub path: String,
    pub message: String,
}

impl DataError {
    pub fn new(path: impl Into<String>, message: impl Into<String>) -> Self {
        DataError { path: path.into(), message: message.into() }
    }
}

/// A motion file (BVH, gzip or not) retargeted onto choreo's skeleton at 30 fps.
pub fn load_motion(path: &std::path::Path, z_up: bool) -> Result<retarget::Retargeted, DataError> {
    let name = path.display().to_string();
    let bvh = bvh::Bvh::load(path)?;
    let map = maps::detect(|n| bvh.joint(n).is_some()).ok_or_else(|| {
        let names: Vec<&str> = bvh.joints.iter().take(6).map(|j| j.name.as_str()).collect();
        DataError::new(&name, format!("unknown skeleton (joints {} …): no joint map fits; known maps: bandai, cmu", names.join(", ")))
    })?;
    let clip = retarget::SourceClip::from_bvh(&name, &bvh, map, z_up);
    let mut r = retarget::retarget(&clip, map)?;
    r.motion = r.motion.resample(crate::motion::FPS);
    Ok(r)
}
