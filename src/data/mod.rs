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
