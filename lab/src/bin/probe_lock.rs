//! How far the contact pass moves the feet (developer probe): per leg, the share of frames
//! whose ankle the foot lock moves by more than 5, 10 and 30 cm, on a script's motion; and
//! how much of the transitions' foot skate comes from toes slower or faster than a contact.
//! `cargo run --release -p choreo-lab --bin probe_lock -- SCRIPT`
use choreo::lang::compile::{Options, compile_source};
use choreo_lab::anchored;

fn main() {
    let path = std::env::args().nth(1).expect("a script");
    let src = std::fs::read_to_string(&path).unwrap();
    let plan =
        anchored(compile_source(&path, src, None, &Options::default())).plan.expect("compiles");
    let models = choreo::engine::run::Models {
        walk: choreo::engine::walk::WalkModel::shipped().unwrap(),
        trans: Some(choreo::engine::transition::TransModel::shipped().unwrap()),
    };
    // `LOCK_SPEED`, `LOCK_SLIDE`, `LOCK_HEIGHT` override the contact pass's parameters.
    let env = |k: &str| std::env::var(k).ok().and_then(|v| v.parse::<f32>().ok());
    let d = choreo::engine::contact::FootLock::default();
    let lock = choreo::engine::contact::FootLock {
        speed: env("LOCK_SPEED").unwrap_or(d.speed),
        max_slide: env("LOCK_SLIDE").unwrap_or(d.max_slide),
        height: env("LOCK_HEIGHT").unwrap_or(d.height),
        ..d
    };
    let p = choreo::engine::run::run(
        &plan,
        &models,
        {
            let mut p = choreo::engine::run::EngineParams::default();
            p.passes.foot_lock = Some(lock);
            p
        },
        None,
    )
    .unwrap();
    let locked = &p.motion;
    let free = choreo::engine::run::run(
        &plan,
        &models,
        {
            let mut p = choreo::engine::run::EngineParams::default();
            p.passes.foot_lock = None;
            p
        },
        None,
    )
    .unwrap()
    .motion;
    let skel = choreo::body::Skeleton::get();
    let (a, b) = (locked.positions(skel), free.positions(skel));
    let root = locked.root.iter().zip(&free.root).map(|(p, q)| p.distance(*q)).fold(0.0, f32::max);
    println!("{} frames; the pelvis differs by at most {:.1} cm", locked.len(), 100.0 * root);
    let mesh = choreo::body::mesh::BodyMesh::get();
    for leg in [10, 11] {
        let v = mesh.toe_tip(leg);
        let mut h: Vec<f32> = (0..free.len())
            .map(|f| mesh.skin_vertex(skel, &free.pose(skel, f), v).y - plan.scene.floor_height)
            .collect();
        h.sort_by(f32::total_cmp);
        println!(
            "toe tip {leg} over the floor ({:.3} m): 10th percentile {:.1} cm, median {:.1}, 90th {:.1}",
            plan.scene.floor_height,
            100.0 * h[h.len() / 10],
            100.0 * h[h.len() / 2],
            100.0 * h[9 * h.len() / 10]
        );
    }
    for (name, ankle) in [("left", 7), ("right", 8)] {
        let moved: Vec<f32> = a.iter().zip(&b).map(|(p, q)| p[ankle].distance(q[ankle])).collect();
        let share =
            |t: f32| 100.0 * moved.iter().filter(|d| **d > t).count() as f32 / moved.len() as f32;
        let mean = moved.iter().sum::<f32>() / moved.len() as f32;
        println!(
            "{name} ankle: moved {:.1} cm on average; > 5 cm in {:.0}% of frames, > 10 cm in {:.0}%, > 30 cm in {:.0}%",
            100.0 * mean,
            share(0.05),
            share(0.1),
            share(0.3)
        );
    }
    // Where the skate of the transition frames comes from: the paper's per-frame weight
    // v·(2 − 2^(h/H)) of the right toe tip, split by the toe's speed.
    let v = mesh.toe_tip(11);
    let track: Vec<glam::Vec3> =
        (0..p.motion.len()).map(|f| mesh.skin_vertex(skel, &p.motion.pose(skel, f), v)).collect();
    let (mut slow, mut fast, mut frames) = (0.0f32, 0.0f32, 0usize);
    for ph in p.phases.iter().filter(|ph| {
        matches!(
            ph.kind,
            choreo::engine::run::PhaseKind::Into | choreo::engine::run::PhaseKind::Out
        )
    }) {
        for f in ph.frames.clone().filter(|&f| f > 0) {
            frames += 1;
            let w =
                choreo::eval::skate::step_skate(track[f - 1], track[f], plan.scene.floor_height);
            let step = track[f].with_y(0.0).distance(track[f - 1].with_y(0.0));
            if step * p.motion.fps < lock.speed { slow += w } else { fast += w }
        }
    }
    println!(
        "transition frames {frames}: right toe skate {:.2} cm/frame from toes slower than {} m/s, {:.2} from faster ones",
        slow / frames as f32,
        lock.speed,
        fast / frames as f32
    );
}
