//! `choreo convert CLIP -o OUT`: one motion clip, retargeted, written in the format the output's
//! extension names.

use crate::body::mesh::BodyMesh;
use crate::cli::args::Up;
use crate::export::{self, Take};
use crate::files::write_atomically;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

#[derive(clap::Args)]
pub struct Args {
    pub clip: PathBuf,
    #[arg(short, long)]
    pub output: PathBuf,
    /// The clip is Z-up.
    #[arg(long, value_enum, default_value = "y")]
    pub up: Up,
}

pub fn run(a: Args) -> ExitCode {
    convert(&a.clip, &a.output, matches!(a.up, Up::Z))
}

fn convert(clip: &Path, output: &Path, z_up: bool) -> ExitCode {
    if !export::writable(output) {
        eprintln!("error: `{}`: choreo writes .usda, .bvh, .npz and .html", output.display());
        return ExitCode::from(1);
    }
    let r = match crate::data::load_motion(clip, z_up) {
        Ok(r) => r,
        Err(e) => {
            eprintln!("error: {e}");
            return ExitCode::from(1);
        }
    };
    let take = Take {
        motion: &r.motion,
        mesh: Some(BodyMesh::get()),
        scene: None,
        doc: format!("choreo convert {}", clip.display()),
    };
    let bytes = export::encode(&take, output).expect("checked by `writable`");
    if let Err(e) = write_atomically(output, &bytes) {
        eprintln!("error: cannot write `{}`: {e}", output.display());
        return ExitCode::from(1);
    }
    let mean =
        r.bone_error_deg.iter().map(|b| b.1).sum::<f32>() / r.bone_error_deg.len().max(1) as f32;
    eprintln!(
        "{}: {} frames ({:.1} s at 30 fps), mean bone-direction error {mean:.2}°",
        output.display(),
        r.motion.len(),
        r.motion.duration()
    );
    ExitCode::SUCCESS
}
