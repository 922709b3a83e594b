//! Teacher-forced next-frame root error of a checkpoint on validation windows, in the trainer's
//! own terms (developer probe): `cargo run --release -p choreo-lab --bin probe_teacher -- CHECKPOINT`.
use choreo::data::dataset::Dataset;
use choreo::train::walknet::{Options, State, Trainer};

fn main() {
    let dir = std::path::PathBuf::from(std::env::args().nth(1).expect("checkpoint dir"));
    let state: State =
        serde_json::from_str(&std::fs::read_to_string(dir.join("state.json")).unwrap()).unwrap();
    let ds = Dataset::load(std::path::Path::new("data/walk.safetensors")).unwrap();
    let opts = Options {
        config: state.config,
        steps: 0,
        batch: 64,
        lr: 0.0,
        dir: dir.clone(),
        checkpoint_every: 1,
        validate_every: 1,
        seed: 5,
        input_noise: 0.0,
        rollout: 0,
        foot_weight: 0.0,
        contact_weight: 0.0,
        clip_grad_norm: None,
    };
    let mut t = Trainer::new(&opts, &ds).unwrap();
    let (x, y) = t.batch(&ds, 64, 0).unwrap();
    let p = t.net.forward(&x).unwrap();
    let p = p.to_vec3::<f32>().unwrap();
    let y = y.to_vec3::<f32>().unwrap();
    let x = x.to_vec3::<f32>().unwrap();
    for h in [0, 1, 5, 29] {
        let (mut e, mut c, mut v) = (0.0, 0.0, 0.0);
        for b in 0..64 {
            let d = |a: &Vec<f32>, k: usize| a[k] * t.std[k] + t.mean[k];
            let err = ((d(&p[b][h], 0) - d(&y[b][h], 0)).powi(2)
                + (d(&p[b][h], 2) - d(&y[b][h], 2)).powi(2))
            .sqrt();
            let copy = ((d(&x[b][29], 0) - d(&y[b][h], 0)).powi(2)
                + (d(&x[b][29], 2) - d(&y[b][h], 2)).powi(2))
            .sqrt();
            let ext = |k: usize| {
                d(&x[b][29], k) + (d(&x[b][29], k) - d(&x[b][24], k)) / 5.0 * (h + 1) as f32
            };
            v += ((ext(0) - d(&y[b][h], 0)).powi(2) + (ext(2) - d(&y[b][h], 2)).powi(2)).sqrt();
            e += err;
            c += copy;
        }
        println!(
            "frame +{}: root error {:.3} m (copying the last input frame: {:.3} m; its velocity: {:.3} m)",
            h + 1,
            e / 64.0,
            c / 64.0,
            v / 64.0
        );
    }
    println!("std of root x, y, z: {:.3} {:.3} {:.3}", t.std[0], t.std[1], t.std[2]);
}
