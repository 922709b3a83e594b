//! Build `assets/motion/seed_walk.npz` (developers): the first second of a Bandai normal walk,
//! retargeted, canonicalized to its last frame. `cargo run --release -p choreo-lab --bin make_seed`.
fn main() {
    let clip = std::path::Path::new(choreo_lab::ROOT)
        .join("tests/fixtures/mocap/bandai/dataset-2_walk_normal_013.bvh.gz");
    let m = choreo::data::load_motion(&clip, false).unwrap().motion;
    let seed = choreo::motion::Motion {
        fps: 30.0,
        root: m.root[30..60].to_vec(),
        rotations: m.rotations[30..60].to_vec(),
    };
    let seed = choreo::motion::canonical::Canonical::of_frame(&seed, 29).apply(&seed);
    let take = choreo::export::Take { motion: &seed, mesh: None, scene: None, doc: String::new() };
    std::fs::write(
        std::path::Path::new(choreo_lab::ROOT).join("assets/motion/seed_walk.npz"),
        choreo::export::smpl::write(&take),
    )
    .unwrap();
}
