//! ASF/AMC (Acclaim; CMU and HDM05): an ASF skeleton of bones with rest directions, lengths
//! and `axis` frames, and AMC frames of degrees per bone. The ASF `units` (`length`, `angle`),
//! root `order` and `axis`, and each bone's `axis` order and `dof` order are honoured.
//! Positions come out as bone ends in metres (Y up), named by bone (`root` for the root).

use super::DataError;
use super::retarget::SourceClip;
use glam::{Mat3, Vec3};
use std::collections::HashMap;

#[derive(Clone, Debug)]
struct Bone {
    name: String,
    direction: Vec3,
    length: f32,
    /// Bone frame: rotation from the bone's local axes to the world at rest.
    c: Mat3,
    dofs: Vec<String>,
    parent: Option<usize>,
}

#[derive(Clone, Debug)]
pub struct Asf {
    bones: Vec<Bone>,
    root_order: Vec<String>,
    root_c: Mat3,
    root_position: Vec3,
    metres_per_unit: f32,
    degrees: bool,
}

/// Rotations about axes applied in the order given (static axes): `XYZ` → Rz·Ry·Rx.
fn euler(order: &[char], values: &[f32], degrees: bool) -> Mat3 {
    let mut r = Mat3::IDENTITY;
    for (axis, v) in order.iter().zip(values) {
        let a = if degrees { v.to_radians() } else { *v };
        let m = match axis.to_ascii_lowercase() {
            'x' => Mat3::from_rotation_x(a),
            'y' => Mat3::from_rotation_y(a),
            _ => Mat3::from_rotation_z(a),
        };
        r = m * r;
    }
    r
}

fn num(name: &str, line: usize, t: &str) -> Result<f32, DataError> {
    let v: f32 = t.parse().map_err(|_| {
        DataError::new(name, format!("line {line}: expected a number, found `{t}`"))
    })?;
    if !v.is_finite() {
        return Err(DataError::new(name, format!("line {line}: `{t}` is not a finite number")));
    }
    Ok(v)
}

impl Asf {
    pub fn parse(name: &str, text: &str) -> Result<Asf, DataError> {
        let mut section = String::new();
        let mut bones: Vec<Bone> = Vec::new();
        let mut cur: Option<Bone> = None;
        let mut axis_pending: Option<(Vec<f32>, String)> = None;
        let (mut length_unit, mut degrees) = (1.0f32, true);
        let (mut root_order, mut root_axis, mut root_position, mut root_orientation) =
            (Vec::new(), "XYZ".to_string(), Vec3::ZERO, Vec3::ZERO);
        let mut hierarchy: Vec<(String, Vec<String>)> = Vec::new();
        for (i, raw) in text.lines().enumerate() {
            let line = i + 1;
            let l = raw.split('#').next().unwrap_or("").trim();
            if l.is_empty() {
                continue;
            }
            if let Some(s) = l.strip_prefix(':') {
                section = s.split_whitespace().next().unwrap_or("").to_ascii_lowercase();
                continue;
            }
            let t: Vec<&str> = l.split_whitespace().collect();
            match section.as_str() {
                "units" => match t[0] {
                    "length" if t.len() > 1 => length_unit = num(name, line, t[1])?,
                    "angle" if t.len() > 1 => degrees = t[1].eq_ignore_ascii_case("deg"),
                    _ => {}
                },
                "root" => match t[0] {
                    "order" => root_order = t[1..].iter().map(|s| s.to_ascii_lowercase()).collect(),
                    "axis" if t.len() > 1 => root_axis = t[1].to_string(),
                    "position" if t.len() >= 4 => {
                        root_position = Vec3::new(
                            num(name, line, t[1])?,
                            num(name, line, t[2])?,
                            num(name, line, t[3])?,
                        )
                    }
                    "orientation" if t.len() >= 4 => {
                        root_orientation = Vec3::new(
                            num(name, line, t[1])?,
                            num(name, line, t[2])?,
                            num(name, line, t[3])?,
                        )
                    }
                    _ => {}
                },
                "bonedata" => match t[0] {
                    "begin" => {
                        cur = Some(Bone {
                            name: String::new(),
                            direction: Vec3::ZERO,
                            length: 0.0,
                            c: Mat3::IDENTITY,
                            dofs: Vec::new(),
                            parent: None,
                        })
                    }
                    "end" => {
                        let mut b = cur.take().ok_or_else(|| {
                            DataError::new(name, format!("line {line}: `end` without `begin`"))
                        })?;
                        if let Some((v, order)) = axis_pending.take() {
                            b.c = euler(&order.chars().collect::<Vec<_>>(), &v, degrees);
                        }
                        if b.name.is_empty() {
                            return Err(DataError::new(
                                name,
                                format!("line {line}: a bone without a name"),
                            ));
                        }
                        bones.push(b);
                    }
                    _ => {
                        let b = cur.as_mut().ok_or_else(|| {
                            DataError::new(
                                name,
                                format!("line {line}: bone data outside `begin`/`end`"),
                            )
                        })?;
                        match t[0] {
                            "name" if t.len() > 1 => b.name = t[1].to_string(),
                            "direction" if t.len() >= 4 => {
                                b.direction = Vec3::new(
                                    num(name, line, t[1])?,
                                    num(name, line, t[2])?,
                                    num(name, line, t[3])?,
                                )
                            }
                            "length" if t.len() > 1 => b.length = num(name, line, t[1])?,
                            "axis" if t.len() >= 5 => {
                                axis_pending = Some((
                                    vec![
                                        num(name, line, t[1])?,
                                        num(name, line, t[2])?,
                                        num(name, line, t[3])?,
                                    ],
                                    t[4].to_string(),
                                ))
                            }
                            "dof" => {
                                b.dofs = t[1..].iter().map(|s| s.to_ascii_lowercase()).collect()
                            }
                            _ => {}
                        }
                    }
                },
                "hierarchy" if t[0] != "begin" && t[0] != "end" => {
                    hierarchy
                        .push((t[0].to_string(), t[1..].iter().map(|s| s.to_string()).collect()));
                }
                _ => {}
            }
        }
        if bones.is_empty() {
            return Err(DataError::new(name, "no bones in `:bonedata`"));
        }
        let index: HashMap<String, usize> =
            bones.iter().enumerate().map(|(i, b)| (b.name.clone(), i)).collect();
        for (parent, children) in &hierarchy {
            let p = if parent == "root" {
                None
            } else {
                Some(*index.get(parent).ok_or_else(|| {
                    DataError::new(name, format!("the hierarchy names an unknown bone `{parent}`"))
                })?)
            };
            for c in children {
                let ci = *index.get(c).ok_or_else(|| {
                    DataError::new(name, format!("the hierarchy names an unknown bone `{c}`"))
                })?;
                bones[ci].parent = p;
            }
        }
        // Parents must come before children for one-pass FK.
        let mut order: Vec<usize> = Vec::new();
        let mut placed = vec![false; bones.len()];
        while order.len() < bones.len() {
            let before = order.len();
            for i in 0..bones.len() {
                if !placed[i] && bones[i].parent.is_none_or(|p| placed[p]) {
                    placed[i] = true;
                    order.push(i);
                }
            }
            if order.len() == before {
                return Err(DataError::new(name, "the bone hierarchy has a cycle"));
            }
        }
        let old: Vec<Bone> = bones.clone();
        let remap: HashMap<usize, usize> =
            order.iter().enumerate().map(|(new, &old_i)| (old_i, new)).collect();
        let bones: Vec<Bone> = order
            .iter()
            .map(|&i| Bone { parent: old[i].parent.map(|p| remap[&p]), ..old[i].clone() })
            .collect();
        if root_order.is_empty() {
            root_order = ["tx", "ty", "tz", "rx", "ry", "rz"].map(String::from).to_vec();
        }
        let root_c =
            euler(&root_axis.chars().collect::<Vec<_>>(), &root_orientation.to_array(), degrees);
        // `length 0.45`: one unit is 1/0.45 inch.
        let metres_per_unit = 0.0254 / length_unit;
        Ok(Asf { bones, root_order, root_c, root_position, metres_per_unit, degrees })
    }

    pub fn bone_names(&self) -> impl Iterator<Item = &str> {
        self.bones.iter().map(|b| b.name.as_str())
    }

    /// Read AMC frames and pose them: one `SourceClip` of bone-end positions.
    pub fn clip(&self, name: &str, amc: &str, fps: f32) -> Result<SourceClip, DataError> {
        let index: HashMap<&str, usize> =
            self.bones.iter().enumerate().map(|(i, b)| (b.name.as_str(), i)).collect();
        let mut frames: Vec<HashMap<String, Vec<f32>>> = Vec::new();
        for (i, raw) in amc.lines().enumerate() {
            let line = i + 1;
            let l = raw.trim();
            if l.is_empty() || l.starts_with('#') || l.starts_with(':') {
                continue;
            }
            let t: Vec<&str> = l.split_whitespace().collect();
            if t.len() == 1 && t[0].chars().all(|c| c.is_ascii_digit()) {
                frames.push(HashMap::new());
                continue;
            }
            let frame = frames.last_mut().ok_or_else(|| {
                DataError::new(name, format!("line {line}: values before the first frame number"))
            })?;
            let values =
                t[1..].iter().map(|v| num(name, line, v)).collect::<Result<Vec<f32>, _>>()?;
            let expected = if t[0] == "root" {
                self.root_order.len()
            } else {
                self.bones
                    .get(*index.get(t[0]).ok_or_else(|| {
                        DataError::new(
                            name,
                            format!("line {line}: bone `{}` is not in the skeleton", t[0]),
                        )
                    })?)
                    .unwrap()
                    .dofs
                    .len()
            };
            if values.len() != expected {
                return Err(DataError::new(
                    name,
                    format!(
                        "line {line}: `{}` has {} values, its skeleton declares {expected}",
                        t[0],
                        values.len()
                    ),
                ));
            }
            frame.insert(t[0].to_string(), values);
        }
        if frames.is_empty() {
            return Err(DataError::new(name, "the clip has no frames"));
        }
        let s = self.metres_per_unit;
        let mut joint_names = vec!["root".to_string()];
        joint_names.extend(self.bones.iter().map(|b| b.name.clone()));
        let mut positions = Vec::with_capacity(frames.len());
        for f in &frames {
            let root =
                f.get("root").ok_or_else(|| DataError::new(name, "a frame without `root`"))?;
            let mut t = self.root_position;
            let (mut rot_axes, mut rot_vals) = (Vec::new(), Vec::new());
            for (k, v) in self.root_order.iter().zip(root) {
                match k.as_str() {
                    "tx" => t.x += v,
                    "ty" => t.y += v,
                    "tz" => t.z += v,
                    r => {
                        rot_axes.push(r.chars().nth(1).unwrap_or('x'));
                        rot_vals.push(*v);
                    }
                }
            }
            let root_r =
                self.root_c * euler(&rot_axes, &rot_vals, self.degrees) * self.root_c.inverse();
            let mut world = vec![Mat3::IDENTITY; self.bones.len()];
            let mut end = vec![Vec3::ZERO; self.bones.len()];
            let mut out = vec![t * s];
            for (i, b) in self.bones.iter().enumerate() {
                let (pr, start) = match b.parent {
                    Some(p) => (world[p], end[p]),
                    None => (root_r, t),
                };
                let m = match f.get(&b.name) {
                    Some(v) => euler(
                        &b.dofs.iter().map(|d| d.chars().nth(1).unwrap_or('x')).collect::<Vec<_>>(),
                        v,
                        self.degrees,
                    ),
                    None => Mat3::IDENTITY,
                };
                world[i] = pr * b.c * m * b.c.inverse();
                end[i] = start + world[i] * (b.direction * b.length);
                out.push(end[i] * s);
            }
            positions.push(out);
        }
        Ok(SourceClip { name: name.to_string(), fps, joint_names, positions })
    }
}
