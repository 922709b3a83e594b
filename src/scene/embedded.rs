//! The scene used when neither the script nor the command line names one: the AWS RoboMaker
//! Small House (MIT-0), collision meshes, shipped in `assets/scenes/small_house/`.

use super::sidecar::{Sidecar, UpAxis};
use super::{Scene, SceneError, load};

pub const NAME: &str = "<embedded small_house>";
const OBJ: &[u8] = include_bytes!("../../assets/scenes/small_house/small_house.obj");
const SIDECAR: &str = include_str!("../../assets/scenes/small_house/small_house.ron");

pub fn small_house(up: Option<UpAxis>) -> Result<Scene, SceneError> {
    let sidecar = Sidecar::parse(SIDECAR).map_err(|m| SceneError::Sidecar {
        path: "assets/scenes/small_house/small_house.ron".into(),
        message: m,
    })?;
    load::load_bytes(NAME, OBJ, Some(sidecar), up)
}
