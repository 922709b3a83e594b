//! USD validation for the integration tests: `tools/validate_usd.py` under the Python with
//! usd-core that `tools/test.sh` sets up (or `CHOREO_PYTHON`).
#![allow(dead_code)]

use std::path::{Path, PathBuf};
use std::process::Command;

pub fn python() -> PathBuf {
    if let Ok(p) = std::env::var("CHOREO_PYTHON") {
        return PathBuf::from(p);
    }
    let venv = Path::new(env!("CARGO_MANIFEST_DIR")).join(".venv/bin/python");
    assert!(
        venv.exists(),
        "USD validation needs Python with usd-core: run tools/test.sh (it creates .venv), or set CHOREO_PYTHON"
    );
    venv
}

/// Whether the file validates, and what the validator said; `joints` is an optional JSON of
/// expected joint positions per frame.
pub fn validate(usd: &Path, joints: Option<&Path>) -> (bool, String) {
    let mut cmd = Command::new(python());
    cmd.arg(Path::new(env!("CARGO_MANIFEST_DIR")).join("tools/validate_usd.py")).arg(usd);
    if let Some(j) = joints {
        cmd.arg("--joints").arg(j);
    }
    let out = cmd.output().expect("python runs");
    (
        out.status.success(),
        format!("{}{}", String::from_utf8_lossy(&out.stdout), String::from_utf8_lossy(&out.stderr)),
    )
}
