//! Motion out: USD (`usd`), chosen by the output file's extension. Every writer builds the
//! whole file in memory and the caller writes it atomically (temporary file, then rename).

pub mod bvh;
pub mod html;
pub mod smpl;
pub mod usd;

use crate::body::mesh::BodyMesh;
use crate::motion::Motion;
use crate::scene::Scene;

/// What a file carries: the motion, the body to skin, the scene to show it in.
pub struct Take<'a> {
    pub motion: &'a Motion,
    pub mesh: Option<&'a BodyMesh>,
    pub scene: Option<&'a Scene>,
    /// Free text for the file's documentation field (the script, the source clip).
    pub doc: String,
}

/// The formats choreo writes, by file extension.
pub const EXTENSIONS: [&str; 4] = ["usda", "bvh", "npz", "html"];

/// The file for an output path's extension (`None` for an extension choreo does not write).
pub fn encode(take: &Take, path: &std::path::Path) -> Option<Vec<u8>> {
    let ext = path.extension().and_then(|e| e.to_str()).unwrap_or("").to_ascii_lowercase();
    Some(match ext.as_str() {
        "usda" => usd::write(take).into_bytes(),
        "bvh" => bvh::write(take).into_bytes(),
        "npz" => smpl::write(take),
        "html" => html::write(take).into_bytes(),
        _ => return None,
    })
}

/// Whether choreo can write this path (checked before any work is done).
pub fn writable(path: &std::path::Path) -> bool {
    path.extension()
        .and_then(|e| e.to_str())
        .is_some_and(|e| EXTENSIONS.contains(&e.to_ascii_lowercase().as_str()))
}
