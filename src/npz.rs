//! NumPy `.npz` archives of `.npy` arrays (what AMASS and SMPL tools exchange): read f32/f64
//! (and integer) arrays of any shape, write f32/f64 arrays and strings. Stored or deflated
//! members both read.

use std::collections::BTreeMap;
use std::io::{Read, Write};

#[derive(Clone, Debug, PartialEq)]
pub struct Array {
    pub shape: Vec<usize>,
    /// Values as f64, row-major.
    pub data: Vec<f64>,
}

impl Array {
    pub fn new(shape: Vec<usize>, data: Vec<f64>) -> Array {
        Array { shape, data }
    }

    pub fn scalar(&self) -> Option<f64> {
        (self.data.len() == 1).then(|| self.data[0])
    }
}

#[derive(Clone, Debug)]
pub enum Entry {
    Array(Array),
    Text(String),
}

pub fn read(bytes: &[u8]) -> Result<BTreeMap<String, Entry>, String> {
    let mut zip = zip::ZipArchive::new(std::io::Cursor::new(bytes))
        .map_err(|e| format!("not an npz (zip) archive: {e}"))?;
    let mut out = BTreeMap::new();
    for i in 0..zip.len() {
        let mut f = zip.by_index(i).map_err(|e| e.to_string())?;
        let name = f.name().map_err(|e| e.to_string())?.trim_end_matches(".npy").to_string();
        let mut buf = Vec::new();
        f.read_to_end(&mut buf).map_err(|e| format!("{name}: {e}"))?;
        out.insert(name.clone(), parse_npy(&buf).map_err(|e| format!("{name}: {e}"))?);
    }
    Ok(out)
}

fn parse_npy(b: &[u8]) -> Result<Entry, String> {
    if b.len() < 10 || &b[..6] != b"\x93NUMPY" {
        return Err("not an .npy array".into());
    }
    let (header_len, start) = match b[6] {
        1 => (u16::from_le_bytes([b[8], b[9]]) as usize, 10),
        _ => (u32::from_le_bytes([b[8], b[9], b[10], b[11]]) as usize, 12),
    };
    let header = std::str::from_utf8(b.get(start..start + header_len).ok_or("truncated header")?)
        .map_err(|_| "bad header")?;
    let field = |key: &str| -> Option<&str> {
        let i = header.find(&format!("'{key}'"))? + key.len() + 2;
        let rest = header[i..].trim_start_matches([':', ' ']);
        Some(rest)
    };
    let descr = field("descr")
        .and_then(|r| r.strip_prefix('\''))
        .and_then(|r| r.split('\'').next())
        .ok_or("no descr")?;
    if field("fortran_order").is_some_and(|r| r.starts_with("True")) {
        return Err("Fortran-ordered arrays are not supported".into());
    }
    let shape_text = field("shape")
        .and_then(|r| r.strip_prefix('('))
        .and_then(|r| r.split(')').next())
        .ok_or("no shape")?;
    let shape: Vec<usize> = shape_text
        .split(',')
        .map(str::trim)
        .filter(|s| !s.is_empty())
        .map(|s| s.parse::<usize>().map_err(|_| format!("bad shape `{shape_text}`")))
        .collect::<Result<_, _>>()?;
    let n: usize = shape.iter().product();
    let data = &b[start + header_len..];
    let le = |k: usize| -> Result<&[u8], String> {
        data.get(..n * k)
            .ok_or_else(|| format!("truncated data ({} of {} bytes)", data.len(), n * k))
    };
    let values: Vec<f64> = match descr {
        "<f8" => {
            le(8)?.chunks_exact(8).map(|c| f64::from_le_bytes(c.try_into().unwrap())).collect()
        }
        "<f4" => le(4)?
            .chunks_exact(4)
            .map(|c| f32::from_le_bytes(c.try_into().unwrap()) as f64)
            .collect(),
        "<i8" => le(8)?
            .chunks_exact(8)
            .map(|c| i64::from_le_bytes(c.try_into().unwrap()) as f64)
            .collect(),
        "<i4" => le(4)?
            .chunks_exact(4)
            .map(|c| i32::from_le_bytes(c.try_into().unwrap()) as f64)
            .collect(),
        d if d.starts_with("<U") || d.starts_with("|S") => {
            let width: usize = d[2..].parse().map_err(|_| format!("bad dtype {d}"))?;
            let text = if d.starts_with("<U") {
                le(width * 4)?
                    .chunks_exact(4)
                    .filter_map(|c| char::from_u32(u32::from_le_bytes(c.try_into().unwrap())))
                    .filter(|c| *c != '\0')
                    .collect()
            } else {
                String::from_utf8_lossy(le(width)?).trim_end_matches('\0').to_string()
            };
            return Ok(Entry::Text(text));
        }
        d => return Err(format!("unsupported dtype {d}")),
    };
    if values.iter().any(|v| !v.is_finite()) {
        return Err("contains values that are not finite numbers".into());
    }
    Ok(Entry::Array(Array { shape, data: values }))
}

fn npy_header(descr: &str, shape: &[usize]) -> Vec<u8> {
    let shape_text = match shape {
        [] => "()".to_string(),
        [n] => format!("({n},)"),
        s => format!("({})", s.iter().map(|d| d.to_string()).collect::<Vec<_>>().join(", ")),
    };
    let mut h = format!("{{'descr': '{descr}', 'fortran_order': False, 'shape': {shape_text}, }}");
    while (10 + h.len() + 1) % 64 != 0 {
        h.push(' ');
    }
    h.push('\n');
    let mut out = b"\x93NUMPY\x01\x00".to_vec();
    out.extend((h.len() as u16).to_le_bytes());
    out.extend(h.as_bytes());
    out
}

/// Write an archive (stored, as `np.savez` does). f64 arrays; text as a NumPy unicode scalar.
pub fn write(entries: &[(&str, Entry)]) -> Vec<u8> {
    let mut buf = std::io::Cursor::new(Vec::new());
    {
        let mut zip = zip::ZipWriter::new(&mut buf);
        let opts = zip::write::SimpleFileOptions::default()
            .compression_method(zip::CompressionMethod::Stored);
        for (name, e) in entries {
            let mut bytes = Vec::new();
            match e {
                Entry::Array(a) => {
                    bytes.extend(npy_header("<f8", &a.shape));
                    for v in &a.data {
                        bytes.extend(v.to_le_bytes());
                    }
                }
                Entry::Text(t) => {
                    let n = t.chars().count().max(1);
                    bytes.extend(npy_header(&format!("<U{n}"), &[]));
                    for c in t.chars() {
                        bytes.extend((c as u32).to_le_bytes());
                    }
                    if t.is_empty() {
                        bytes.extend(0u32.to_le_bytes());
                    }
                }
            }
            zip.start_file(format!("{name}.npy"), opts).expect("zip entry");
            zip.write_all(&bytes).expect("in-memory write");
        }
        zip.finish().expect("zip finish");
    }
    buf.into_inner()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn arrays_and_text_round_trip() {
        let a = Array::new(vec![2, 3], vec![1.0, 2.0, 3.0, 4.5, -5.0, 6.25]);
        let bytes = write(&[
            ("poses", Entry::Array(a.clone())),
            ("gender", Entry::Text("neutral".into())),
            ("fps", Entry::Array(Array::new(vec![], vec![30.0]))),
        ]);
        let back = read(&bytes).unwrap();
        assert!(matches!(&back["poses"], Entry::Array(x) if *x == a));
        assert!(matches!(&back["gender"], Entry::Text(t) if t == "neutral"));
        assert!(matches!(&back["fps"], Entry::Array(x) if x.scalar() == Some(30.0)));
        assert!(read(b"not a zip").is_err());
    }
}
