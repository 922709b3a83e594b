//! BVH of choreo's skeleton: 24 joints, offsets in metres, root with position channels, every
//! joint `Zrotation Xrotation Yrotation` (Blender and every DCC read it). Re-imported by
//! choreo's own BVH reader in the tests.

use super::Take;
use crate::body::joints::{JOINT_NAMES, PARENTS};
use crate::body::{JOINTS, Skeleton};
use glam::{EulerRot, Vec3};
use std::fmt::Write;

pub fn write(take: &Take) -> String {
    let skel = Skeleton::get();
    let m = take.motion;
    let mut s = String::from("HIERARCHY\n");
    fn children(j: usize) -> Vec<usize> {
        (0..JOINTS).filter(|&c| PARENTS[c] == j as i32).collect()
    }
    fn joint(s: &mut String, skel: &Skeleton, j: usize, depth: usize) {
        let pad = "  ".repeat(depth);
        let o = if j == 0 { Vec3::ZERO } else { skel.offsets[j] };
        let kind = if j == 0 { "ROOT" } else { "JOINT" };
        let _ = writeln!(
            s,
            "{pad}{kind} {}\n{pad}{{\n{pad}  OFFSET {} {} {}",
            JOINT_NAMES[j], o.x, o.y, o.z
        );
        if j == 0 {
            let _ = writeln!(
                s,
                "{pad}  CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation"
            );
        } else {
            let _ = writeln!(s, "{pad}  CHANNELS 3 Zrotation Xrotation Yrotation");
        }
        let kids = children(j);
        if kids.is_empty() {
            // Leaves continue in their bone's direction (the head upward).
            let dir =
                if j == 15 { Vec3::Y * 0.15 } else { skel.offsets[j].normalize_or(Vec3::Y) * 0.05 };
            let _ = writeln!(
                s,
                "{pad}  End Site\n{pad}  {{\n{pad}    OFFSET {} {} {}\n{pad}  }}",
                dir.x, dir.y, dir.z
            );
        }
        for c in kids {
            joint(s, skel, c, depth + 1);
        }
        let _ = writeln!(s, "{pad}}}");
    }
    joint(&mut s, skel, 0, 0);
    let order = depth_first();
    let _ = write!(s, "MOTION\nFrames: {}\nFrame Time: {}\n", m.len(), 1.0 / m.fps);
    for i in 0..m.len() {
        let r = m.root[i];
        let mut line = format!("{} {} {}", r.x, r.y, r.z);
        for &j in &order {
            let (z, x, y) = m.rotations[i][j].to_euler(EulerRot::ZXY);
            let _ = write!(line, " {} {} {}", z.to_degrees(), x.to_degrees(), y.to_degrees());
        }
        s.push_str(&line);
        s.push('\n');
    }
    s
}

/// Joints in the order the hierarchy lists them (depth first), which is the channel order.
pub fn depth_first() -> Vec<usize> {
    fn visit(j: usize, out: &mut Vec<usize>) {
        out.push(j);
        for c in (0..JOINTS).filter(|&c| PARENTS[c] == j as i32) {
            visit(c, out);
        }
    }
    let mut out = Vec::new();
    visit(0, &mut out);
    out
}
