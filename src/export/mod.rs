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
