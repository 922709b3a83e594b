//! The chained-action figures of a TransNet checkpoint on chained scripts: foot skate over the
//! transition frames (paper §4.3, right-toe vertex and toe joint), each anchor's keypoint error
//! over its hold frames, the pelvis and feet while sitting, the joint-speed jump at every join
//! between phases, the walks' pace, and the real-time factor. `ENGINE=FILE.ron` runs other engine
//! parameters (`lab/engines/`: without the contact pass, without its swing lift, …); `WALKS=1` prints each walk's pace second by second; `WALKNET=DIR` walks with a
//! WalkNet checkpoint instead of the shipped weights.
//! `cargo run --release -p choreo-lab --bin chain_metrics -- [TRANSNET_DIR] [--hall SEED] [SCRIPT ...]`
//! (default: the shipped TransNet, and the example scripts with actions in `scripts/`; with
//! `--hall`, the scripts run in the generated Kenney hall of `tests/common/room.rs`).
use choreo::body::joints::{JOINT_NAMES, joint_index};
use choreo::body::{JOINTS, Skeleton, mesh::BodyMesh};
use choreo::engine::run::{EngineParams, Models, PhaseKind, run};
use choreo::engine::transition::TransModel;
use choreo::engine::walk::WalkModel;
use choreo::eval::skate::{foot_skate, joint_skate};
use choreo::lang::compile::{Options, compile_path};
use choreo::plan::Step;
use choreo_lab::anchored;
use glam::Vec3;
use std::path::Path;

use choreo_lab::room;

fn main() {
    // As the binary runs the networks (src/main.rs): one thread.
    if std::env::var_os("RAYON_NUM_THREADS").is_none() {
        // SAFETY: no other thread has been started yet.
        unsafe { std::env::set_var("RAYON_NUM_THREADS", "1") };
    }
    let mut args: Vec<String> = std::env::args().skip(1).collect();
    // `--hall SEED`: the scripts run in the generated Kenney hall instead of their scene.
    let mut opts = Options::default();
    if let Some(i) = args.iter().position(|a| a == "--hall") {
        let seed: u64 = args.get(i + 1).and_then(|s| s.parse().ok()).expect("--hall SEED");
        args.drain(i..i + 2);
        let dir = std::env::temp_dir().join(format!("choreo-chain-hall-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        opts.scene = Some(room::large_room(&dir, seed));
        println!(
            "scene: the generated hall, seed {seed} ({})",
            opts.scene.as_ref().unwrap().display()
        );
    }
    let dir = if args.first().is_some_and(|a| Path::new(a).is_dir()) {
        Some(args.remove(0))
    } else {
        None
    };
    let mut scripts = args;
    if scripts.is_empty() {
        scripts = ["demo", "grab_three_heights", "long_chain", "afternoon"]
            .iter()
            .map(|s| format!("scripts/{s}.choreo"))
            .collect();
    }
    let walk = std::env::var("WALKNET")
        .map_or_else(|_| WalkModel::shipped(), |d| WalkModel::load(Path::new(&d)))
        .unwrap();
    let models = Models {
        walk,
        trans: Some(
            dir.map_or_else(TransModel::shipped, |d| TransModel::load(Path::new(&d))).unwrap(),
        ),
    };
    let skel = Skeleton::get();
    let mesh = BodyMesh::get();
    let toe = choreo::eval::right_toe_vertex(mesh);
    for script in &scripts {
        let out = anchored(compile_path(Path::new(script), &opts));
        let Some(plan) = out.plan else {
            println!(
                "{script}: does not compile: {}",
                out.diagnostics.iter().map(|d| d.message.clone()).collect::<Vec<_>>().join("; ")
            );
            continue;
        };
        let t = std::time::Instant::now();
        // `ENGINE=FILE.ron`: other engine parameters (`lab/engines/`).
        let params: EngineParams = choreo_lab::engine();
        let grid = out
            .scene
            .as_ref()
            .map(|s| choreo::nav::Grid::build(s, choreo::nav::NavConfig::default()));
        let p = match run(&plan, &models, params, grid.as_ref()) {
            Ok(p) => p,
            Err(e) => {
                println!("{script}: {e}");
                continue;
            }
        };
        let took = t.elapsed().as_secs_f64();
        let m = &p.motion;
        let floor = plan.scene.floor_height;
        let pos = m.positions(skel);
        let vertex = choreo::eval::vertex_track(m, mesh, skel, toe);
        // Skate over transition frames (each transition's own track, weighted by its length).
        let (mut sv, mut sj, mut n) = (0.0, 0.0, 0usize);
        for ph in p.phases.iter().filter(|ph| ph.kind.is_transition()) {
            let r = ph.frames.clone();
            let len = r.len();
            sv += foot_skate(&vertex[r.clone()], floor) * len as f32;
            sj += joint_skate(&pos[r].iter().map(|f| f[11]).collect::<Vec<_>>()) * len as f32;
            n += len;
        }
        println!(
            "{script}: {} frames ({:.1} s) in {took:.1} s, real-time ×{:.1}; transitions {n} frames: foot skate {:.2} cm/frame (toe vertex), {:.2} (toe joint)",
            m.len(),
            m.duration(),
            m.duration() as f64 / took,
            sv / n.max(1) as f32,
            sj / n.max(1) as f32
        );
        // Walks: the planned length against the time taken.
        let walks: Vec<&choreo::plan::Walk> = plan
            .steps
            .iter()
            .filter_map(|s| if let Step::Walk(w) = s { Some(w) } else { None })
            .collect();
        // Each walk's own phase (the second of real walking that ends a transition out is a walk
        // phase of the action's line).
        let walk_phases: Vec<_> = walks
            .iter()
            .map(|w| {
                p.phases
                    .iter()
                    .find(|ph| {
                        matches!(ph.kind, PhaseKind::Walk | PhaseKind::Step) && ph.line == w.line
                    })
                    .expect("every walk has its phase")
            })
            .collect();
        let planned: f32 = walks.iter().map(|w| w.length).sum();
        let covered = |r: &std::ops::Range<usize>| {
            r.clone()
                .skip(1)
                .map(|f| m.root[f].with_y(0.0).distance(m.root[f - 1].with_y(0.0)))
                .sum::<f32>()
        };
        let walk_frames: usize = walk_phases.iter().map(|ph| ph.frames.len()).sum();
        let walked: f32 = walk_phases.iter().map(|ph| covered(&ph.frames)).sum();
        let slowest = walk_phases
            .iter()
            .filter(|ph| ph.frames.len() > 30)
            .map(|ph| (covered(&ph.frames) / (ph.frames.len() as f32 / 30.0), ph.line))
            .fold((f32::MAX, 0), |a, b| if b.0 < a.0 { b } else { a });
        println!(
            "  walks: {} planned, {planned:.1} m; their frames cover {walked:.1} m in {:.1} s ({:.2} m/s; slowest of over a second, line {} at {:.2} m/s)",
            walks.len(),
            walk_frames as f32 / 30.0,
            walked / (walk_frames.max(1) as f32 / 30.0),
            slowest.1,
            slowest.0
        );
        if std::env::var_os("WALKS").is_some() {
            for (w, ph) in walks.iter().zip(&walk_phases) {
                let speeds: Vec<String> = ph
                    .frames
                    .clone()
                    .step_by(30)
                    .map(|f| {
                        format!(
                            "{:.2}",
                            m.root[(f + 30).min(m.len() - 1)]
                                .with_y(0.0)
                                .distance(m.root[f].with_y(0.0))
                        )
                    })
                    .collect();
                println!(
                    "    line {}: {:.1} m planned, {} frames; m per second: {}",
                    w.line,
                    w.length,
                    ph.frames.len(),
                    speeds.join(" ")
                );
            }
        }
        // Anchors over their holds.
        let acts: Vec<&choreo::plan::Act> = plan
            .steps
            .iter()
            .filter_map(|s| if let Step::Act(a) = s { Some(a) } else { None })
            .collect();
        let holds: Vec<_> = p.phases.iter().filter(|ph| ph.kind == PhaseKind::Hold).collect();
        for (a, h) in acts.iter().zip(&holds) {
            let mut worst = (0.0f32, "");
            for f in h.frames.clone() {
                for (j, kp) in &a.keypoints {
                    let i = joint_index(j).unwrap();
                    let want = Vec3::from_array(*kp) + Vec3::Y * choreo::ik::standing_height(i);
                    let e = pos[f][i].distance(want);
                    if e > worst.0 {
                        worst = (e, JOINT_NAMES[i]);
                    }
                }
            }
            if std::env::var_os("HOLDS").is_some() {
                for f in h.frames.clone() {
                    let e: Vec<String> = a
                        .keypoints
                        .iter()
                        .map(|(j, kp)| {
                            let i = joint_index(j).unwrap();
                            format!(
                                "{j} {:.1}",
                                pos[f][i].distance(
                                    Vec3::from_array(*kp)
                                        + Vec3::Y * choreo::ik::standing_height(i)
                                ) * 100.0
                            )
                        })
                        .collect();
                    println!("    frame {} of {:?}: {}", f, h.frames, e.join(", "));
                }
            }
            let mut line = format!(
                "  line {} `{}`: keypoints within {:.1} cm over the hold (worst {})",
                a.line,
                a.action,
                worst.0 * 100.0,
                worst.1
            );
            if a.action == "sit on"
                && let Some(kp) = a.keypoints.get("pelvis")
            {
                let dev = h.frames.clone().map(|f| (pos[f][0].y - kp[1]).abs()).fold(0.0, f32::max);
                let feet = h
                    .frames
                    .clone()
                    .map(|f| {
                        [10, 11]
                            .iter()
                            .map(|&j| pos[f][j].y - floor - choreo::ik::standing_height(j))
                            .fold(0.0, f32::max)
                    })
                    .fold(0.0, f32::max);
                line += &format!(
                    "; pelvis within {:.1} cm of seat + offset, feet at most {:.1} cm off the floor",
                    dev * 100.0,
                    feet * 100.0
                );
                // Sitting down: the transition into the hold. Does the pelvis sink below where
                // it sits, and do the feet slide?
                if let Some(into) =
                    p.phases.iter().find(|ph| ph.kind == PhaseKind::Into && ph.line == a.line)
                {
                    let lowest =
                        into.frames.clone().map(|f| pos[f][0].y).fold(f32::MAX, f32::min) - kp[1];
                    let slide = [10usize, 11].map(|j| {
                        joint_skate(
                            &pos[into.frames.clone()].iter().map(|f| f[j]).collect::<Vec<_>>(),
                        )
                    });
                    line += &format!(
                        "; sitting down: pelvis at lowest {:+.1} cm from its seated height, toe joints skate {:.2} / {:.2} cm/frame",
                        lowest * 100.0,
                        slide[0],
                        slide[1]
                    );
                }
            }
            println!("{line}");
        }
        // Joins: the fastest joint speed at each join against the fastest within its neighbours.
        let speed =
            |f: usize| (0..JOINTS).map(|j| pos[f][j].distance(pos[f - 1][j])).fold(0.0, f32::max);
        let mut worst = (0.0f32, 0usize);
        for w in p.phases.windows(2) {
            let join = w[1].frames.start;
            if join == 0 || join >= m.len() {
                continue;
            }
            let inside = w
                .iter()
                .flat_map(|ph| (ph.frames.start + 1..ph.frames.end).filter(|&f| f != join))
                .map(speed)
                .fold(1e-6, f32::max);
            let ratio = speed(join) / inside;
            if std::env::var("DEBUG").is_ok() && ratio > 1.0 {
                let j = (0..JOINTS)
                    .max_by(|&a, &b| {
                        pos[join][a]
                            .distance(pos[join - 1][a])
                            .total_cmp(&pos[join][b].distance(pos[join - 1][b]))
                    })
                    .unwrap_or(0);
                println!(
                    "    join {:?} (line {}) → {:?} (line {}) at frame {join}: joint {j} moves {:.1} cm, the fastest within {:.1} cm",
                    w[0].kind,
                    w[0].line,
                    w[1].kind,
                    w[1].line,
                    100.0 * speed(join),
                    100.0 * inside
                );
            }
            if ratio > worst.0 {
                worst = (ratio, w[1].line);
            }
        }
        println!(
            "  joins: the largest jump is {:.2}× the fastest joint speed within the neighbouring phases (line {})",
            worst.0, worst.1
        );
    }
}
