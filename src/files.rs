//! Writing files so that a failed or interrupted run never leaves a half-written one: every
//! output, cache and checkpoint file goes to a temporary name next to its target first and is
//! renamed into place once complete.

use std::io::Write;
use std::path::{Path, PathBuf};

/// The temporary name `path` is written under: hidden, in the same folder (a rename across
/// file systems is not atomic), and marked with the process, so two runs do not collide.
fn temporary(path: &Path) -> PathBuf {
    let dir = path.parent().filter(|p| !p.as_os_str().is_empty()).unwrap_or(Path::new("."));
    let name =
        path.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_else(|| "out".into());
    dir.join(format!(".{name}.{}.tmp", std::process::id()))
}

/// Let `write` write the file at the temporary path, then rename it to `path`; on an error the
/// temporary file is removed and `path` is untouched.
pub fn replace_with<E: From<std::io::Error>>(
    path: &Path,
    write: impl FnOnce(&Path) -> Result<(), E>,
) -> Result<(), E> {
    let tmp = temporary(path);
    let result = write(&tmp).and_then(|()| std::fs::rename(&tmp, path).map_err(E::from));
    if result.is_err() {
        let _ = std::fs::remove_file(&tmp);
    }
    result
}

/// Write `bytes` to `path` atomically (see the module doc), synced before the rename.
pub fn write_atomically(path: &Path, bytes: &[u8]) -> std::io::Result<()> {
    replace_with(path, |tmp| {
        let mut f = std::fs::File::create(tmp)?;
        f.write_all(bytes)?;
        f.sync_all()
    })
}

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
