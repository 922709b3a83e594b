//! Reading data files as text, through a gzip decoder when they are compressed (`.gz`, or the
//! gzip magic bytes), so the shared `.bvh.gz` and `.amc.gz` files load like plain ones.

use super::DataError;
use std::io::Read;
use std::path::Path;

pub fn text(path: &Path) -> Result<String, DataError> {
    let name = path.display().to_string();
    let bytes =
        std::fs::read(path).map_err(|e| DataError::new(&name, format!("cannot read: {e}")))?;
    let bytes = if bytes.starts_with(&[0x1f, 0x8b]) {
        let mut out = Vec::new();
        flate2::read::MultiGzDecoder::new(&bytes[..])
            .read_to_end(&mut out)
            .map_err(|e| DataError::new(&name, format!("not a readable gzip file: {e}")))?;
        out
    } else {
        bytes
    };
    // Comments in older files are Latin-1; the data itself is ASCII.
    if bytes.iter().take(4096).filter(|b| **b == 0).count() > 0 {
        return Err(DataError::new(&name, "not a text file"));
    }
    Ok(String::from_utf8_lossy(&bytes).into_owned())
}
