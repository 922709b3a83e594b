//! Reading back the motion of a `.usda` that choreo wrote (its `SkelAnimation`: root
//! translation and 24 rotations per time sample), so `choreo eval` can measure files.
//! Not a general USD reader: other layouts are refused with a message saying so.

use super::DataError;
use crate::body::JOINTS;
use crate::motion::Motion;
use glam::{Quat, Vec3};

fn numbers(s: &str) -> Vec<f32> {
    s.split(|c: char| {
        !(c.is_ascii_digit() || c == '.' || c == '-' || c == 'e' || c == 'E' || c == '+')
    })
    .filter(|t| !t.is_empty() && t != &"-" && t != &"e")
    .filter_map(|t| t.parse().ok())
    .collect()
}

/// The `{ t: [...], ... }` block of a time-sampled attribute, as per-sample number lists.
fn samples(text: &str, attribute: &str) -> Option<Vec<Vec<f32>>> {
    let start = text.find(attribute)?;
    let open = start + text[start..].find('{')?;
    let close = open + text[open..].find('}')?;
    let body = &text[open + 1..close];
    Some(
        body.lines()
            .filter_map(|l| l.split_once(':').map(|(_, v)| numbers(v)))
            .filter(|v| !v.is_empty())
            .collect(),
    )
}

pub fn load(path: &std::path::Path) -> Result<Motion, DataError> {
    let name = path.display().to_string();
    let text = super::read::text(path)?;
    let fps = text
        .lines()
        .find_map(|l| l.trim().strip_prefix("timeCodesPerSecond = "))
        .and_then(|v| v.trim().parse::<f32>().ok())
        .unwrap_or(30.0);
    let refuse = || {
        DataError::new(
            &name,
            "not a choreo USD file (expected the SkelAnimation choreo writes: `float3[] translations.timeSamples` and `quatf[] rotations.timeSamples` for 24 joints)",
        )
    };
    let t = samples(&text, "float3[] translations.timeSamples").ok_or_else(refuse)?;
    let r = samples(&text, "quatf[] rotations.timeSamples").ok_or_else(refuse)?;
    if t.len() != r.len()
        || t.is_empty()
        || t.iter().any(|f| f.len() != JOINTS * 3)
        || r.iter().any(|f| f.len() != JOINTS * 4)
    {
        return Err(refuse());
    }
    let mut m = Motion::new(fps);
    for (tf, rf) in t.iter().zip(&r) {
        let rot: [Quat; JOINTS] = std::array::from_fn(|j| {
            Quat::from_xyzw(rf[j * 4 + 1], rf[j * 4 + 2], rf[j * 4 + 3], rf[j * 4]).normalize()
        });
        m.push(Vec3::new(tf[0], tf[1], tf[2]), rot);
    }
    Ok(m)
}
