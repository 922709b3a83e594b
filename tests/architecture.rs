//! The stages' dependency rule, checked on the source: data flows one way (text → AST → plan →
//! anchors → motion → files), so no stage names a later one. The front end (`lang`, `scene`,
//! `nav`, `plan`, and the anchor stage's interface `anchors`) knows no network, so it can be
//! built, tested and timed, and an editor can run it, without candle.

use std::path::{Path, PathBuf};

/// Every `.rs` file of the module `module` (a folder or a file under `src/`).
fn sources(module: &str) -> Vec<PathBuf> {
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
    let file = src.join(format!("{module}.rs"));
    if file.exists() {
        return vec![file];
    }
    let mut out = Vec::new();
    let mut stack = vec![src.join(module)];
    while let Some(dir) = stack.pop() {
        for e in std::fs::read_dir(&dir).unwrap_or_else(|e| panic!("{}: {e}", dir.display())) {
            let p = e.unwrap().path();
            if p.is_dir() {
                stack.push(p);
            } else if p.extension().is_some_and(|x| x == "rs") {
                out.push(p);
            }
        }
    }
    assert!(!out.is_empty(), "no sources for `{module}`");
    out
}

/// The places in `module`'s code (comments left out) that name one of `forbidden`: another
/// module of the crate as `crate::name`, or an external crate by its name.
fn uses(module: &str, forbidden: &[&str]) -> Vec<String> {
    let mut found = Vec::new();
    for file in sources(module) {
        let text = std::fs::read_to_string(&file).unwrap();
        for (i, line) in text.lines().enumerate() {
            let code = line.split("//").next().unwrap_or("");
            for f in forbidden {
                let named = if f.starts_with("crate::") {
                    code.contains(&format!("{f}::"))
                        || code.contains(&format!("{f};"))
                        || code.contains(&format!("{f}::{{"))
                } else {
                    code.split(|c: char| !(c.is_alphanumeric() || c == '_')).any(|w| w == *f)
                };
                if named {
                    found.push(format!(
                        "{}:{}: {}",
                        file.strip_prefix(env!("CARGO_MANIFEST_DIR")).unwrap().display(),
                        i + 1,
                        line.trim()
                    ));
                }
            }
        }
    }
    found
}

fn assert_none(module: &str, forbidden: &[&str]) {
    let found = uses(module, forbidden);
    assert!(found.is_empty(), "`{module}` must not depend on {forbidden:?}:\n{}", found.join("\n"));
}

#[test]
fn the_front_end_knows_no_network() {
    let back_end = [
        "crate::nets",
        "crate::ik",
        "crate::engine",
        "crate::train",
        "crate::cli",
        "crate::export",
        "crate::eval",
        "candle_core",
        "candle_nn",
        "candle",
    ];
    for module in ["lang", "scene", "nav", "plan", "anchors"] {
        assert_none(module, &back_end);
    }
}

#[test]
fn the_networks_know_no_scene_or_language() {
    assert_none(
        "nets",
        &[
            "crate::lang",
            "crate::scene",
            "crate::nav",
            "crate::plan",
            "crate::anchors",
            "crate::engine",
            "crate::ik",
            "crate::train",
            "crate::cli",
            "crate::data",
        ],
    );
}

#[test]
fn stages_do_not_reach_into_later_ones() {
    // The exporters write motion; they do not make it.
    assert_none(
        "export",
        &["crate::engine", "crate::nets", "crate::ik", "crate::train", "crate::lang", "crate::cli"],
    );
    // The body and motion are below everything that moves it.
    for module in ["body", "motion"] {
        assert_none(
            module,
            &[
                "crate::data",
                "crate::nets",
                "crate::ik",
                "crate::engine",
                "crate::train",
                "crate::lang",
                "crate::cli",
                "crate::eval",
            ],
        );
    }
    // Inverse kinematics runs on a trained prior; it does not train one.
    assert_none("ik", &["crate::train", "crate::engine", "crate::cli", "crate::lang"]);
    // The engine runs trained networks on a plan; it neither trains them nor reads scripts.
    assert_none("engine", &["crate::train", "crate::lang", "crate::cli"]);
    // Only the command line knows the command line.
    for module in ["data", "engine", "train", "eval", "ik", "nets"] {
        assert_none(module, &["crate::cli"]);
    }
}
