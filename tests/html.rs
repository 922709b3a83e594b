//! The HTML preview in headless Chromium (Debian's `chromium`, installed by tools/test.sh):
//! the page loads without errors, draws the frame it is asked for, and two frames look
//! different.

use std::path::{Path, PathBuf};
use std::process::Command;

fn chromium() -> PathBuf {
    let p = std::env::var("CHOREO_CHROMIUM")
        .map(PathBuf::from)
        .unwrap_or_else(|_| PathBuf::from("/usr/bin/chromium"));
    assert!(
        p.exists(),
        "the HTML test needs Chromium: run tools/test.sh (it installs Debian's chromium), or set CHOREO_CHROMIUM"
    );
    p
}

fn temp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("choreo-html-{}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d.join(name)
}

fn headless(page: &Path, frame: usize, extra: &[&str]) -> std::process::Output {
    shot(page, &format!("frame={frame}"), extra)
}

fn shot(page: &Path, hash: &str, extra: &[&str]) -> std::process::Output {
    let profile = temp(&format!("profile-{}-{}", hash.replace(['=', '&'], "_"), extra.len()));
    let url = format!("file://{}#{hash}", page.display());
    Command::new(chromium())
        .args([
            "--headless",
            "--no-sandbox",
            "--disable-gpu",
            "--disable-quic",
            "--no-first-run",
            "--disable-background-networking",
            "--disable-component-update",
            "--disable-sync",
        ])
        .args([
            "--use-angle=swiftshader",
            "--enable-unsafe-swiftshader",
            "--window-size=640,480",
            "--virtual-time-budget=4000",
        ])
        .arg(format!("--user-data-dir={}", profile.display()))
        .args(extra)
        .arg(url)
        .output()
        .expect("chromium runs")
}

#[test]
fn the_preview_plays_the_skinned_body_without_errors() {
    let bin = env!("CARGO_BIN_EXE_choreo");
    let clip = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/fixtures/mocap/bandai/dataset-2_walk_normal_013.bvh.gz");
    let page = temp("walk.html");
    let r = Command::new(bin)
        .args(["convert", clip.to_str().unwrap(), "-o", page.to_str().unwrap()])
        .output()
        .unwrap();
    assert!(r.status.success(), "{}", String::from_utf8_lossy(&r.stderr));
    let html = std::fs::read_to_string(&page).unwrap();
    assert!(!html.contains("http://") && !html.contains("https://"), "nothing is fetched");

    let dom = headless(&page, 10, &["--dump-dom"]);
    let dom = String::from_utf8_lossy(&dom.stdout);
    assert!(
        dom.contains("data-errors=\"0\""),
        "page errors: {}",
        dom.lines().find(|l| l.contains("status")).unwrap_or("")
    );
    assert!(dom.contains("data-frame=\"10\""), "frame 10 drawn");

    let (a, b) = (temp("f10.png"), temp("f150.png"));
    headless(&page, 10, &[&format!("--screenshot={}", a.display())]);
    headless(&page, 150, &[&format!("--screenshot={}", b.display())]);
    let (a, b) = (std::fs::read(&a).expect("screenshot"), std::fs::read(&b).expect("screenshot"));
    assert!(a.len() > 5000 && b.len() > 5000);
    assert_ne!(a, b, "two frames of a walk look different");
    let c = temp("f10-nobody.png");
    shot(&page, "frame=10&nobody", &[&format!("--screenshot={}", c.display())]);
    assert_ne!(std::fs::read(&c).unwrap(), a, "the body is drawn: hiding it changes the picture");
}
