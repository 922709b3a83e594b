//! Where WalkNet's teacher-forced forecast puts the feet (developer probe): per forecast
//! frame, how far the data's planted foot joints step in the prediction, the foot joints' and
//! the root's error, on 64 random training windows without input noise.
//! `cargo run --release -p choreo-lab --bin probe_feet_loss -- CHECKPOINT_DIR` (needs `data/walk.safetensors`).
use candle_core::{D, Tensor};
fn main() {
    let dir = std::path::PathBuf::from(std::env::args().nth(1).unwrap());
    let ds = choreo::data::dataset::Dataset::load(std::path::Path::new("data/walk.safetensors"))
        .unwrap();
    let opts = choreo::train::walknet::Options {
        config: choreo::nets::walknet::WalkNetConfig::SMALL,
        steps: 0,
        batch: 32,
        lr: 0.0,
        dir,
        checkpoint_every: 1000,
        validate_every: 1000,
        seed: 7,
        input_noise: 0.0,
        rollout: 0,
        foot_weight: 0.0,
        contact_weight: 0.0,
        clip_grad_norm: None,
    };
    let mut t = choreo::train::walknet::Trainer::new(&opts, &ds).unwrap();
    let (x, y) = t.batch(&ds, 64, 0).unwrap();
    let fl =
        choreo::train::feet::FootLoss::new(&t.mean, &t.std, 30, &candle_core::Device::Cpu).unwrap();
    let p = t.net.forward(&x).unwrap();
    let (fp, ft, fx) = (fl.feet(&p).unwrap(), fl.feet(&y).unwrap(), fl.feet(&x).unwrap());
    let last = fx.narrow(1, 29, 1).unwrap();
    let tb = Tensor::cat(&[last.clone(), ft.narrow(1, 0, 29).unwrap()], 1).unwrap();
    let pb = Tensor::cat(&[last.clone(), fp.narrow(1, 0, 29).unwrap()], 1).unwrap();
    let h = |a: &Tensor, b: &Tensor| {
        let s = (a - b).unwrap();
        (s.narrow(3, 0, 1).unwrap().sqr().unwrap() + s.narrow(3, 2, 1).unwrap().sqr().unwrap())
            .unwrap()
            .sqrt()
            .unwrap()
            .squeeze(3)
            .unwrap()
    };
    let ts = h(&ft, &tb).to_vec3::<f32>().unwrap();
    let ps = h(&fp, &pb).to_vec3::<f32>().unwrap();
    let err = (&fp - &ft)
        .unwrap()
        .sqr()
        .unwrap()
        .sum(D::Minus1)
        .unwrap()
        .sqrt()
        .unwrap()
        .to_vec3::<f32>()
        .unwrap();
    for f in [0usize, 1, 2, 5, 10, 20, 29] {
        let (mut s, mut n, mut e, mut all) = (0.0, 0, 0.0, 0.0);
        for b in 0..64 {
            for j in 0..4 {
                all += ts[b][f][j];
                e += err[b][f][j];
                if ts[b][f][j] < 0.01 {
                    s += ps[b][f][j];
                    n += 1;
                }
            }
        }
        println!(
            "frame {f}: planted {n}, predicted step at planted {:.2} cm, true step mean {:.2} cm, foot error {:.2} cm",
            100.0 * s / n as f32,
            100.0 * all / 256.0,
            100.0 * e / 256.0
        );
    }
    let m: Vec<f32> = t.mean.clone();
    let sd = t.std.clone();
    let den = |v: &Tensor| -> Vec<Vec<Vec<f32>>> {
        v.to_vec3::<f32>()
            .unwrap()
            .into_iter()
            .map(|b| {
                b.into_iter()
                    .map(|f| f.iter().enumerate().map(|(i, x)| x * sd[i] + m[i]).collect())
                    .collect()
            })
            .collect()
    };
    let (dp, dy, dx) = (den(&p), den(&y), den(&x));
    for f in [0usize, 1, 10] {
        let e: f32 = (0..64)
            .map(|b| {
                ((dp[b][f][0] - dy[b][f][0]).powi(2) + (dp[b][f][2] - dy[b][f][2]).powi(2)).sqrt()
            })
            .sum::<f32>()
            / 64.0;
        println!("root error frame {f}: {:.2} cm", e * 100.0);
    }
    let st: f32 = (0..64)
        .map(|b| {
            ((dx[b][29][0] - dy[b][0][0]).powi(2) + (dx[b][29][2] - dy[b][0][2]).powi(2)).sqrt()
        })
        .sum::<f32>()
        / 64.0;
    let ps: f32 = (0..64)
        .map(|b| {
            ((dx[b][29][0] - dp[b][0][0]).powi(2) + (dx[b][29][2] - dp[b][0][2]).powi(2)).sqrt()
        })
        .sum::<f32>()
        / 64.0;
    let span = |d: &Vec<Vec<Vec<f32>>>| {
        (0..64)
            .map(|b| {
                ((d[b][29][0] - d[b][0][0]).powi(2) + (d[b][29][2] - d[b][0][2]).powi(2)).sqrt()
            })
            .sum::<f32>()
            / 64.0
    };
    println!(
        "root step input→frame 0: data {:.2} cm, predicted {:.2} cm; root travel over the 30 forecast frames: data {:.1} cm, predicted {:.1} cm",
        st * 100.0,
        ps * 100.0,
        span(&dy) * 100.0,
        span(&dp) * 100.0
    );
    let _ = &mut t;
}
