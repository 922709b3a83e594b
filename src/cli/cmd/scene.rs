//! `choreo scene`: what a script can name and do in a scene.

use crate::cli::args::Up;
use crate::nav::{Grid, NavConfig};
use crate::scene::{self, Scene, UpAxis, surfaces};
use std::path::{Path, PathBuf};
use std::process::ExitCode;

#[derive(clap::Args)]
pub struct Args {
    /// Scene OBJ file. Default: the embedded small house.
    pub scene: Option<PathBuf>,
    #[arg(long, value_enum)]
    pub up: Option<Up>,
    /// Also draw the walkable floor as a text map.
    #[arg(long)]
    pub map: bool,
}

pub fn run(a: Args) -> ExitCode {
    list(a.scene.as_deref(), a.up.map(Into::into), a.map)
}

fn list(path: Option<&Path>, up: Option<UpAxis>, map: bool) -> ExitCode {
    let loaded = match path {
        Some(p) => scene::load::load_path(p, up),
        None => scene::embedded::small_house(up),
    };
    let scene = match loaded {
        Ok(s) => s,
        Err(e) => {
            eprintln!("error: {e}");
            return ExitCode::from(1);
        }
    };
    for w in &scene.warnings {
        eprintln!("warning: {w}");
    }
    out!("{}", listing(&scene));
    let grid = Grid::build(&scene, NavConfig::default());
    let free = grid.free_cells().count() as f32 * grid.config.cell * grid.config.cell;
    outln!(
        "\nwalkable floor: {free:.1} m² for a body {:.2} m wide (grid {:.2} m)",
        2.0 * grid.config.body_radius,
        grid.config.cell
    );
    if map {
        out!("{}", text_map(&scene, &grid));
    }
    ExitCode::SUCCESS
}

/// The listing as text: header, then one line per object.
pub fn listing(scene: &Scene) -> String {
    let mut s = String::new();
    let b = scene.bounds.size();
    s.push_str(&format!(
        "scene {}: {} objects, up {}, {:.1} × {:.1} m, floor at {:.3} m\n",
        scene.name,
        scene.objects.len(),
        scene.up.axis,
        b.x,
        b.z,
        scene.floor_height
    ));
    s.push_str(&format!("categories: {}\n\n", scene.categories().join(", ")));
    s.push_str(&format!(
        "{:<28} {:<18} {:>20}  {:>14}  surfaces\n",
        "instance", "category", "size w×d×h (m)", "at (file x, y)"
    ));
    let mut order: Vec<usize> = (0..scene.objects.len()).collect();
    order.sort_by(|a, b| {
        scene.objects[*a]
            .category
            .cmp(&scene.objects[*b].category)
            .then(scene.objects[*a].instance.cmp(&scene.objects[*b].instance))
    });
    for i in order {
        let o = &scene.objects[i];
        let size = o.aabb.size();
        let c = o.aabb.center().with_y(scene.floor_height);
        let mut notes = Vec::new();
        if let Some(seat) = surfaces::seat(scene, i, c) {
            notes.push(format!(
                "sit at {:.2} m{}",
                seat.height,
                if seat.has_backrest { " (backrest)" } else { "" }
            ));
        }
        if let Some(top) = surfaces::top_surface(scene, i)
            && (0.5..=1.3).contains(&top.height)
        {
            notes.push(format!("lean/put at {:.2} m", top.height));
        }
        let h = o.aabb.max.y - scene.floor_height;
        if h > 0.2 && o.aabb.min.y - scene.floor_height < 2.0 {
            notes.push(format!(
                "grab {:.1}–{:.1} m",
                (o.aabb.min.y - scene.floor_height).max(0.0),
                h.min(2.0)
            ));
        }
        s.push_str(&format!(
            "{:<28} {:<18} {:>20}  {:>14}  {}\n",
            o.instance,
            o.category,
            format!("{:.2}×{:.2}×{:.2}", size.x, size.z, size.y),
            scene.describe_floor_point(c),
            notes.join(", ")
        ));
    }
    s
}

/// A top-down map, 0.2 m per character: `.` walkable, `#` blocked, blank off the floor.
fn text_map(scene: &Scene, grid: &Grid) -> String {
    let step = 4;
    let mut out = String::new();
    let flip = scene.up.axis == UpAxis::Z; // draw the file's +y upward
    let rows: Vec<i32> = if flip {
        (0..grid.nz).step_by(step).collect()
    } else {
        (0..grid.nz).step_by(step).rev().collect()
    };
    for j in rows {
        for i in (0..grid.nx).step_by(step) {
            let block =
                (0..step as i32).flat_map(|a| (0..step as i32).map(move |b| (i + a, j + b)));
            let cells: Vec<_> = block.filter_map(|c| grid.index(c).map(|k| (c, k))).collect();
            let ch = if cells.iter().any(|(c, _)| grid.is_free(*c)) {
                '.'
            } else if cells.iter().any(|(_, k)| grid.blocked[*k]) {
                '#'
            } else {
                ' '
            };
            out.push(ch);
        }
        out.push('\n');
    }
    out
}
