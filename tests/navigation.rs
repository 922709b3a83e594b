//! Paths stay in free space: every point along a planned path keeps the body's radius from
//! the geometry that blocks walking, measured against the triangles themselves, not the grid.

use crate::common;
use crate::room;
use choreo::nav::{self, Destination, Grid, NavConfig};
use choreo::scene::surfaces::{SLAB_HIGH, SLAB_LOW};
use choreo::scene::{Scene, geometry};
use glam::{Vec2, Vec3};
use room::kenney_room;
use std::time::Instant;

/// Exact horizontal distance from `p` to blocking geometry: every triangle clipped to the
/// walking slab, projected on the floor.
fn clearance(scene: &Scene, p: Vec3) -> f32 {
    let q = Vec2::new(p.x, p.z);
    let (lo, hi) = (scene.floor_height + SLAB_LOW, scene.floor_height + SLAB_HIGH);
    let mut best = f32::INFINITY;
    for o in scene.objects.iter().filter(|o| !o.passable) {
        if o.aabb.distance_xz(q) > best {
            continue;
        }
        for t in &o.triangles {
            let poly = t.clip_to_slab(lo, hi);
            for k in 1..poly.len().saturating_sub(1) {
                let tri = [poly[0], poly[k], poly[k + 1]].map(|v| Vec2::new(v.x, v.z));
                best = best.min(geometry::closest_point_in_triangle_2d(q, tri).distance(q));
            }
            // Edge-on walls project to segments.
            for k in 0..poly.len() {
                let (a, b) = (poly[k], poly[(k + 1) % poly.len()]);
                let c = geometry::closest_point_on_segment_2d(
                    q,
                    Vec2::new(a.x, a.z),
                    Vec2::new(b.x, b.z),
                );
                best = best.min(c.distance(q));
            }
        }
    }
    best
}

fn nearest_object(scene: &Scene, p: Vec3) -> String {
    let mut best = (f32::INFINITY, String::new());
    for o in scene.objects.iter().filter(|o| !o.passable) {
        let single = Scene { objects: vec![o.clone()], ..scene.clone() };
        let c = clearance(&single, p);
        if c < best.0 {
            best = (c, o.instance.clone());
        }
    }
    format!("{} at {:.3} m", best.1, best.0)
}

fn assert_path_is_free(scene: &Scene, grid: &Grid, points: &[Vec3]) {
    let r = grid.config.body_radius;
    for w in points.windows(2) {
        let n = (w[0].distance(w[1]) / 0.05).ceil().max(1.0) as usize;
        for k in 0..=n {
            let p = w[0].lerp(w[1], k as f32 / n as f32);
            let c = clearance(scene, p);
            assert!(
                c >= r - 1e-3,
                "path point {p} is {c:.3} m from geometry (body radius {r}): {}",
                nearest_object(scene, p)
            );
        }
    }
}

/// The given point if it is walkable, else the centre of the nearest walkable cell.
fn free_near(grid: &Grid, p: Vec3) -> Vec3 {
    if grid.is_free(grid.cell_of(p)) {
        p
    } else {
        grid.center(nav::search::nearest_free(grid, p, 1.0).expect("walkable floor nearby"))
    }
}

fn walk(scene: &Scene, grid: &Grid, from: Vec3, to: Vec3) -> nav::Walk {
    nav::plan_walk(grid, scene, from, &[], &Destination::Point(to), |_, _| None)
        .unwrap_or_else(|e| panic!("no path {from} -> {to}: {e:?}"))
}

#[test]
fn paths_across_the_small_house_keep_the_body_radius_from_everything() {
    let scene = choreo::scene::embedded::small_house(None).unwrap();
    let grid = Grid::build(&scene, NavConfig::default());
    // Living room, kitchen, bedroom, study corner, gym, entrance: file (x, y).
    let places = [
        (3.0, -0.5),
        (7.8, -1.0),
        (-6.2, 0.2),
        (-8.0, -3.0),
        (3.3, 1.0),
        (5.8, -4.6),
        (-1.5, 2.0),
        (0.3, 4.7),
    ];
    let places: Vec<Vec3> =
        places.iter().map(|p| free_near(&grid, scene.floor_point(p.0, p.1))).collect();
    for (i, a) in places.iter().enumerate() {
        for b in &places[i + 1..] {
            let w = walk(&scene, &grid, *a, *b);
            assert_path_is_free(&scene, &grid, &w.route.points);
            // At its target, or a few centimetres off it where that gives the hands room.
            let off = w.end.distance(*b);
            assert!(
                off == 0.0
                    || (off <= nav::search::STANDING_NUDGE + 1e-4
                        && grid.clearance_at(w.end) >= grid.config.standing_clearance),
                "the walk to {b} ends at {}",
                w.end
            );
        }
    }
}

#[test]
fn a_walk_to_a_point_beside_a_wall_ends_a_few_centimetres_off_it_where_the_hands_clear() {
    let scene = choreo::scene::embedded::small_house(None).unwrap();
    let grid = Grid::build(&scene, NavConfig::default());
    let from = free_near(&grid, scene.floor_point(3.0, -0.5));
    let need = grid.config.standing_clearance;
    // Walkable points where the shoulders fit but the hands would not: every 40th such cell.
    let tight: Vec<Vec3> = grid
        .free_cells()
        .filter(|c| grid.clearance_of(*c) < need)
        .map(|c| grid.center(c))
        .step_by(40)
        .collect();
    assert!(tight.len() > 10, "the house has tight spots ({})", tight.len());
    let mut moved = 0;
    for to in tight {
        let Ok(w) = nav::plan_walk(&grid, &scene, from, &[], &Destination::Point(to), |_, _| None)
        else {
            continue;
        };
        let off = w.end.distance(to);
        assert!(off <= nav::search::STANDING_NUDGE + 1e-4, "{to}: the end moved {off:.3} m");
        if off > 0.0 {
            moved += 1;
            assert!(
                clearance(&scene, w.end) >= need - 1e-3,
                "{to}: moved to {} with {:.3} m of room",
                w.end,
                clearance(&scene, w.end)
            );
        }
        assert_path_is_free(&scene, &grid, &w.route.points);
    }
    assert!(moved > 5, "tight ends with room nearby move ({moved})");
}

#[test]
fn walking_to_an_object_ends_within_reach_of_it_on_free_floor() {
    let scene = choreo::scene::embedded::small_house(None).unwrap();
    let grid = Grid::build(&scene, NavConfig::default());
    let from = scene.floor_point(3.0, -0.5);
    for name in [
        "SofaC_01_001",
        "Refrigerator_01_001",
        "Bed_01_001",
        "Wardrobe_01_001",
        "KitchenTable_01_001",
    ] {
        let o = scene.object(name).unwrap();
        let w = nav::plan_walk(
            &grid,
            &scene,
            from,
            &[],
            &Destination::NearObjects { objects: vec![o], reach: 0.6 },
            |_, _| None,
        )
        .unwrap();
        assert_eq!(w.reached, Some(o));
        assert!(
            scene.distance_to_object(o, w.end) <= 0.6 + 1e-3,
            "{name}: ends {} m away",
            scene.distance_to_object(o, w.end)
        );
        assert_path_is_free(&scene, &grid, &w.route.points);
    }
}

#[test]
fn planning_a_path_across_the_house_is_fast() {
    let scene = choreo::scene::embedded::small_house(None).unwrap();
    let grid = Grid::build(&scene, NavConfig::default());
    let (a, b) = (scene.floor_point(-8.0, -3.0), scene.floor_point(8.0, -1.0));
    let _ = walk(&scene, &grid, a, b);
    let t = Instant::now();
    let runs = 10;
    for _ in 0..runs {
        std::hint::black_box(walk(&scene, &grid, a, b));
    }
    let per = t.elapsed().as_secs_f64() / runs as f64;
    // The budget is 100 ms; the bound here is loose so a loaded CI machine does not flake.
    eprintln!("path across the house: {:.1} ms (mean of {runs})", per * 1e3);
    assert!(per < 0.25, "{:.1} ms per path across the house", per * 1e3);
}

/// A 8 × 6 m room of Kenney furniture (CC0 fixtures, kit units scaled by 2 in the sidecar),
/// walls around it, one table in the middle with chairs, a sofa, a bookcase and a fridge.
#[test]
fn paths_in_a_room_built_from_kenney_furniture_stay_free() {
    let dir = tempdir();
    let path = kenney_room(&dir);
    let scene = choreo::scene::load::load_path(&path, None).unwrap();
    assert!((scene.bounds.size().x - 8.2).abs() < 0.01, "the sidecar's scale of 2 applies");
    let grid = Grid::build(&scene, NavConfig::default());
    // From the dining side, through the doorway, to the lounge side and back to the fridge.
    let places = [(-3.0, 1.5), (-2.5, -1.2), (2.0, -1.5), (3.0, 1.2), (0.0, 2.2)];
    let places: Vec<Vec3> =
        places.iter().map(|p| free_near(&grid, scene.floor_point(p.0, p.1))).collect();
    for (i, a) in places.iter().enumerate() {
        for b in &places[i + 1..] {
            let w = walk(&scene, &grid, *a, *b);
            assert_path_is_free(&scene, &grid, &w.route.points);
        }
    }
}

#[test]
fn a_script_runs_on_the_kenney_room_with_its_furniture_names() {
    let dir = tempdir();
    let room = kenney_room(&dir);
    let script = dir.join("room.choreo");
    std::fs::write(&script, "scene \"kenney_room.obj\"\nstart at (-3, 1.5)\nwalk_to bookcase\ngrab at 1.2m\nsit on sofa\nstand up\nlean on table\n").unwrap();
    let out = common::compile_at(&script);
    let msgs: Vec<String> = out.diagnostics.iter().map(|d| d.render(&out.sources, false)).collect();
    let plan = out.plan.unwrap_or_else(|| panic!("{}", msgs.join("\n")));
    let acts = common::acts(&plan);
    let objects: Vec<Option<&str>> = acts.iter().map(|a| a.object.as_deref()).collect();
    assert_eq!(objects, [Some("BookcaseClosed_01"), Some("LoungeSofa_01"), None, Some("Table_01")]);
    assert!(room.exists());
}

fn tempdir() -> std::path::PathBuf {
    let d = std::env::temp_dir().join(format!(
        "choreo-test-{}-{:?}",
        std::process::id(),
        std::thread::current().id()
    ));
    std::fs::create_dir_all(&d).unwrap();
    d
}
