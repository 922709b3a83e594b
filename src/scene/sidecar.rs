//! `<scene>.ron`, next to a scene file: what the OBJ cannot say. Every field is optional.
//!
//! ```ron
//! (
//!     up: Some(Z),                          // the file's up axis
//!     scale: 1.0,                           // file units → metres
//!     exclude: ["Carpet_*", "Chandelier_*"],// objects to drop (`*` matches any run of characters)
//!     passable: ["Door_*"],                 // objects kept as names but not obstacles (open doors)
//!     rename: {"SofaC_01_001": "living_room_sofa"},
//!     relabel: {"ShoeRack_01_001": "shelf"},// category override
//!     start: Some((2.0, 0.0)),              // default start, scene horizontal coordinates
//! )
//! ```

use serde::Deserialize;
use std::collections::BTreeMap;

#[derive(Clone, Copy, Debug, Deserialize, PartialEq, Eq, serde::Serialize)]
pub enum UpAxis {
    Y,
    Z,
}

impl std::fmt::Display for UpAxis {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            UpAxis::Y => "y",
            UpAxis::Z => "z",
        })
    }
}

#[derive(Clone, Debug, Deserialize, Default)]
#[serde(default, deny_unknown_fields)]
pub struct Sidecar {
    pub up: Option<UpAxis>,
    pub scale: Option<f32>,
    pub exclude: Vec<String>,
    pub passable: Vec<String>,
    pub rename: BTreeMap<String, String>,
    pub relabel: BTreeMap<String, String>,
    pub start: Option<(f32, f32)>,
}

impl Sidecar {
    pub fn parse(text: &str) -> Result<Sidecar, String> {
        ron::from_str(text).map_err(|e| e.to_string())
    }

    pub fn excludes(&self, instance: &str) -> bool {
        self.exclude.iter().any(|pattern| glob_match(pattern, instance))
    }

    pub fn is_passable(&self, instance: &str) -> bool {
        self.passable.iter().any(|pattern| glob_match(pattern, instance))
    }
}

/// `*` matches any run of characters; everything else literally.
pub fn glob_match(pattern: &str, text: &str) -> bool {
    let parts: Vec<&str> = pattern.split('*').collect();
    if parts.len() == 1 {
        return pattern == text;
    }
    let (first, last) = (parts[0], parts[parts.len() - 1]);
    if !text.starts_with(first) || text.len() < first.len() + last.len() || !text.ends_with(last) {
        return false;
    }
    let mut rest = &text[first.len()..text.len() - last.len()];
    for middle in &parts[1..parts.len() - 1] {
        match rest.find(middle) {
            Some(i) => rest = &rest[i + middle.len()..],
            None => return false,
        }
    }
    true
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn globs_match_prefixes_suffixes_and_middles() {
        assert!(glob_match("Carpet_*", "Carpet_01_001"));
        assert!(glob_match("*Window*", "RoomWindow_01_003"));
        assert!(glob_match("FloorB_01_001", "FloorB_01_001"));
        assert!(!glob_match("Carpet_*", "SofaC_01_001"));
        assert!(!glob_match("a*b*c", "acb"));
    }

    #[test]
    fn sidecar_fields_are_optional_and_unknown_ones_rejected() {
        let s = Sidecar::parse("(up: Some(Z), exclude: [\"Carpet_*\"])").unwrap();
        assert_eq!(s.up, Some(UpAxis::Z));
        assert!(s.excludes("Carpet_01_002"));
        assert!(Sidecar::parse("(upp: Some(Z))").is_err());
    }
}
