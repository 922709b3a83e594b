//! OBJ → [`Scene`]: one object per `o`/`g`, converted to choreo's frame (metres, Y up).

use super::geometry::{Aabb, Triangle};
use super::naming::category_of;
use super::sidecar::{Sidecar, UpAxis};
use super::{Scene, SceneError, SceneObject};
use glam::Vec3;
use std::io::BufReader;
use std::path::Path;

/// The up axis to use and where that choice came from, so messages can say which setting won.
#[derive(Clone, Copy, Debug)]
pub struct UpChoice {
    pub axis: UpAxis,
    pub explicit: bool,
}

/// Load a scene file and its optional sidecar `<file stem>.ron`. `up` (from the script or the
/// command line) wins over the sidecar; with neither, the file is taken as Y-up.
pub fn load_path(path: &Path, up: Option<UpAxis>) -> Result<Scene, SceneError> {
    let text = std::fs::read(path)
        .map_err(|e| SceneError::Io { path: path.display().to_string(), message: e.to_string() })?;
    let sidecar_path = path.with_extension("ron");
    let sidecar = match std::fs::read_to_string(&sidecar_path) {
        Ok(t) => Some(Sidecar::parse(&t).map_err(|m| SceneError::Sidecar {
            path: sidecar_path.display().to_string(),
            message: m,
        })?),
        Err(_) => None,
    };
    load_bytes(&path.display().to_string(), &text, sidecar, up)
}

pub fn load_bytes(
    name: &str,
    obj: &[u8],
    sidecar: Option<Sidecar>,
    up: Option<UpAxis>,
) -> Result<Scene, SceneError> {
    let sidecar = sidecar.unwrap_or_default();
    let choice = match (up, sidecar.up) {
        (Some(a), _) | (None, Some(a)) => UpChoice { axis: a, explicit: true },
        (None, None) => UpChoice { axis: UpAxis::Y, explicit: false },
    };
    let scale = sidecar.scale.unwrap_or(1.0);
    if !(scale.is_finite() && scale > 0.0) {
        return Err(SceneError::Invalid {
            path: name.into(),
            message: format!("scale {scale} in the sidecar must be a positive number"),
        });
    }
    let options = tobj::LoadOptions {
        triangulate: true,
        single_index: false,
        ignore_points: true,
        ignore_lines: true,
    };
    let (models, _materials) = tobj::load_obj_buf(&mut BufReader::new(obj), &options, |_| {
        Err(tobj::LoadError::OpenFileFailed)
    })
    .map_err(|e| SceneError::Invalid {
        path: name.into(),
        message: format!("not a readable OBJ file: {e}"),
    })?;

    let convert = |x: f32, y: f32, z: f32| -> Vec3 {
        let v = match choice.axis {
            UpAxis::Y => Vec3::new(x, y, z),
            // Z-up → Y-up: a rotation of −90° about X keeps the frame right-handed.
            UpAxis::Z => Vec3::new(x, z, -y),
        };
        v * scale
    };

    let mut objects: Vec<SceneObject> = Vec::new();
    for model in models {
        let instance = if model.name.trim().is_empty() {
            "unnamed".to_string()
        } else {
            model.name.trim().to_string()
        };
        if sidecar.excludes(&instance) {
            continue;
        }
        let p = &model.mesh.positions;
        let mut triangles = Vec::with_capacity(model.mesh.indices.len() / 3);
        let mut aabb = Aabb::empty();
        for tri in model.mesh.indices.chunks_exact(3) {
            let mut vs = [Vec3::ZERO; 3];
            for (k, &i) in tri.iter().enumerate() {
                let i = i as usize * 3;
                let Some(c) = p.get(i..i + 3) else {
                    return Err(SceneError::Invalid {
                        path: name.into(),
                        message: format!(
                            "object `{instance}` has a face with a vertex index out of range"
                        ),
                    });
                };
                vs[k] = convert(c[0], c[1], c[2]);
            }
            if vs.iter().any(|v| !v.is_finite()) {
                return Err(SceneError::Invalid {
                    path: name.into(),
                    message: format!(
                        "object `{instance}` has a vertex that is not a finite number"
                    ),
                });
            }
            for v in vs {
                aabb.grow(v);
            }
            triangles.push(Triangle(vs));
        }
        if triangles.is_empty() {
            continue;
        }
        let renamed = sidecar.rename.get(&instance).cloned().unwrap_or_else(|| instance.clone());
        let category =
            sidecar.relabel.get(&instance).cloned().unwrap_or_else(|| category_of(&instance));
        // Several groups with one name (OBJ allows it) are one object.
        if let Some(existing) = objects.iter_mut().find(|o| o.instance == renamed) {
            existing.triangles.extend(triangles);
            existing.aabb.union(&aabb);
        } else {
            let passable = sidecar.is_passable(&instance);
            objects.push(SceneObject {
                instance: renamed,
                file_name: instance,
                category,
                triangles,
                aabb,
                footprint: Vec::new(),
                passable,
            });
        }
    }
    if objects.is_empty() {
        return Err(SceneError::Invalid {
            path: name.into(),
            message:
                "the file has no faces (an OBJ scene needs `f` lines under `o` or `g` objects)"
                    .into(),
        });
    }
    let start = sidecar.start;
    Scene::new(name.to_string(), choice, objects, start)
}
