//! Print a clip's key joints over time (developer probe): `cargo run --release -p choreo-lab --bin probe_clip CLIP`.
fn main() {
    let path = std::env::args().nth(1).expect("clip path");
    let r = choreo::data::load_motion(std::path::Path::new(&path), false).unwrap();
    let s = choreo::body::Skeleton::get();
    let n = r.motion.len();
    for f in (0..n).step_by((n / 8).max(1)) {
        let p = r.motion.pose(s, f).positions;
        let fwd = r.motion.rotations[f][0] * glam::Vec3::Z;
        println!(
            "frame {f:4}: pelvis {:.2} head {:.2} ltoe {:.2} rtoe {:.2} lhand {:.2} rhand {:.2} facing ({:.2},{:.2}) lknee_fwd {:.2}",
            p[0],
            p[15].y,
            p[10].y,
            p[11].y,
            p[22],
            p[23],
            fwd.x,
            fwd.z,
            // Knee bends forward: the knee lies in front of the hip–ankle line.
            ((p[4] - (p[1] + p[7]) * 0.5).dot(fwd))
        );
    }
}
