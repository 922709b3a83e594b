//! USD (`.usda`) with UsdSkel: stage metadata (Y up, metres, 30 fps), a `SkelRoot` holding the
//! `Skeleton` (joint paths parent-first, bind and rest transforms), its `SkelAnimation`
//! (translations, `quatf` rotations real-first, scales; every joint, every frame), the skinned
//! body mesh (`SkelBindingAPI`, 4 joint indices and weights per vertex), and the scene
//! geometry as a separate prim.

use super::Take;
use crate::body::joints::{JOINT_NAMES, PARENTS};
use crate::body::{JOINTS, Skeleton};
use glam::{Mat4, Quat, Vec3};
use std::fmt::Write;

/// Joint paths, parent-first: `pelvis`, `pelvis/left_hip`, …
pub fn joint_paths() -> Vec<String> {
    let mut paths: Vec<String> = Vec::with_capacity(JOINTS);
    for j in 0..JOINTS {
        let p = PARENTS[j];
        paths.push(if p < 0 {
            JOINT_NAMES[j].to_string()
        } else {
            format!("{}/{}", paths[p as usize], JOINT_NAMES[j])
        });
    }
    paths
}

fn f(x: f32) -> String {
    // Shortest text that reads back to the same f32.
    let s = format!("{x}");
    if s == "-0" { "0".into() } else { s }
}

fn v3(v: Vec3) -> String {
    format!("({}, {}, {})", f(v.x), f(v.y), f(v.z))
}

/// USD matrices are row-major with the translation in the last row: glam's columns are rows.
fn m4(m: &Mat4) -> String {
    let c = m.to_cols_array_2d();
    let row = |r: [f32; 4]| format!("({}, {}, {}, {})", f(r[0]), f(r[1]), f(r[2]), f(r[3]));
    format!("( {}, {}, {}, {} )", row(c[0]), row(c[1]), row(c[2]), row(c[3]))
}

fn quat(q: Quat) -> String {
    format!("({}, {}, {}, {})", f(q.w), f(q.x), f(q.y), f(q.z))
}

fn tokens(names: &[String]) -> String {
    format!("[{}]", names.iter().map(|n| format!("\"{n}\"")).collect::<Vec<_>>().join(", "))
}

/// A prim name USD accepts: letters, digits and `_`, not starting with a digit.
pub fn prim_name(s: &str) -> String {
    let mut out: String =
        s.chars().map(|c| if c.is_ascii_alphanumeric() || c == '_' { c } else { '_' }).collect();
    if out.is_empty() || out.starts_with(|c: char| c.is_ascii_digit()) {
        out.insert(0, '_');
    }
    out
}

pub fn write(take: &Take) -> String {
    let skel = Skeleton::get();
    let m = take.motion;
    let n = m.len();
    let mut s = String::with_capacity(1 << 20);
    let doc = take.doc.replace('\\', "\\\\").replace('"', "\\\"").replace('\n', "\\n");
    let _ = write!(
        s,
        "#usda 1.0\n(\n    defaultPrim = \"Root\"\n    doc = \"{doc}\"\n    endTimeCode = {}\n    framesPerSecond = {}\n    metersPerUnit = 1\n    startTimeCode = 0\n    timeCodesPerSecond = {}\n    upAxis = \"Y\"\n)\n\n",
        n.saturating_sub(1),
        f(m.fps),
        f(m.fps)
    );
    s.push_str("def Xform \"Root\" (\n    kind = \"assembly\"\n)\n{\n");
    s.push_str("    def SkelRoot \"Character\" (\n        prepend apiSchemas = [\"SkelBindingAPI\"]\n    )\n    {\n");
    s.push_str("        rel skel:skeleton = </Root/Character/Skeleton>\n\n");
    let paths = joint_paths();
    s.push_str("        def Skeleton \"Skeleton\" (\n            prepend apiSchemas = [\"SkelBindingAPI\"]\n        )\n        {\n");
    let _ = writeln!(s, "            uniform token[] joints = {}", tokens(&paths));
    let bind: Vec<String> = skel.bind.iter().map(m4).collect();
    let _ = writeln!(s, "            uniform matrix4d[] bindTransforms = [{}]", bind.join(", "));
    let rest: Vec<String> = (0..JOINTS)
        .map(|j| m4(&Mat4::from_translation(if j == 0 { skel.rest[0] } else { skel.offsets[j] })))
        .collect();
    let _ = writeln!(s, "            uniform matrix4d[] restTransforms = [{}]", rest.join(", "));
    s.push_str("            rel skel:animationSource = </Root/Character/Skeleton/Animation>\n\n");
    s.push_str("            def SkelAnimation \"Animation\"\n            {\n");
    let _ = writeln!(s, "                uniform token[] joints = {}", tokens(&paths));
    s.push_str("                float3[] translations.timeSamples = {\n");
    for i in 0..n {
        let t: Vec<String> =
            (0..JOINTS).map(|j| v3(if j == 0 { m.root[i] } else { skel.offsets[j] })).collect();
        let _ = writeln!(s, "                    {i}: [{}],", t.join(", "));
    }
    s.push_str("                }\n                quatf[] rotations.timeSamples = {\n");
    for i in 0..n {
        let r: Vec<String> = m.rotations[i].iter().map(|q| quat(q.normalize())).collect();
        let _ = writeln!(s, "                    {i}: [{}],", r.join(", "));
    }
    s.push_str("                }\n");
    let ones = vec!["(1, 1, 1)"; JOINTS].join(", ");
    let _ = writeln!(s, "                half3[] scales = [{ones}]");
    s.push_str("            }\n        }\n");
    if let Some(mesh) = take.mesh {
        s.push_str("\n        def Mesh \"Body\" (\n            prepend apiSchemas = [\"SkelBindingAPI\"]\n        )\n        {\n");
        let counts = vec!["3"; mesh.triangles.len()].join(", ");
        let _ = writeln!(s, "            int[] faceVertexCounts = [{counts}]");
        let idx: Vec<String> = mesh.triangles.iter().flatten().map(|i| i.to_string()).collect();
        let _ = writeln!(s, "            int[] faceVertexIndices = [{}]", idx.join(", "));
        let pts: Vec<String> = mesh.positions.iter().map(|p| v3(*p)).collect();
        let _ = writeln!(s, "            point3f[] points = [{}]", pts.join(", "));
        let nor: Vec<String> = mesh.normals.iter().map(|p| v3(*p)).collect();
        let _ = writeln!(
            s,
            "            normal3f[] normals = [{}] (\n                interpolation = \"vertex\"\n            )",
            nor.join(", ")
        );
        let (lo, hi) = mesh
            .positions
            .iter()
            .fold((Vec3::splat(f32::MAX), Vec3::splat(f32::MIN)), |(a, b), p| {
                (a.min(*p), b.max(*p))
            });
        let _ = writeln!(s, "            float3[] extent = [{}, {}]", v3(lo), v3(hi));
        s.push_str("            uniform token subdivisionScheme = \"none\"\n");
        s.push_str("            matrix4d primvars:skel:geomBindTransform = ( (1, 0, 0, 0), (0, 1, 0, 0), (0, 0, 1, 0), (0, 0, 0, 1) )\n");
        let ji: Vec<String> = mesh.joints.iter().flatten().map(|j| j.to_string()).collect();
        let _ = writeln!(
            s,
            "            int[] primvars:skel:jointIndices = [{}] (\n                elementSize = 4\n                interpolation = \"vertex\"\n            )",
            ji.join(", ")
        );
        let jw: Vec<String> = mesh.weights.iter().flatten().map(|w| f(*w)).collect();
        let _ = writeln!(
            s,
            "            float[] primvars:skel:jointWeights = [{}] (\n                elementSize = 4\n                interpolation = \"vertex\"\n            )",
            jw.join(", ")
        );
        s.push_str("            rel skel:skeleton = </Root/Character/Skeleton>\n");
        s.push_str("            color3f[] primvars:displayColor = [(0.72, 0.6, 0.52)]\n");
        s.push_str("        }\n");
    }
    s.push_str("    }\n");
    if let Some(scene) = take.scene {
        s.push_str("\n    def Xform \"Scene\"\n    {\n");
        let mut used = std::collections::HashSet::new();
        for o in &scene.objects {
            let mut name = prim_name(&o.instance);
            while !used.insert(name.clone()) {
                name.push('_');
            }
            let _ = writeln!(s, "        def Mesh \"{name}\"\n        {{");
            let counts = vec!["3"; o.triangles.len()].join(", ");
            let _ = writeln!(s, "            int[] faceVertexCounts = [{counts}]");
            let idx: Vec<String> = (0..o.triangles.len() * 3).map(|i| i.to_string()).collect();
            let _ = writeln!(s, "            int[] faceVertexIndices = [{}]", idx.join(", "));
            let pts: Vec<String> = o.triangles.iter().flat_map(|t| t.0).map(v3).collect();
            let _ = writeln!(s, "            point3f[] points = [{}]", pts.join(", "));
            let _ = writeln!(
                s,
                "            float3[] extent = [{}, {}]",
                v3(o.aabb.min),
                v3(o.aabb.max)
            );
            s.push_str("            uniform token subdivisionScheme = \"none\"\n");
            let _ = writeln!(s, "            custom string choreo:category = \"{}\"", o.category);
            s.push_str("        }\n");
        }
        s.push_str("    }\n");
    }
    s.push_str("}\n");
    s
}
