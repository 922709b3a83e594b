//! Each static check, triggered by a script: its code, the text its span points at, and a
//! help line. Nothing is planned when there is an error.

use crate::common;
use common::*;

fn check(script: &str, code: &str, span_text: &str) -> choreo::lang::Diagnostic {
    let (d, text) = single_error(script);
    assert_eq!(d.code, code, "{script}: {}", d.message);
    assert_eq!(text, span_text, "{script}: span");
    assert!(d.help.as_deref().is_some_and(|h| !h.is_empty()), "{script}: a help line");
    d
}

#[test]
fn syntax_error_points_at_the_offending_token() {
    let d = check("walk_to shelf\nwalk_to (1, ]", "E0001", "]");
    assert!(d.message.contains("syntax error"));
    check("grab at 1.4m with left hand; sit on couch {", "E0001", "{");
}

#[test]
fn unknown_object_suggests_a_name_and_lists_the_categories() {
    let d = check("walk_to shlef", "E0002", "shlef");
    let help = d.help.unwrap();
    assert!(help.contains("did you mean `shelf`"), "{help}");
    assert!(
        help.contains("sofa") && help.contains("wardrobe"),
        "lists the scene's categories: {help}"
    );
    check("sit on sofaa", "E0002", "sofaa");
    check("walk_to shelf\ngrab unicorn at 1m", "E0002", "unicorn");
}

#[test]
fn ambiguous_instance_name_lists_the_candidates() {
    let d = check("walk_to ChairA", "E0003", "ChairA");
    assert!(d.help.unwrap().contains("ChairA_01_001"));
}

#[test]
fn unknown_joint_suggests_the_nearest_smpl_name() {
    let d = check(
        "pose at (3, -0.5) { left_fot: here, right_foot: here + (0.2, 0, 0), pelvis: here + (0.1, 0.9, 0) }",
        "E0004",
        "left_fot",
    );
    assert!(d.help.unwrap().contains("did you mean `left_foot`"));
}

#[test]
fn unknown_joint_in_a_user_action_is_caught_at_its_definition() {
    check(
        "action wave at <t: object> {\n  right_palm: t.center\n}\nwait 1s",
        "E0004",
        "right_palm",
    );
}

#[test]
fn bad_units_say_what_was_expected() {
    let d = check("walk_to shelf\ngrab at 3s", "E0005", "3s");
    assert!(
        d.message.contains("expected a length") && d.message.contains("duration"),
        "{}",
        d.message
    );
    check("wait 2m", "E0005", "2m");
    check("sit on couch for 3m", "E0005", "3m");
    check("walk_to shelf\ngrab at 1.4", "E0005", "1.4");
    check("walk_to shelf\ngrab at 3ft", "E0005", "3ft");
}

/// A walkable spot of the house that no path from the default start reaches.
fn closed_off_point() -> (f32, f32) {
    use choreo::nav::{Grid, NavConfig, search};
    let scene = choreo::scene::embedded::small_house(None).unwrap();
    let grid = Grid::build(&scene, NavConfig::default());
    let start = search::nearest_free(&grid, scene.floor_point(3.0, -0.5), 1.0).unwrap();
    let reachable: std::collections::HashSet<_> =
        pathfinding::directed::bfs::bfs_reach(start, |c| {
            let c = *c;
            [(1, 0), (-1, 0), (0, 1), (0, -1)]
                .into_iter()
                .map(move |(a, b)| (c.0 + a, c.1 + b))
                .filter(|n| grid.is_free(*n))
                .collect::<Vec<_>>()
        })
        .collect();
    let cell = grid
        .free_cells()
        .find(|c| !reachable.contains(c))
        .expect("the house has a closed-off walkable spot");
    let p = scene.to_file(grid.center(cell));
    ((p.x * 100.0).round() / 100.0, (p.y * 100.0).round() / 100.0)
}

#[test]
fn unreachable_target_says_from_where_to_where() {
    let (x, y) = closed_off_point();
    let point = format!("({x}, {y})");
    let d = check(&format!("walk_to {point}"), "E0006", &point);
    assert!(d.message.contains("no obstacle-free path from (3.00, -0.50)"), "{}", d.message);
    assert!(d.message.contains(&format!("to ({x:.2}, {y:.2})")), "{}", d.message);
}

#[test]
fn a_point_off_the_floor_is_not_walkable() {
    let d = check("walk_to (-6, 5)", "E0006", "(-6, 5)");
    assert!(d.message.contains("not walkable"), "{}", d.message);
}

#[test]
fn a_target_inside_furniture_names_what_is_there() {
    let d = check("walk_to (0.5, -2.8)", "E0006", "(0.5, -2.8)");
    assert!(d.message.contains("SofaC_01_001"), "{}", d.message);
}

#[test]
fn height_out_of_reach_points_at_the_statement_and_the_height() {
    let d = check("walk_to wardrobe\ngrab at 2.6m", "E0007", "grab at 2.6m");
    assert!(d.message.contains("2.60 m"), "{}", d.message);
    assert!(d.secondary.iter().any(|l| l.message == "asked here"));
}

#[test]
fn poses_no_human_can_take_are_refused() {
    let d = check(
        "pose at (3, -0.5) { left_foot: here + (-1, 0, 0), right_foot: here + (1, 0, 0), pelvis: here + (0, 0.9, 0) }",
        "E0008",
        "right_foot: here + (1, 0, 0)",
    );
    assert!(d.message.contains("2.00 m apart"), "{}", d.message);
    let d = check(
        "pose at (3, -0.5) { left_foot: here + (-0.1, 0, 0), right_foot: here + (0.1, 0, 0), right_hand: here + (0, 2.0, 1.5) }",
        "E0008",
        "right_hand: here + (0, 2.0, 1.5)",
    );
    assert!(d.message.contains("from the nearest foot"), "{}", d.message);
}

#[test]
fn sitting_on_an_object_with_no_seat_is_reported() {
    let d = check("sit on wardrobe", "E0009", "sit on wardrobe");
    assert!(
        d.message.contains("Wardrobe_01_001") && d.message.contains("sitting height"),
        "{}",
        d.message
    );
}

#[test]
fn unknown_action_lists_how_known_ones_are_written() {
    let d = check("jump over couch", "E0010", "jump over couch");
    assert!(d.help.unwrap().contains("statements:"));
    let d = check("sit couch", "E0010", "sit couch");
    assert!(d.help.unwrap().contains("sit on <seat: object>"));
}

#[test]
fn an_action_without_an_object_before_any_walk_asks_for_one() {
    check("grab at 1.4m", "E0013", "grab at 1.4m");
}

#[test]
fn a_failed_requirement_of_a_library_action_points_at_the_call_and_the_library_line() {
    let out = compile("lean on CoffeeTable_01_001");
    let d = &errors(&out)[0];
    assert_eq!(d.code, "E0016");
    assert_eq!(out.sources.slice(d.primary.as_ref().unwrap().span), "lean on CoffeeTable_01_001");
    let lib = &d.secondary[0];
    assert_eq!(out.sources.get(lib.span.source).name, "stdlib/actions.choreo");
}

#[test]
fn several_errors_are_all_reported_in_one_run() {
    let out = compile("walk_to shlef\ngrab at 3s\nsit on wardrobe\njump");
    let codes: Vec<&str> = errors(&out).iter().map(|d| d.code).collect();
    assert_eq!(codes, ["E0002", "E0005", "E0009", "E0010"]);
}

#[test]
fn reading_a_z_up_scene_as_y_up_warns() {
    let script = format!(
        "scene \"{}/assets/scenes/small_house/small_house.obj\" up y\nwait 1s",
        env!("CARGO_MANIFEST_DIR")
    );
    let out = compile(&script);
    let w: Vec<_> = out.diagnostics.iter().filter(|d| d.code == "W0001").collect();
    assert_eq!(w.len(), 1, "{:?}", out.diagnostics);
    assert!(w[0].message.contains("looks z-up"), "{}", w[0].message);
}

#[test]
fn diagnostics_render_with_code_location_and_help() {
    let out = compile("walk_to shelf\ngrab at 3s");
    let text = out.diagnostics[0].render(&out.sources, false);
    assert!(
        text.contains("E0005") && text.contains("test.choreo:2:9") && text.contains("Help:"),
        "{text}"
    );
    let json = out.diagnostics[0].to_json(&out.sources);
    assert_eq!(json["code"], "E0005");
    assert_eq!(json["primary"]["line"], 2);
    assert_eq!(json["primary"]["column"], 9);
}
