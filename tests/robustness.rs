//! A panic on any input is a bug: mutated and random scripts, sidecars and scene files must
//! all end in a plan or in diagnostics.

use crate::common;
use std::panic::{AssertUnwindSafe, catch_unwind};

/// A small deterministic generator (xorshift), so failures reproduce.
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> u64 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        self.0
    }
    fn below(&mut self, n: usize) -> usize {
        (self.next() % n.max(1) as u64) as usize
    }
}

const CORPUS: &[&str] = &[
    "walk_to shelf\ngrab at 1.4m\nsit on couch for 3s\nstand up\nwait 1.5s",
    "start at (1.0, 2.5) facing (0, 1)\nwalk_to ShoeRack_01_001 via (3, -2)\ngrab shelf at 140cm with left hand",
    "seed 7; walk_to (2.0, -3.5); lean on table; pose at window { left_foot: here + (-0.12, 0, 0), right_foot: here + (0.12, 0, 0), right_hand: here + (0.3, 1.9, 0.25) } facing window",
    "action wave at <t: object> [with <hand: hand = right> hand] {\n  face toward(t.center)\n  if hand == \"left\" { left_hand: here + (-0.2, 1.8, 0.2) } else { right_hand: here + (0.2, 1.8, 0.2) }\n  left_foot: here + (-0.1, 0, 0)\n  right_foot: here + (0.1, 0, 0)\n  hold 1s\n}\nwave at tv with left hand",
    "alias sofa_bed = sofa\nsit on sofa_bed\npose at sofa { pelvis: sofa.seat + up * 0.1m, left_foot: on_floor(sofa.seat_front) + left * 0.1m, right_foot: on_floor(sofa.seat_front) + right * 0.1m } for 2s",
];

const PIECES: &[&str] = &[
    "walk_to",
    "grab",
    "sit",
    "on",
    "at",
    "with",
    "hand",
    "left",
    "for",
    "pose",
    "start",
    "facing",
    "via",
    "wait",
    "seed",
    "use",
    "alias",
    "scene",
    "action",
    "stand",
    "up",
    "lean",
    "couch",
    "shelf",
    "table",
    "ChairA_01_001",
    "here",
    "forward",
    "(",
    ")",
    "{",
    "}",
    ",",
    ";",
    ":",
    "+",
    "-",
    "*",
    "/",
    "1.4m",
    "3s",
    "0",
    "99999999999999999999",
    "1e9",
    "-0.5",
    "\"x\"",
    "#",
    "\n",
    "<",
    ">",
    "[",
    "]",
    "==",
    ".",
    "seat",
    "left_foot",
    "pelvis",
    "right_hand",
    "\u{e9}",
    "\u{1F600}",
    "\t",
    "nan",
    "inf",
    "0.0000001mm",
];

fn compile_without_panic(script: &str) {
    let r = catch_unwind(AssertUnwindSafe(|| {
        let out = common::compile(script);
        // Rendering and JSON must not panic either.
        for d in &out.diagnostics {
            let _ = d.render(&out.sources, false);
            let _ = d.to_json(&out.sources);
        }
        if let Some(p) = &out.plan {
            let _ = p.to_ron();
        }
    }));
    assert!(r.is_ok(), "panic on input:\n{script:?}");
}

#[test]
fn mutated_scripts_never_panic() {
    let mut rng = Rng(0x9E3779B97F4A7C15);
    for round in 0..600 {
        let base = CORPUS[round % CORPUS.len()];
        let mut chars: Vec<char> = base.chars().collect();
        for _ in 0..1 + rng.below(4) {
            if chars.is_empty() {
                break;
            }
            let i = rng.below(chars.len());
            match rng.below(5) {
                0 => {
                    chars.remove(i);
                }
                1 => {
                    let piece = PIECES[rng.below(PIECES.len())];
                    for (k, c) in piece.chars().enumerate() {
                        chars.insert((i + k).min(chars.len()), c);
                    }
                }
                2 => chars.truncate(i),
                3 => {
                    let j = rng.below(chars.len());
                    chars.swap(i, j);
                }
                _ => {
                    let end = (i + rng.below(12)).min(chars.len());
                    let dup: Vec<char> = chars[i..end].to_vec();
                    for (k, c) in dup.into_iter().enumerate() {
                        chars.insert(end + k, c);
                    }
                }
            }
        }
        compile_without_panic(&chars.into_iter().collect::<String>());
    }
}

#[test]
fn random_token_soup_never_panics() {
    let mut rng = Rng(0xDEADBEEFCAFEF00D);
    for _ in 0..400 {
        let n = 1 + rng.below(25);
        let script: Vec<&str> = (0..n).map(|_| PIECES[rng.below(PIECES.len())]).collect();
        compile_without_panic(&script.join(" "));
    }
}

#[test]
fn random_bytes_as_scenes_and_sidecars_give_errors_not_panics() {
    let dir = std::env::temp_dir().join(format!("choreo-robust-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let mut rng = Rng(12345);
    let house = include_str!("../assets/scenes/small_house/small_house.obj");
    for k in 0..40 {
        let obj = dir.join(format!("s{k}.obj"));
        let text: String = match k % 4 {
            0 => house[..rng.below(house.len())].to_string(),
            1 => (0..rng.below(2000)).map(|_| (rng.below(95) as u8 + 32) as char).collect(),
            2 => "o a\nv 0 0 0\nv 1 0 0\nv nan 0 1\nf 1 2 3\n".into(),
            _ => format!("o a\nv 0 0 0\nf 1 2 {}\n", rng.below(10)),
        };
        std::fs::write(&obj, text).unwrap();
        let sidecar = dir.join(format!("s{k}.ron"));
        if k % 3 == 0 {
            std::fs::write(&sidecar, "(up: Some(Q), scale: -1)").unwrap();
        } else {
            let _ = std::fs::remove_file(&sidecar);
        }
        let r = catch_unwind(|| {
            let opts = choreo::lang::Options { scene: Some(obj.clone()), ..Default::default() };
            crate::common::anchored(choreo::lang::compile_source(
                "t.choreo",
                "walk_to (0.5, 0.5)\nsit on a".into(),
                None,
                &opts,
            ))
        });
        assert!(r.is_ok(), "panic on scene {k}");
    }
}

#[test]
fn deep_nesting_is_refused_before_it_can_exhaust_the_stack() {
    let nested = |n: usize| {
        format!(
            "pose at (1, 2) {{ pelvis: {}here{} + (0, 0.88, 0) }}",
            "(".repeat(n),
            ")".repeat(n)
        )
    };
    // Test threads have 2 MiB stacks: the accepted depth must fit in one.
    let out = common::compile(&nested(choreo::lang::parse::MAX_NESTING - 1));
    assert!(!out.has_errors(), "{:?}", out.diagnostics);
    for n in [choreo::lang::parse::MAX_NESTING + 1, 5000] {
        let out = common::compile(&nested(n));
        assert_eq!(common::errors(&out)[0].code, "E0001");
    }
}
