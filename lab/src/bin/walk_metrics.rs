//! The walking figures: random walks across the small house and across a large
//! generated hall (`tests/common/room.rs`), and a 200 m loop. Each `--seed` draws other paths (and
//! another hall); seed 7 was used to tune the steering, seeds 3 and 42 were not looked at first.
//!
//! `cargo run --release -p choreo-lab --bin walk_metrics -- [CHECKPOINT_DIR] [--engine ENGINE.ron] [--paths N] [--seed S] [--loop-m M] [--loops N]`
//! `--engine` sets the engine's parameters as `choreo run --engine` does (`lab/engines/` has
//! the variants the docs measure: every pass off, no swing lift, …). Environment: `SPACING`
//! the distance between goals along a path; `DEBUG=1` lists the frames in
//! furniture, `DEBUG=2` also each walk's approach to its end, `DEBUG=3` the track of a walk with
//! frames in furniture.
use choreo_lab::room;

use choreo::engine::passes;
use choreo::engine::run::EngineParams;
use choreo::engine::walk::{WalkModel, follow, place_seed};
use choreo::eval::{Metrics, distance_to_path, evaluate};
use choreo::motion::Motion;
use choreo::nav::{self, Destination, Goal, Grid, NavConfig};
use choreo::scene::Scene;
use glam::Vec3;
use std::time::Instant;

struct Rng(u64);
impl Rng {
    fn uniform(&mut self) -> f32 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        (self.0 >> 11) as f32 / (1u64 << 53) as f32
    }
}

/// The engine's parameters: `--engine FILE.ron` (as `choreo run --engine`), else `ENGINE`'s
/// file, else the defaults.
static ENGINE: std::sync::OnceLock<EngineParams> = std::sync::OnceLock::new();

fn engine() -> &'static EngineParams {
    ENGINE.get_or_init(choreo_lab::engine)
}

/// Walk `goals` from a seed placed at `start` facing along the path's first segment, as the
/// engine starts a walk, then the engine's passes over the frames ([`passes::apply`], the
/// pipeline `choreo run` runs; the clearance passes only in a scene).
fn walk(
    model: &WalkModel,
    start: Vec3,
    facing: Vec3,
    goals: &[Goal],
    floor: f32,
    grid: Option<&Grid>,
) -> (Motion, usize) {
    let seed = place_seed(&choreo::engine::walk::seed_walk(), start, facing);
    let (m, reached) = follow(model, &seed, goals, engine().walk).expect("the network runs");
    let cx =
        passes::Context { lead_in: &seed, floor, obstacles: grid, held: &[], engine_placed: &[] };
    (passes::apply(m, &cx, &engine().passes), reached)
}

struct Row {
    length: f32,
    seconds: f32,
    reached: bool,
    m: Metrics,
}

fn scene_walks(
    model: &WalkModel,
    name: &str,
    scene: &Scene,
    paths: usize,
    rng: &mut Rng,
) -> Vec<Row> {
    let spacing = std::env::var("SPACING")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(NavConfig::default().goal_spacing);
    let radius = std::env::var("RADIUS")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(NavConfig::default().body_radius);
    let grid = Grid::build(
        scene,
        NavConfig { goal_spacing: spacing, body_radius: radius, ..NavConfig::default() },
    );
    let free: Vec<_> = grid.free_cells().collect();
    let mut rows = Vec::new();
    let mut tries = 0;
    while rows.len() < paths && tries < 1000 {
        tries += 1;
        let a = grid.center(free[(rng.uniform() * free.len() as f32) as usize % free.len()]);
        let b = grid.center(free[(rng.uniform() * free.len() as f32) as usize % free.len()]);
        if a.distance(b) < 4.0 {
            continue;
        }
        // Where `start at` would put the body (the end moves the same way in the planner).
        let a = nav::search::standing_spot(&grid, a);
        let Ok(w) = nav::plan_walk(&grid, scene, a, &[], &Destination::Point(b), |_, _| None)
        else {
            continue;
        };
        let goals = &w.route.goals;
        // Facing the way the route goes over its first metre: its first segment can be a few
        // centimetres that lead into a turn (from a start moved for standing room).
        let facing = (nav::path::point_at(&w.route.points, 1.0) - a)
            .with_y(0.0)
            .normalize_or(goals[0].tangent);
        let (m, reached) = walk(model, a, facing, goals, scene.floor_height, Some(&grid));
        let metrics =
            evaluate(&m, scene.floor_height, Some(&w.route.points), Some(w.end), Some(&grid));
        println!(
            "  {name} path {}: {:.1} m in {:.1} s, {} goals, reached {reached}/{}, final error {:.3} m",
            rows.len() + 1,
            w.route.length,
            m.duration(),
            goals.len(),
            goals.len(),
            metrics.final_goal_error.unwrap_or(f32::NAN)
        );
        if std::env::var("DEBUG").is_ok() {
            let last = goals.last().unwrap();
            let prev = &goals[goals.len().saturating_sub(2)];
            let skel = choreo::body::Skeleton::get();
            let mut hits = std::collections::BTreeMap::<(usize, String), usize>::new();
            let mut frames_in = Vec::new();
            let n = m.len();
            for (f, p) in m.positions(skel).iter().enumerate() {
                if p.iter().any(|q| grid.is_inside(*q)) {
                    frames_in.push(n - f);
                }
                for (j, q) in p.iter().enumerate() {
                    if grid.is_inside(*q)
                        && let Some(i) = grid.index(grid.cell_of(*q))
                    {
                        let owner = scene
                            .objects
                            .get(grid.owner[i] as usize)
                            .map_or("?".to_string(), |o| o.instance.clone());
                        *hits.entry((j, owner)).or_default() += 1;
                    }
                }
            }
            let skel_positions = m.positions(skel);
            for (f, p) in skel_positions
                .iter()
                .enumerate()
                .filter(|(_, p)| p.iter().any(|q| grid.is_inside(*q)))
            {
                let r = m.root[f];
                let heading = m.rotations[f][0] * Vec3::Z;
                println!(
                    "    frame {f}: root ({:.2},{:.2}) heading ({:.2},{:.2}), root clearance {:.2} m, off the route {:.2} m, off the goals' polyline {:.2} m",
                    r.x,
                    r.z,
                    heading.x,
                    heading.z,
                    grid.clearance_at(r),
                    distance_to_path(r, &w.route.points),
                    distance_to_path(
                        r,
                        &std::iter::once(a)
                            .chain(goals.iter().map(|g| g.position))
                            .collect::<Vec<_>>()
                    )
                );
                let _ = p;
            }
            if std::env::var("DEBUG").is_ok_and(|v| v == "3") && !frames_in.is_empty() {
                let rows: Vec<String> = (0..m.len())
                    .step_by(4)
                    .map(|f| {
                        let (r, h) =
                            (m.root[f], (m.rotations[f][0] * Vec3::Z).with_y(0.0).normalize());
                        format!(
                            "{f}:({:.2},{:.2}) {:.0}° {:.2}",
                            r.x,
                            r.z,
                            h.z.atan2(h.x).to_degrees(),
                            distance_to_path(r, &w.route.points)
                        )
                    })
                    .collect();
                println!("    track (frame: root, heading, off the route): {}", rows.join(" "));
                let lateral: Vec<String> = (1..m.len())
                    .filter_map(|f| {
                        let h = (m.rotations[f][0] * Vec3::Z).with_y(0.0).normalize();
                        let v = (m.root[f] - m.root[f - 1]).with_y(0.0) * m.fps;
                        let across = v.dot(Vec3::Y.cross(h));
                        (across.abs() > 0.5).then(|| format!("{f}:{across:+.2}"))
                    })
                    .collect();
                println!(
                    "    pelvis sideways faster than 0.5 m/s (frame: m/s): {}",
                    lateral.join(" ")
                );
            }
            if std::env::var("DEBUG").is_ok_and(|v| v == "2") {
                let t = last.tangent.with_y(0.0).normalize();
                let side = Vec3::Y.cross(t);
                let rows: Vec<String> = m
                    .root
                    .iter()
                    .zip(&m.rotations)
                    .skip(m.len().saturating_sub(45))
                    .map(|(r, q)| {
                        let d = (*r - last.position).with_y(0.0);
                        let h = (q[0] * Vec3::Z).with_y(0.0).normalize();
                        format!(
                            "({:+.2} {:+.2} {:+.0}°)",
                            d.dot(t),
                            d.dot(side),
                            t.cross(h).y.atan2(t.dot(h)).to_degrees()
                        )
                    })
                    .collect();
                println!("    approach (along, across, heading): {}", rows.join(" "));
            }
            println!(
                "    joints in blocked cells: {hits:?}; frames before the end: {frames_in:?}; start {:.2} m and end {:.2} m from furniture; {} frames",
                grid.clearance_at(a),
                grid.clearance_at(w.end),
                m.len()
            );
            let pace: Vec<String> = m
                .root
                .chunks(30)
                .collect::<Vec<_>>()
                .windows(2)
                .map(|w| format!("{:.2}", w[0][0].with_y(0.0).distance(w[1][0].with_y(0.0))))
                .collect();
            println!("    pace per second: {}", pace.join(" "));
            let corners: Vec<String> =
                w.route.points.iter().map(|p| format!("({:.2},{:.2})", p.x, p.z)).collect();
            println!("    route: {}", corners.join(" "));
            println!(
                "    end {:?} last goal {:?} (tangent {:?}) previous goal {:?}; walk ends at {:?}",
                w.end,
                last.position,
                last.tangent,
                prev.position,
                m.root.last().unwrap()
            );
        }
        rows.push(Row {
            length: w.route.length,
            seconds: m.duration(),
            reached: reached == goals.len(),
            m: metrics,
        });
    }
    rows
}

fn summary(name: &str, rows: &[Row]) {
    let n = rows.len() as f32;
    let mean = |f: &dyn Fn(&Metrics) -> f32| rows.iter().map(|r| f(&r.m)).sum::<f32>() / n;
    let max = |f: &dyn Fn(&Metrics) -> f32| rows.iter().map(|r| f(&r.m)).fold(0.0, f32::max);
    println!(
        "| {name} | {} | {:.0} m | {:.2} m/s | {}/{} | {:.2} | {:.2} | {:.3} / {:.3} | {:.2} / {:.2} | {} | {:.0} | {:.2} / {:.2} | {:.1} | {} |",
        rows.len(),
        rows.iter().map(|r| r.length).sum::<f32>(),
        rows.iter().map(|r| r.length).sum::<f32>() / rows.iter().map(|r| r.seconds).sum::<f32>(),
        rows.iter().filter(|r| r.reached).count(),
        rows.len(),
        mean(&|m| m.foot_skate_vertex),
        mean(&|m| m.foot_skate_joint),
        mean(&|m| m.final_goal_error.unwrap_or(f32::NAN)),
        max(&|m| m.final_goal_error.unwrap_or(f32::NAN)),
        mean(&|m| m.path_deviation_mean.unwrap_or(f32::NAN)),
        max(&|m| m.path_deviation_max.unwrap_or(f32::NAN)),
        rows.iter().map(|r| r.m.penetrating_frames.unwrap_or(0)).sum::<usize>(),
        mean(&|m| m.jitter),
        mean(&|m| m.naturalness.pelvis_surge.unwrap_or(f32::NAN)),
        max(&|m| m.naturalness.pelvis_surge.unwrap_or(f32::NAN)),
        max(&|m| m.naturalness.fastest_joint),
        rows.iter().map(|r| r.m.naturalness.frames_over_pop_speed).sum::<usize>(),
    );
}

/// A rounded rectangle of goals 1 m apart, lap after lap, until `metres`, starting at the
/// lap's goal `start`.
fn loop_goals(metres: f32, start: usize) -> (Vec<Goal>, usize) {
    let (hw, hd, r) = (4.0f32, 2.5f32, 1.5f32);
    let mut pts = Vec::new();
    // Counter-clockwise seen from +Y, as a dense polyline: four straights, and four quarter
    // circles of radius r, each from angle a0 down to a0 − 90°.
    let corner = |cx: f32, cz: f32, a0: f32, pts: &mut Vec<Vec3>| {
        for i in 0..8 {
            let a = a0 - i as f32 / 8.0 * std::f32::consts::FRAC_PI_2;
            pts.push(Vec3::new(cx + r * a.cos(), 0.0, cz + r * a.sin()));
        }
    };
    let straight = |a: Vec3, b: Vec3, pts: &mut Vec<Vec3>| {
        for i in 0..20 {
            pts.push(a.lerp(b, i as f32 / 20.0));
        }
    };
    use std::f32::consts::{FRAC_PI_2, PI};
    let (x, z) = (hw - r, hd - r);
    straight(Vec3::new(x, 0.0, -hd), Vec3::new(-x, 0.0, -hd), &mut pts);
    corner(-x, -z, -FRAC_PI_2, &mut pts);
    straight(Vec3::new(-hw, 0.0, -z), Vec3::new(-hw, 0.0, z), &mut pts);
    corner(-x, z, PI, &mut pts);
    straight(Vec3::new(-x, 0.0, hd), Vec3::new(x, 0.0, hd), &mut pts);
    corner(x, z, FRAC_PI_2, &mut pts);
    straight(Vec3::new(hw, 0.0, z), Vec3::new(hw, 0.0, -z), &mut pts);
    corner(x, -z, 0.0, &mut pts);
    pts.push(pts[0]);
    let mut lap = choreo::nav::path::sample_goals(&pts, 1.0, None);
    let n = lap.len();
    lap.rotate_left(start % n);
    let lap_len = choreo::nav::path::length(&pts);
    let laps = (metres / lap_len).ceil() as usize;
    let mut goals = Vec::new();
    for _ in 0..laps {
        goals.extend(lap.iter().cloned());
    }
    (goals, lap.len())
}

/// Skate of the first and the last minute of a loop (toe vertex, toe joint).
struct LoopSkate {
    first: (f32, f32),
    last: (f32, f32),
    /// Toe-tip skate over each successive half minute of the loop.
    halves: Vec<f32>,
    /// Per 10 s: toe-tip skate, its part from toes slower than 4 cm a frame, the share of
    /// frames with the toe tip within H of the floor, their mean toe speed (cm/frame).
    profile: Vec<[f32; 4]>,
}

/// `LoopSkate::profile` of a motion walked on a floor at 0.
fn skate_profile(m: &Motion) -> Vec<[f32; 4]> {
    let skel = choreo::body::Skeleton::get();
    let mesh = choreo::body::mesh::BodyMesh::get();
    let toe = choreo::eval::vertex_track(m, mesh, skel, choreo::eval::right_toe_vertex(mesh));
    toe.chunks(300)
        .filter(|c| c.len() == 300)
        .map(|c| {
            let (mut all, mut slow, mut low, mut speed) = (0.0, 0.0, 0.0, 0.0);
            for w in c.windows(2) {
                let h = w[1].y * 100.0;
                if h <= choreo::eval::skate::H_CM {
                    let v = (w[1] - w[0]).with_y(0.0).length() * 100.0;
                    let s = choreo::eval::skate::step_skate(w[0], w[1], 0.0);
                    all += s;
                    if v < 4.0 {
                        slow += s;
                    }
                    low += 1.0;
                    speed += v;
                }
            }
            [all / 299.0, slow / 299.0, low / 299.0, speed / low.max(1.0)]
        })
        .collect()
}

/// Frames in each stretch of `LoopSkate::halves`.
const HALF_MINUTE: usize = 900;

fn long_loop(model: &WalkModel, metres: f32, start: usize) -> LoopSkate {
    let (goals, per_lap) = loop_goals(metres, start);
    let start = goals.last().unwrap().position;
    let t = Instant::now();
    let (m, reached) = walk(model, start, goals[0].tangent, &goals, 0.0, None);
    let took = t.elapsed().as_secs_f64();
    let walked: f32 = m.root.windows(2).map(|w| w[0].with_y(0.0).distance(w[1].with_y(0.0))).sum();
    println!(
        "\n200 m loop starting at {start}: {} goals ({} laps of {per_lap}), reached {reached}; walked {walked:.0} m in {:.0} s of motion, {took:.0} s to generate",
        goals.len(),
        goals.len() / per_lap,
        m.duration()
    );
    // Which frames belong to which goal: replay the switching rule on the motion.
    let radius = engine().walk.switch_radius;
    let mut switch_at = Vec::new();
    let mut g = 0;
    for (i, r) in m.root.iter().enumerate() {
        if g < goals.len() && r.with_y(0.0).distance(goals[g].position) < radius {
            switch_at.push(i);
            g += 1;
        }
    }
    // A goal's miss distance: how close the trajectory comes to it between the switches to the
    // goals before and after it.
    let miss = |gi: usize| -> f32 {
        let a = if gi == 0 { 0 } else { switch_at[gi - 1] };
        let b = switch_at.get(gi + 1).copied().unwrap_or(m.len() - 1);
        m.root[a..=b]
            .iter()
            .map(|r| r.with_y(0.0).distance(goals[gi].position))
            .fold(f32::MAX, f32::min)
    };
    let laps = switch_at.len() / per_lap;
    let mut which = vec![0];
    if laps > 1 {
        which.push(laps - 1);
    }
    for lap in which {
        let d: Vec<f32> =
            (lap * per_lap..((lap + 1) * per_lap).min(switch_at.len())).map(miss).collect();
        println!(
            "  lap {}: goals missed by {:.3} m mean, {:.3} m max",
            lap + 1,
            d.iter().sum::<f32>() / d.len().max(1) as f32,
            d.iter().copied().fold(0.0, f32::max)
        );
        if std::env::var("DEBUG").is_ok() {
            for (i, miss) in d.iter().enumerate().filter(|(_, m)| **m > 0.2) {
                let gi = lap * per_lap + i;
                println!(
                    "    goal {gi} at {:?} (tangent {:?}) missed by {miss:.3} m, frames {}..{}",
                    goals[gi].position,
                    goals[gi].tangent,
                    switch_at[gi.saturating_sub(1)],
                    switch_at.get(gi + 1).copied().unwrap_or(m.len())
                );
                let (a, b) = (
                    switch_at[gi.saturating_sub(1)].saturating_sub(30),
                    switch_at.get(gi + 1).copied().unwrap_or(m.len()),
                );
                let track: Vec<String> = (a..b)
                    .step_by(3)
                    .map(|f| format!("({:.2},{:.2})", m.root[f].x, m.root[f].z))
                    .collect();
                println!("      track: {}", track.join(" "));
                println!(
                    "      last frames: {:?}; motion has {} frames",
                    &m.root[m.len() - 4..],
                    m.len()
                );
            }
        }
    }
    let minute = 1800.min(m.len() / 2);
    let part = |a: usize, b: usize| {
        evaluate(
            &Motion {
                fps: m.fps,
                root: m.root[a..b].to_vec(),
                rotations: m.rotations[a..b].to_vec(),
            },
            0.0,
            None,
            None,
            None,
        )
    };
    let (first, last) = (part(0, minute), part(m.len() - minute, m.len()));
    let pace = |a: usize, b: usize| {
        m.root[a..b].windows(2).map(|w| w[0].with_y(0.0).distance(w[1].with_y(0.0))).sum::<f32>()
            / ((b - a - 1) as f32 / m.fps)
    };
    if std::env::var("DEBUG").is_ok() {
        let per: Vec<String> =
            (0..m.len() / 150).map(|i| format!("{:.2}", pace(i * 150, (i + 1) * 150))).collect();
        println!("    pace per 5 s: {}", per.join(" "));
    }
    println!(
        "  pace, first minute: {:.2} m/s; last minute: {:.2} m/s",
        pace(0, minute),
        pace(m.len() - minute, m.len())
    );
    println!(
        "  foot skate, first minute: {:.2} cm/frame (toe vertex), {:.2} (toe joint); last minute: {:.2}, {:.2}",
        first.foot_skate_vertex,
        first.foot_skate_joint,
        last.foot_skate_vertex,
        last.foot_skate_joint
    );
    println!(
        "  speed: {:.2} ms per frame, real-time ×{:.1}",
        took * 1e3 / m.len() as f64,
        m.duration() as f64 / took
    );
    let halves: Vec<f32> = (0..m.len() / HALF_MINUTE)
        .map(|i| part(i * HALF_MINUTE, (i + 1) * HALF_MINUTE).foot_skate_vertex)
        .collect();
    println!(
        "  toe-tip skate per half minute: {}",
        halves.iter().map(|h| format!("{h:.2}")).collect::<Vec<_>>().join(" ")
    );
    LoopSkate {
        first: (first.foot_skate_vertex, first.foot_skate_joint),
        last: (last.foot_skate_vertex, last.foot_skate_joint),
        halves,
        profile: skate_profile(&m),
    }
}

fn main() {
    let mut args = std::env::args().skip(1);
    let mut dir = None;
    let (mut paths, mut seed, mut loop_m, mut loops) = (8usize, 2026u64, 200.0f32, 1usize);
    while let Some(a) = args.next() {
        match a.as_str() {
            "--paths" => paths = args.next().unwrap().parse().unwrap(),
            "--seed" => seed = args.next().unwrap().parse().unwrap(),
            "--loop-m" => loop_m = args.next().unwrap().parse().unwrap(),
            "--loops" => loops = args.next().unwrap().parse().unwrap(),
            "--engine" => {
                let path = args.next().unwrap();
                let _ = ENGINE.set(
                    EngineParams::load(std::path::Path::new(&path))
                        .unwrap_or_else(|e| panic!("{e}")),
                );
            }
            _ => dir = Some(a),
        }
    }
    let model = match dir {
        Some(d) => WalkModel::load(std::path::Path::new(&d)).expect("a WalkNet checkpoint"),
        None => WalkModel::shipped().expect("the shipped WalkNet"),
    };
    println!("engine: {}", engine().to_ron().replace('\n', " "));
    let mut rng = Rng(seed);
    let house = choreo::scene::embedded::small_house(None).unwrap();
    let tmp = std::env::temp_dir().join(format!("choreo-walk-metrics-{}", std::process::id()));
    std::fs::create_dir_all(&tmp).unwrap();
    let hall = choreo::scene::load::load_path(&room::large_room(&tmp, seed), None).unwrap();
    let a = scene_walks(&model, "house", &house, paths, &mut rng);
    let b = scene_walks(&model, "hall", &hall, paths, &mut rng);
    println!(
        "\n| scene | paths | length | speed | reached | skate vertex cm/f | skate joint cm/f | final error m mean / max | deviation m mean / max | frames in furniture | jitter m/s³ | pelvis surge mean / max | fastest joint m/s | frames over 7 m/s |"
    );
    println!("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|");
    summary("small house", &a);
    summary("generated hall", &b);
    if loop_m > 0.0 {
        // A closed loop is chaotic: a rounding difference early on gives another last
        // minute. `--loops N` walks N loops, each starting at another goal of the lap.
        let per_lap = loop_goals(loop_m, 0).1;
        // `LOOP=I`: only the I-th of the `--loops` loops.
        let only: Option<usize> = std::env::var("LOOP").ok().and_then(|v| v.parse().ok());
        let runs: Vec<LoopSkate> = (0..loops)
            .filter(|i| only.is_none_or(|o| o == *i))
            .map(|i| long_loop(&model, loop_m, i * per_lap / loops))
            .collect();
        if runs.len() > 1 {
            let n = runs.len() as f32;
            let mean = |f: &dyn Fn(&LoopSkate) -> f32| runs.iter().map(f).sum::<f32>() / n;
            let worse = runs.iter().filter(|r| r.last.0 > r.first.0).count();
            println!(
                "\n{loops} loops: foot skate, first minute {:.2} / {:.2} cm/frame (toe vertex / joint), last minute {:.2} / {:.2}; last minute worse (toe vertex) in {worse} of {loops}",
                mean(&|r| r.first.0),
                mean(&|r| r.first.1),
                mean(&|r| r.last.0),
                mean(&|r| r.last.1)
            );
            // Last minute minus first, loop by loop: its mean and the standard error of the mean.
            let paired = |f: &dyn Fn(&LoopSkate) -> f32| {
                let d: Vec<f32> = runs.iter().map(f).collect();
                let m = d.iter().sum::<f32>() / n;
                let var = d.iter().map(|x| (x - m).powi(2)).sum::<f32>() / (n - 1.0);
                (m, (var / n).sqrt())
            };
            let (v, j) = (paired(&|r| r.last.0 - r.first.0), paired(&|r| r.last.1 - r.first.1));
            println!(
                "  last minute minus first: {:+.2} ± {:.2} cm/frame (toe vertex), {:+.2} ± {:.2} (toe joint) (mean ± standard error over the loops)",
                v.0, v.1, j.0, j.1
            );
            // Drift as a trend: the toe-tip skate of each half minute, averaged over the loops,
            // and each loop's least-squares slope through its half minutes.
            let k = runs.iter().map(|r| r.halves.len()).min().unwrap_or(0);
            let per_half: Vec<String> = (0..k)
                .map(|i| format!("{:.2}", runs.iter().map(|r| r.halves[i]).sum::<f32>() / n))
                .collect();
            println!(
                "  toe-tip skate per half minute, mean over the loops: {}",
                per_half.join(" ")
            );
            if std::env::var("PROFILE").is_ok() {
                let k = runs.iter().map(|r| r.profile.len()).min().unwrap_or(0);
                for (q, name) in [
                    "toe-tip skate",
                    "  of it, toes slower than 4 cm/frame",
                    "share of frames within H",
                    "their toe speed cm/frame",
                ]
                .iter()
                .enumerate()
                {
                    let row: Vec<String> = (0..k)
                        .map(|i| {
                            format!("{:.2}", runs.iter().map(|r| r.profile[i][q]).sum::<f32>() / n)
                        })
                        .collect();
                    println!("  per 10 s, {name}: {}", row.join(" "));
                }
            }
            if k > 1 {
                let minutes: Vec<f32> = (0..k).map(|i| 0.5 * i as f32).collect();
                let mean_t = minutes.iter().sum::<f32>() / k as f32;
                let slope = |h: &[f32]| {
                    let mean_h = h[..k].iter().sum::<f32>() / k as f32;
                    minutes.iter().zip(h).map(|(t, y)| (t - mean_t) * (y - mean_h)).sum::<f32>()
                        / minutes.iter().map(|t| (t - mean_t).powi(2)).sum::<f32>()
                };
                let (m, se) = paired(&|r| slope(&r.halves));
                println!(
                    "  trend: {m:+.3} ± {se:.3} cm/frame per minute (toe vertex; mean ± standard error of the loops' slopes)"
                );
            }
        }
    }
    let _ = std::fs::remove_dir_all(&tmp);
}
