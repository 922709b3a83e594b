//! `choreo eval FILE`: the metrics of a motion file (a `.usda` choreo wrote, or any clip
//! `convert` reads), as a table or JSON; with a scene, also the frames inside its geometry.

use crate::scene::UpAxis;
use std::path::Path;
use std::process::ExitCode;

pub fn run(file: &Path, scene: Option<&Path>, up: Option<UpAxis>, json: bool) -> ExitCode {
    let motion = if file.extension().is_some_and(|e| e == "usda") {
        crate::data::usda::load(file)
    } else {
        crate::data::load_motion(file, false).map(|r| r.motion)
    };
    let motion = match motion {
        Ok(m) => m,
        Err(e) => {
            eprintln!("error: {e}");
            return ExitCode::from(1);
        }
    };
    let scene = match scene.map(|p| crate::scene::load::load_path(p, up)) {
        Some(Ok(s)) => Some(s),
        Some(Err(e)) => {
            eprintln!("error: {e}");
            return ExitCode::from(1);
        }
        None => None,
    };
    let grid = scene.as_ref().map(|s| crate::nav::Grid::build(s, crate::nav::NavConfig::default()));
    let floor = scene.as_ref().map_or(0.0, |s| s.floor_height);
    let m = crate::eval::evaluate(&motion, floor, None, None, grid.as_ref());
    if json {
        outln!("{}", serde_json::to_string_pretty(&m).unwrap_or_default());
    } else {
        out!("{}", m.table());
    }
    ExitCode::SUCCESS
}
