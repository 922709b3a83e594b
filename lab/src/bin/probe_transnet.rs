//! TransNet against linear interpolation on every held-out window of the transitions cache
//! (`choreo data transitions`), in mean joint position error (cm): per clip that is not
//! walking (every clip with `ALL=1`), then overall; `RAW=1`: the network's frames without the joins.
//! `cargo run --release -p choreo-lab --bin probe_transnet -- [CHECKPOINT_DIR]` (default: the shipped weights).
use choreo::data::dataset::Dataset;
use choreo::engine::transition::TransModel;
use choreo::motion::Motion;
use choreo::motion::features::decode;
use std::path::Path;
fn err(s: &choreo::body::Skeleton, a: &Motion, b: &Motion) -> f32 {
    let mut e = 0.0;
    for i in 0..a.len() {
        let (x, y) = (
            s.fk(a.root[i], &a.rotations[i]).positions,
            s.fk(b.root[i], &b.rotations[i]).positions,
        );
        e += (0..24).map(|j| x[j].distance(y[j])).sum::<f32>() / 24.0;
    }
    e / a.len() as f32
}
/// Mean horizontal root error.
fn root_err(a: &Motion, b: &Motion) -> f32 {
    a.root.iter().zip(&b.root).map(|(x, y)| x.with_y(0.0).distance(y.with_y(0.0))).sum::<f32>()
        / a.len() as f32
}
fn main() {
    let ds = Dataset::load(Path::new("data/transitions.safetensors")).unwrap();
    let model = match std::env::args().nth(1) {
        Some(dir) => TransModel::load(Path::new(&dir)).unwrap(),
        None => TransModel::shipped().unwrap(),
    };
    let s = choreo::body::Skeleton::get();
    let raw = std::env::var_os("RAW").is_some();
    let (mut tn, mut tl, mut n) = (0.0, 0.0, 0);
    let (mut rn, mut rl) = (0.0, 0.0);
    let mut per: Vec<(String, f32, f32)> = Vec::new();
    for c in (0..ds.clips()).filter(|&c| ds.validation[c] && !ds.names[c].contains("mirrored")) {
        let m = decode(ds.clip(c), 30.0);
        let (mut cn, mut cl, mut k) = (0.0, 0.0, 0);
        let mut start = 0;
        while start + 90 <= m.len() {
            let seed = Motion {
                fps: 30.0,
                root: m.root[start..start + 30].to_vec(),
                rotations: m.rotations[start..start + 30].to_vec(),
            };
            let a = start + 89;
            let out = if raw {
                model.infill(&seed, m.root[a], &m.rotations[a]).unwrap()
            } else {
                let mut o = model.transition(&seed, m.root[a], &m.rotations[a]).unwrap();
                o.root.pop();
                o.rotations.pop();
                o
            };
            let truth = Motion {
                fps: 30.0,
                root: m.root[start + 30..a].to_vec(),
                rotations: m.rotations[start + 30..a].to_vec(),
            };
            let (r0, q0) = (m.root[start + 29], m.rotations[start + 29]);
            let mut lerp = Motion::new(30.0);
            for i in 1..=59 {
                let t = i as f32 / 60.0;
                lerp.push(
                    r0.lerp(m.root[a], t),
                    std::array::from_fn(|j| q0[j].slerp(m.rotations[a][j], t)),
                );
            }
            cn += err(s, &out, &truth);
            cl += err(s, &lerp, &truth);
            k += 1;
            rn += root_err(&out, &truth);
            rl += root_err(&lerp, &truth);
            start += 90;
        }
        if k > 0 {
            per.push((ds.names[c].clone(), cn / k as f32 * 100.0, cl / k as f32 * 100.0));
            tn += cn;
            tl += cl;
            n += k;
        }
    }
    for (nm, a, b) in &per {
        if std::env::var("ALL").is_ok() || !nm.contains("walk") {
            println!("{nm}: {a:.2} vs {b:.2}");
        }
    }
    println!(
        "{} clips, {n} windows: TransNet {:.2} cm, linear {:.2} cm per joint; horizontal root {:.2} cm against {:.2}",
        per.len(),
        tn / n as f32 * 100.0,
        tl / n as f32 * 100.0,
        rn / n as f32 * 100.0,
        rl / n as f32 * 100.0
    );
}
