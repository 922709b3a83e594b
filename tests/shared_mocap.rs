//! NEEDS ../shared (the project's shared mocap; CI has it, users may not): the retargeting
//! report over every shared clip. Without ../shared/mocap these tests say so and pass.

use std::path::Path;

fn shared() -> Option<&'static Path> {
    let p = Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/../shared/mocap"));
    if p.exists() {
        Some(p)
    } else {
        eprintln!("skipped: {} not found (this test needs the project's shared data)", p.display());
        None
    }
}

#[test]
fn every_shared_clip_retargets_and_walks_gain_at_most_0_2_cm_per_frame_of_skate() {
    let Some(dir) = shared() else { return };
    let files = choreo::data::report::motion_files(dir);
    assert!(files.len() > 1000, "{} clips", files.len());
    let mut walks = 0;
    for f in &files {
        let r = choreo::data::report::report_clip(f).unwrap_or_else(|e| panic!("{e}"));
        assert!(r.frames > 0);
        if r.is_walk() {
            walks += 1;
            let added = r.skate_retargeted - r.skate_source;
            assert!(added <= 0.2, "{}: retargeting adds {added:.3} cm/frame of skate", r.path);
        }
        // Limbs follow the source exactly; only bones whose placement differs between
        // skeletons (hips, collars, first spine bone) may deviate.
        for (joint, e) in &r.bone_error_deg {
            if !["left_hip", "right_hip", "left_collar", "right_collar", "spine1"]
                .contains(&joint.as_str())
            {
                assert!(*e < 1.0, "{}: {joint} bone off by {e:.2}°", r.path);
            }
        }
    }
    assert!(walks >= 700, "{walks} walking clips");
}
