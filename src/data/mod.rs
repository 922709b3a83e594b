//! Motion capture in: BVH files (`bvh`), read through gzip when compressed (`read`), and
//! retargeted onto choreo's skeleton (`retarget`, with a joint map per source skeleton in
//! `maps`).

pub mod amass;
pub mod asf;
pub mod bvh;
pub mod dataset;
pub mod maps;
pub mod poses;
pub mod read;
pub mod report;
pub mod retarget;
pub mod usda;

pub use crate::files::DataError;

/// A motion file (BVH or ASF/AMC, gzip or not) retargeted onto choreo's skeleton at 30 fps.
pub fn load_motion(path: &std::path::Path, z_up: bool) -> Result<retarget::Retargeted, DataError> {
    if path.to_string_lossy().to_ascii_lowercase().ends_with(".npz") {
        // SMPL pose parameters need no retargeting: same joints, same rest.
        return Ok(retarget::Retargeted {
            motion: amass::load(path, z_up)?,
            bone_error_deg: Vec::new(),
        });
    }
    let (clip, map) = load_source(path, z_up)?;
    let mut r = retarget::retarget(&clip, map)?;
    r.motion = r.motion.resample(crate::motion::FPS);
    Ok(r)
}

/// Every file through [`load_motion`], on two worker threads (retargeting is the cost, and
/// this machine has two cores), in the files' order; `progress(done, total)` as they finish.
pub fn load_all(
    files: &[std::path::PathBuf],
    progress: &(impl Fn(usize, usize) + Sync),
) -> Vec<Result<crate::motion::Motion, DataError>> {
    let done = std::sync::atomic::AtomicUsize::new(0);
    let mut out: Vec<Option<Result<crate::motion::Motion, DataError>>> =
        (0..files.len()).map(|_| None).collect();
    std::thread::scope(|s| {
        let workers: Vec<_> = (0..2)
            .map(|w| {
                let done = &done;
                s.spawn(move || {
                    (w..files.len())
                        .step_by(2)
                        .map(|i| {
                            let r = load_motion(&files[i], false).map(|r| r.motion);
                            progress(
                                done.fetch_add(1, std::sync::atomic::Ordering::Relaxed) + 1,
                                files.len(),
                            );
                            (i, r)
                        })
                        .collect::<Vec<_>>()
                })
            })
            .collect();
        for h in workers {
            for (i, r) in h.join().unwrap_or_default() {
                out[i] = Some(r);
            }
        }
    });
    out.into_iter()
        .zip(files)
        .map(|(r, f)| {
            r.unwrap_or_else(|| {
                Err(DataError::new(f.display().to_string(), "reading it failed unexpectedly"))
            })
        })
        .collect()
}

fn is_amc(path: &std::path::Path) -> bool {
    let n = path.to_string_lossy().to_ascii_lowercase();
    n.ends_with(".amc") || n.ends_with(".amc.gz")
}

/// A motion file as source joint positions, with the joint map that reads it.
pub fn load_source(
    path: &std::path::Path,
    z_up: bool,
) -> Result<(retarget::SourceClip, &'static maps::JointMap), DataError> {
    let name = path.display().to_string();
    if is_amc(path) {
        let asf_path = find_asf(path)?;
        let asf = asf::Asf::parse(&asf_path.display().to_string(), &read::text(&asf_path)?)?;
        // AMC carries no frame rate: HDM05 names it (`_120.amc`), CMU records at 120 fps.
        let stem = path.file_name().map(|n| n.to_string_lossy().to_string()).unwrap_or_default();
        let fps = stem
            .split(['_', '.'])
            .filter_map(|t| t.parse::<f32>().ok())
            .rfind(|f| [24.0, 25.0, 30.0, 60.0, 100.0, 120.0].contains(f))
            .unwrap_or(120.0);
        let mut clip = asf.clip(&name, &read::text(path)?, fps)?;
        if z_up {
            for f in &mut clip.positions {
                for p in f.iter_mut() {
                    *p = glam::Vec3::new(p.x, p.z, -p.y);
                }
            }
        }
        let map = &maps::ASF;
        if let Some(missing) = map.joints.iter().flatten().find(|j| clip.joint(j).is_none()) {
            return Err(DataError::new(
                &name,
                format!("the skeleton has no bone `{missing}` (the asf joint map needs it)"),
            ));
        }
        return Ok((clip, map));
    }
    let bvh = bvh::Bvh::load(path)?;
    let map = maps::detect(|n| bvh.joint(n).is_some()).ok_or_else(|| {
        let names: Vec<&str> = bvh.joints.iter().take(6).map(|j| j.name.as_str()).collect();
        DataError::new(
            &name,
            format!(
                "unknown skeleton (joints {} …): no joint map fits; known maps: bandai, cmu, asf",
                names.join(", ")
            ),
        )
    })?;
    Ok((retarget::SourceClip::from_bvh(&name, &bvh, map, z_up), map))
}

/// The ASF skeleton of an AMC clip: in its folder, the `.asf` whose name (without extension)
/// starts the clip's name (`HDM_mm.asf` for `HDM_mm_grabHighR_018_120.amc`), or the only one.
fn find_asf(amc: &std::path::Path) -> Result<std::path::PathBuf, DataError> {
    let name = amc.display().to_string();
    let dir =
        amc.parent().filter(|d| !d.as_os_str().is_empty()).unwrap_or(std::path::Path::new("."));
    let clip = amc.file_name().map(|n| n.to_string_lossy().to_string()).unwrap_or_default();
    let asfs: Vec<std::path::PathBuf> = std::fs::read_dir(dir)
        .map_err(|e| DataError::new(&name, format!("cannot list its folder: {e}")))?
        .flatten()
        .map(|e| e.path())
        .filter(|p| p.extension().is_some_and(|e| e.eq_ignore_ascii_case("asf")))
        .collect();
    let by_prefix: Vec<&std::path::PathBuf> = asfs
        .iter()
        .filter(|p| p.file_stem().is_some_and(|s| clip.starts_with(&*s.to_string_lossy())))
        .collect();
    match (by_prefix.as_slice(), asfs.as_slice()) {
        ([one], _) => Ok((*one).clone()),
        (_, [one]) => Ok(one.clone()),
        _ => Err(DataError::new(
            &name,
            "no ASF skeleton next to it (an AMC clip needs the .asf its name starts with)",
        )),
    }
}
