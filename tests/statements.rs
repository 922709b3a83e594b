//! Every statement of the language, compiled against the embedded small house, lands in the
//! plan with the keypoints its heuristic promises.

use crate::common;
use choreo::plan::Step;
use common::*;
use glam::Vec3;

fn kp(act: &choreo::plan::Act, joint: &str) -> Vec3 {
    v(*act.keypoints.get(joint).unwrap_or_else(|| panic!("no `{joint}` keypoint in {act:?}")))
}

#[test]
fn start_at_a_point_with_a_facing_uses_the_scene_files_own_axes() {
    // The house is Z-up: file (x, y) is world (x, -y); file +y is world -z.
    let (plan, _) = compile_plan("start at (1.0, 2.5) facing (0, 1)\nwait 1s");
    assert_eq!(plan.start.position, [1.0, 0.0, -2.5]);
    assert_eq!(plan.start.facing, [0.0, 0.0, -1.0]);
}

#[test]
fn start_at_a_point_just_off_a_wall_moves_a_few_centimetres_to_give_the_hands_room() {
    let scene = choreo::scene::embedded::small_house(None).unwrap();
    let grid = choreo::nav::Grid::build(&scene, choreo::nav::NavConfig::default());
    let need = grid.config.standing_clearance;
    // A walkable point where the shoulders fit but the hands would not, with room nearby.
    let tight = grid
        .free_cells()
        .map(|c| grid.center(c))
        .find(|p| {
            grid.clearance_at(*p) < need && choreo::nav::search::standing_spot(&grid, *p) != *p
        })
        .expect("a tight spot");
    // The house is Z-up: world (x, z) is file (x, -z).
    let (plan, _) = compile_plan(&format!("start at ({}, {})\nwait 1s", tight.x, -tight.z));
    let start = v(plan.start.position);
    let moved = start.distance(tight);
    assert!(
        moved > 0.0 && moved <= choreo::nav::search::STANDING_NUDGE + 1e-3,
        "moved {moved:.3} m"
    );
    assert!(grid.clearance_at(start) >= need, "{:.3} m of room", grid.clearance_at(start));
}

#[test]
fn start_at_an_object_starts_on_free_floor_next_to_it() {
    let (plan, scene) = compile_plan("start at door\nwait 1s");
    let p = v(plan.start.position);
    let door = (0..scene.objects.len()).filter(|&i| scene.objects[i].category.ends_with("door"));
    let nearest = door.map(|i| scene.distance_to_object(i, p)).fold(f32::INFINITY, f32::min);
    assert!(nearest < 1.5, "start {p} is {nearest} m from the nearest door");
}

#[test]
fn walk_to_a_category_goes_to_the_nearest_reachable_instance_through_synonyms() {
    let (plan, scene) = compile_plan("walk_to shelf");
    let w = &walks(&plan)[0];
    assert_eq!(
        w.target.as_deref(),
        Some("ShoeRack_01_001"),
        "shelf <= rack by the stdlib's aliases"
    );
    let o = scene.object("ShoeRack_01_001").unwrap();
    assert!(scene.distance_to_object(o, v(w.to)) <= 0.6 + 0.05);
    assert_eq!(w.path.first(), Some(&plan.start.position));
    assert_eq!(w.goals.last().unwrap().position, w.to);
}

#[test]
fn walk_to_an_instance_name_passes_its_via_points() {
    let (plan, _) = compile_plan("walk_to ShoeRack_01_001 via (3, -2), (4.5, -3.5)");
    let w = &walks(&plan)[0];
    assert_eq!(w.target.as_deref(), Some("ShoeRack_01_001"));
    for via in [Vec3::new(3.0, 0.0, 2.0), Vec3::new(4.5, 0.0, 3.5)] {
        assert!(
            w.path.iter().any(|p| v(*p).distance(via) < 0.06),
            "path {:?} misses {via}",
            w.path
        );
    }
}

#[test]
fn walk_to_a_floor_point_ends_there() {
    let (plan, _) = compile_plan("walk_to (2.0, -3.5)");
    assert_eq!(walks(&plan)[0].to, [2.0, 0.0, 3.5]);
}

#[test]
fn goals_are_spaced_along_the_path_with_unit_tangents() {
    let (plan, _) = compile_plan("walk_to bed");
    let w = &walks(&plan)[0];
    assert!(w.length > 5.0);
    let mut prev = v(w.from);
    for g in &w.goals {
        let d = v(g.position).distance(prev);
        assert!(d <= 1.0 + 1e-3, "goals {d} m apart");
        assert!((v(g.tangent).length() - 1.0).abs() < 2e-3 && g.tangent[1] == 0.0);
        prev = v(g.position);
    }
}

#[test]
fn grab_at_a_height_puts_the_right_hand_there_on_the_object_walked_to() {
    let (plan, scene) = compile_plan("walk_to wardrobe\ngrab at 1.4m");
    let a = acts(&plan)[0];
    assert_eq!(a.action, "grab");
    assert_eq!(a.object.as_deref(), Some("Wardrobe_01_001"));
    let hand = kp(a, "right_hand");
    assert!((hand.y - 1.40).abs() < 1e-3, "hand at {}", hand.y);
    let w = scene.object("Wardrobe_01_001").unwrap();
    assert!(scene.distance_to_object(w, hand) < 0.06, "hand {hand} is not on the wardrobe's face");
    for foot in ["left_foot", "right_foot"] {
        let f = kp(a, foot);
        assert_eq!(f.y, 0.0);
        assert!(scene.distance_to_object(w, f) > 0.2, "{foot} must stand in front of the wardrobe");
    }
    assert!(!a.keypoints.contains_key("left_hand"));
    assert_eq!(a.hold, 1.0);
}

#[test]
fn grab_with_an_explicit_object_unit_and_hand() {
    let (plan, _) = compile_plan("grab shelf at 140cm with left hand");
    let a = acts(&plan)[0];
    assert_eq!(a.object.as_deref(), Some("ShoeRack_01_001"));
    assert!((kp(a, "left_hand").y - 1.40).abs() < 1e-3);
    assert!(!a.keypoints.contains_key("right_hand"));
    // It walked there first.
    assert!(matches!(plan.steps[0], Step::Walk(_)));
}

#[test]
fn grab_with_both_hands_places_them_apart_at_the_height() {
    let (plan, _) = compile_plan("walk_to fridge\ngrab at 1200mm with both hand");
    let a = acts(&plan)[0];
    let (l, r) = (kp(a, "left_hand"), kp(a, "right_hand"));
    assert!((l.y - 1.2).abs() < 1e-3 && (r.y - 1.2).abs() < 1e-3);
    assert!((l.distance(r) - 0.3).abs() < 0.01);
}

#[test]
fn sit_on_couch_puts_the_pelvis_over_the_seat_and_the_feet_on_the_floor_in_front() {
    let (plan, scene) = compile_plan("sit on couch");
    let a = acts(&plan)[0];
    assert_eq!(a.object.as_deref(), Some("SofaC_01_001"));
    let sofa = scene.object("SofaC_01_001").unwrap();
    let pelvis = kp(a, "pelvis");
    assert!((0.4..=0.65).contains(&pelvis.y), "pelvis {} m above the floor", pelvis.y);
    assert_eq!(scene.distance_to_object(sofa, pelvis), 0.0, "pelvis over the sofa");
    let facing = v(a.facing);
    for foot in ["left_foot", "right_foot"] {
        let f = kp(a, foot);
        assert_eq!(f.y, 0.0, "{foot} on the floor");
        assert!((f - pelvis).dot(facing) > 0.25, "{foot} in front of the pelvis");
        assert!(f.with_y(0.0).distance(pelvis.with_y(0.0)) < 0.8);
    }
    assert_eq!(a.hold, 2.0, "default hold");
}

#[test]
fn sit_faces_away_from_the_backrest() {
    // ChairA_01_005 stands at the reading desk with its back toward +x (file): its backrest
    // is the geometry above the seat, and the sitter faces away from it.
    let (plan, scene) = compile_plan("sit on ChairA_01_005");
    let a = acts(&plan)[0];
    let chair = scene.object("ChairA_01_005").unwrap();
    let pelvis = kp(a, "pelvis");
    let o = &scene.objects[chair];
    // Backrest: the chair's geometry well above the seat.
    let mut back = Vec3::ZERO;
    let mut n = 0.0;
    for t in &o.triangles {
        let c = t.centroid();
        if c.y > 0.75 {
            back += c.with_y(0.0);
            n += 1.0;
        }
    }
    let back = back / n;
    assert!(
        (back - pelvis.with_y(0.0)).dot(v(a.facing)) < 0.0,
        "facing {:?} points at the backrest",
        a.facing
    );
}

#[test]
fn sit_for_a_duration_holds_that_long() {
    let (plan, _) = compile_plan("sit on couch for 3s");
    assert_eq!(acts(&plan)[0].hold, 3.0);
    let (plan, _) = compile_plan("sit on couch for 1500ms");
    assert_eq!(acts(&plan)[0].hold, 1.5);
}

#[test]
fn lean_on_table_puts_both_hands_on_its_top_edge() {
    let (plan, scene) = compile_plan("lean on table");
    let a = acts(&plan)[0];
    let o = scene.object(a.object.as_deref().unwrap()).unwrap();
    let top = choreo::scene::surfaces::top_surface(&scene, o).unwrap();
    for hand in ["left_hand", "right_hand"] {
        let h = kp(a, hand);
        assert!((h.y - top.height).abs() < 1e-3, "{hand} at {} vs surface {}", h.y, top.height);
    }
    assert!((0.5..=1.3).contains(&top.height), "the nearest table that can be leaned on");
    assert!(kp(a, "left_foot").y == 0.0 && kp(a, "right_foot").y == 0.0);
}

#[test]
fn stand_up_after_sitting_puts_the_pelvis_at_standing_height() {
    let (plan, _) = compile_plan("sit on couch\nstand up");
    let a = acts(&plan)[1];
    assert_eq!(a.action, "stand up");
    assert!((kp(a, "pelvis").y - 0.889).abs() < 1e-3);
    assert_eq!(v(a.stand), v(acts(&plan)[0].stand), "stands up where it sat");
}

#[test]
fn wait_is_a_step_of_its_own() {
    let (plan, _) = compile_plan("wait 1.5s\nwait 250ms");
    assert_eq!(
        plan.steps,
        vec![
            Step::Wait(choreo::plan::Wait { line: 1, duration: 1.5 }),
            Step::Wait(choreo::plan::Wait { line: 2, duration: 0.25 }),
        ]
    );
}

#[test]
fn pose_places_raw_keypoints_in_the_standing_frame() {
    let script = "pose at window { left_foot: here + (-0.12, 0, 0), right_foot: here + (0.12, 0, 0), right_hand: here + (0.3, 1.9, 0.25) } facing window";
    let (plan, _) = compile_plan(script);
    let a = acts(&plan)[0];
    assert_eq!(a.action, "pose");
    assert!(a.object.as_deref().unwrap().starts_with("RoomWindow"));
    let here = v(a.stand);
    let f = v(a.facing);
    let right = f.cross(Vec3::Y);
    assert!(
        (kp(a, "right_hand").y - 1.9).abs() < 1e-3,
        "1.9 m above the floor whatever the up axis"
    );
    assert!(
        (kp(a, "right_hand") - (here + right * 0.3 + Vec3::Y * 1.9 + f * 0.25)).length() < 2e-3
    );
    assert!((kp(a, "left_foot") - (here - right * 0.12)).length() < 2e-3);
}

#[test]
fn pose_blocks_can_span_lines_and_use_object_queries() {
    let script = "walk_to sofa\npose at sofa {\n  pelvis: sofa.seat + up * 0.1m\n  left_foot: on_floor(sofa.seat_front) + left * 0.1m\n  right_foot: on_floor(sofa.seat_front) + right * 0.1m\n} for 4s";
    let (plan, _) = compile_plan(script);
    let a = acts(&plan)[0];
    assert_eq!(a.keypoints.len(), 3);
    assert_eq!(a.hold, 4.0);
}

#[test]
fn seed_is_recorded_in_the_plan() {
    let (plan, _) = compile_plan("seed 42\nwait 1s");
    assert_eq!(plan.seed, 42);
}

#[test]
fn semicolons_and_comments_separate_statements() {
    let (plan, _) = compile_plan(
        "walk_to shelf; grab at 1.4m # take the box\n# a comment line\nsit on couch for 3s",
    );
    assert_eq!(acts(&plan).len(), 2);
    assert_eq!(acts(&plan)[1].line, 3);
}

#[test]
fn the_plan_round_trips_through_ron() {
    let (plan, _) =
        compile_plan("walk_to shelf\ngrab at 1.4m\nsit on couch for 3s\nstand up\nwait 1s");
    let text = plan.to_ron();
    assert_eq!(PlanT::from_ron(&text).unwrap(), plan);
    assert!(text.contains("Act(") && text.contains("keypoints"));
}

#[test]
fn compiling_twice_gives_the_same_plan_text() {
    let s = "walk_to shelf\ngrab at 1.4m\nsit on couch";
    assert_eq!(compile_plan(s).0.to_ron(), compile_plan(s).0.to_ron());
}
