//! How the walks after actions start (developers): for each walk phase of a script, the angle
//! between the body's heading and the path over its first second, and its pace.
//! `cargo run --release --example probe_walk_out -- SCRIPT`
use choreo::engine::run::PhaseKind;
use choreo::lang::compile::{compile_source, Options};

fn main() {
    let path = std::env::args().nth(1).expect("a script");
    let src = std::fs::read_to_string(&path).unwrap();
    let out = compile_source(&path, src, None, &Options::default());
    let plan = out.plan.expect("compiles");
    let models = choreo::engine::run::Models { walk: choreo::engine::walk::WalkModel::shipped().unwrap(), trans: Some(choreo::engine::transition::TransModel::shipped().unwrap()) };
    let p = choreo::engine::run::run(&plan, &models, Default::default()).unwrap();
    let m = &p.motion;
    let scene = choreo::scene::embedded::small_house(None).unwrap();
    let grid = choreo::nav::Grid::build(&scene, choreo::nav::NavConfig::default());
    let positions = m.positions(choreo::body::Skeleton::get());
    println!("seed walk covers {:.2} m", { let s = choreo::engine::walk::seed_walk(); s.root[0].with_y(0.0).distance(s.root[s.len() - 1].with_y(0.0)) });
    for (i, ph) in p.phases.iter().enumerate() {
        if ph.kind != PhaseKind::Walk {
            continue;
        }
        let prev = if i > 0 { format!("{:?}", p.phases[i - 1].kind) } else { "-".into() };
        let r = ph.frames.clone();
        let secs = r.len() as f32 / 30.0;
        let dist: f32 = r.clone().skip(1).map(|f| m.root[f].with_y(0.0).distance(m.root[f - 1].with_y(0.0))).sum();
        let net = m.root[r.start].with_y(0.0).distance(m.root[r.end - 1].with_y(0.0));
        let inside: Vec<usize> = r.clone().filter(|&f| positions[f].iter().any(|q| grid.is_inside(*q))).map(|f| f - r.start).collect();
        println!("line {:>3} after {prev:<5}: {:>4} frames, {:.1} m covered, {:.1} m net, {:.2} m/s; frames in furniture {inside:?}", ph.line, r.len(), dist, net, dist / secs);
    }
}
