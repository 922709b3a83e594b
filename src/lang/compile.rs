//! AST + scene + stdlib → [`Plan`]. Statements run in order against a small state (where the
//! body is, which way it faces, what it walked to); every problem becomes a diagnostic at the
//! statement's span and compilation continues, so one run reports all of them.

use super::AnchorRequest;
use super::actions::{self};
use super::ast::*;
use super::diagnostic::{Diagnostic, codes, did_you_mean};
use super::eval::SeatCache;
use super::names::Aliases;
use super::parse::parse;
use super::run::Run;
use super::source::{Source, SourceId, Sources, Span};
use super::stdlib;
use crate::body::joints::{JOINT_NAMES, joint_index};
use crate::nav::{Grid, NavConfig};
use crate::plan::Plan;
use crate::scene::{self, Scene, UpAxis};
use std::path::{Path, PathBuf};

/// How close to an object a walk ends (horizontal distance to its footprint).
pub const REACH: f32 = 0.6;
/// Default hold when neither the call nor the action says.
pub const DEFAULT_HOLD: f32 = 2.0;
#[derive(Clone, Debug, Default)]
pub struct Options {
    /// `--scene`: overrides the script's `scene`.
    pub scene: Option<PathBuf>,
    /// `--up`: overrides the script and the sidecar.
    pub up: Option<UpAxis>,
    pub nav: NavConfig,
}

pub struct Output {
    pub sources: Sources,
    pub diagnostics: Vec<Diagnostic>,
    /// The plan, without anchor poses: [`crate::anchors::solve`] adds them. `None` on errors.
    pub plan: Option<Plan>,
    pub scene: Option<Scene>,
    /// What the plan's actions ask of the anchor stage, in the order they come.
    pub anchor_requests: Vec<AnchorRequest>,
}

impl Output {
    pub fn has_errors(&self) -> bool {
        self.diagnostics.iter().any(|d| d.is_error())
    }
}

/// Compile a script file.
pub fn compile_path(path: &Path, opts: &Options) -> Output {
    match std::fs::read_to_string(path) {
        Ok(text) => {
            compile_source(&path.display().to_string(), text, Some(path.to_path_buf()), opts)
        }
        Err(e) => Output {
            sources: Sources::default(),
            diagnostics: vec![Diagnostic::error(
                codes::FILE,
                format!("cannot read `{}`: {e}", path.display()),
            )],
            plan: None,
            scene: None,
            anchor_requests: Vec::new(),
        },
    }
}

/// Compile script text; `path` (if any) anchors relative `scene` and `use` paths.
pub fn compile_source(name: &str, text: String, path: Option<PathBuf>, opts: &Options) -> Output {
    let mut c = Compiler {
        sources: Sources::default(),
        diags: Vec::new(),
        actions: Vec::new(),
        aliases: Aliases::default(),
        anchor_requests: Vec::new(),
    };
    let main =
        c.sources.add(Source { name: name.to_string(), path: path.clone(), text: text.clone() });
    for (n, t) in stdlib::FILES {
        let id = c.sources.add(Source { name: n.to_string(), path: None, text: t.to_string() });
        c.load_definitions(id, t, &mut Vec::new());
    }
    let file = match parse(main, &text) {
        Ok(f) => f,
        Err(d) => {
            c.diags.push(d);
            return c.finish(None, None);
        }
    };
    let mut statements = Vec::new();
    let mut scene_stmt: Option<(Spanned<String>, Option<Spanned<Axis>>, Span)> = None;
    let mut seed = 0u64;
    let mut visiting = path.iter().filter_map(|p| p.canonicalize().ok()).collect::<Vec<_>>();
    let mut script_actions = Vec::new();
    for item in file.items {
        match item {
            Item::Action(a) => script_actions.push(a),
            Item::Statement(s) => match &s.kind {
                StatementKind::Alias { name, members } => c.aliases.add(name, members),
                StatementKind::Use { path: p } => c.use_file(main, p, &mut visiting),
                StatementKind::Seed { value } => seed = value.value,
                StatementKind::Scene { path: p, up } => {
                    if let Some((_, _, first)) = &scene_stmt {
                        c.diags.push(
                            Diagnostic::error(codes::SCENE, "a script names one scene")
                                .at(s.span, "second `scene`")
                                .also(*first, "first here"),
                        );
                    } else {
                        scene_stmt = Some((p.clone(), up.clone(), s.span));
                    }
                }
                _ => statements.push(s),
            },
        }
    }
    for a in script_actions {
        c.register_action(a);
    }

    // The scene: command line, then script, then the embedded house.
    let script_up = match scene_stmt.as_ref().and_then(|s| s.1.as_ref()) {
        Some(Spanned { value: Axis::X, span }) => {
            c.diags.push(
                Diagnostic::error(codes::SCENE, "scenes are Y-up or Z-up")
                    .at(*span, "not supported")
                    .help("write `up y` or `up z`"),
            );
            None
        }
        Some(Spanned { value: Axis::Y, .. }) => Some(UpAxis::Y),
        Some(Spanned { value: Axis::Z, .. }) => Some(UpAxis::Z),
        None => None,
    };
    let up = opts.up.or(script_up);
    let loaded = match (&opts.scene, &scene_stmt) {
        (Some(p), _) => scene::load::load_path(p, up)
            .map_err(|e| Diagnostic::error(codes::SCENE, e.to_string())),
        (None, Some((p, _, span))) => {
            let base =
                path.as_ref().and_then(|p| p.parent()).map(Path::to_path_buf).unwrap_or_default();
            scene::load::load_path(&base.join(&p.value), up)
                .map_err(|e| Diagnostic::error(codes::SCENE, e.to_string()).at(*span, "this scene"))
        }
        (None, None) => scene::embedded::small_house(up)
            .map_err(|e| Diagnostic::error(codes::SCENE, e.to_string())),
    };
    let scene = match loaded {
        Ok(s) => s,
        Err(d) => {
            c.diags.push(d.help("scenes are OBJ files in metres with one `o` or `g` per object; `up z` for Z-up files"));
            return c.finish(None, None);
        }
    };
    for w in &scene.warnings {
        let mut d = Diagnostic::warning(codes::UP_AXIS, w.clone()).help("set the axis with `scene \"…\" up z`, `--up z`, or `up: Some(Z)` in the scene's .ron sidecar");
        if let Some((_, _, span)) = &scene_stmt {
            d = d.at(*span, "this scene");
        }
        c.diags.push(d);
    }
    let grid = Grid::build(&scene, opts.nav);
    let seats = SeatCache::default();
    let plan = {
        let mut run = Run::new(&mut c, &scene, &grid, &seats, main, seed);
        for s in &statements {
            run.statement(s);
        }
        run.finish()
    };
    c.finish(plan, Some(scene))
}

pub(super) struct Compiler {
    pub(super) sources: Sources,
    pub(super) diags: Vec<Diagnostic>,
    pub(super) actions: Vec<ActionDef>,
    pub(super) aliases: Aliases,
    pub(super) anchor_requests: Vec<AnchorRequest>,
}

impl Compiler {
    fn finish(self, plan: Option<Plan>, scene: Option<Scene>) -> Output {
        let errors = self.diags.iter().any(|d| d.is_error());
        Output {
            sources: self.sources,
            diagnostics: self.diags,
            plan: if errors { None } else { plan },
            scene,
            anchor_requests: self.anchor_requests,
        }
    }

    /// A library file (stdlib or `use`d): only definitions and further `use`s.
    fn load_definitions(&mut self, id: SourceId, text: &str, visiting: &mut Vec<PathBuf>) {
        let file = match parse(id, text) {
            Ok(f) => f,
            Err(d) => {
                self.diags.push(d);
                return;
            }
        };
        for item in file.items {
            match item {
                Item::Action(a) => self.register_action(a),
                Item::Statement(s) => match &s.kind {
                    StatementKind::Alias { name, members } => self.aliases.add(name, members),
                    StatementKind::Use { path } => self.use_file(id, path, visiting),
                    _ => self.diags.push(
                        Diagnostic::error(codes::BAD_ACTION, "a used file holds definitions only")
                            .at(s.span, "not an `action`, `alias` or `use`")
                            .help("move motion statements into the script that uses this file"),
                    ),
                },
            }
        }
    }

    fn use_file(&mut self, from: SourceId, p: &Spanned<String>, visiting: &mut Vec<PathBuf>) {
        let base = self
            .sources
            .get(from)
            .path
            .as_ref()
            .and_then(|f| f.parent())
            .map(Path::to_path_buf)
            .unwrap_or_default();
        let full = base.join(&p.value);
        let text = match std::fs::read_to_string(&full) {
            Ok(t) => t,
            Err(e) => {
                self.diags.push(
                    Diagnostic::error(
                        codes::FILE,
                        format!("cannot read `{}`: {e}", full.display()),
                    )
                    .at(p.span, "used here"),
                );
                return;
            }
        };
        let canon = full.canonicalize().unwrap_or(full.clone());
        if visiting.contains(&canon) {
            self.diags.push(
                Diagnostic::error(codes::FILE, format!("`{}` uses itself", p.value))
                    .at(p.span, "a cycle of `use`"),
            );
            return;
        }
        visiting.push(canon);
        let id = self.sources.add(Source {
            name: full.display().to_string(),
            path: Some(full),
            text: text.clone(),
        });
        self.load_definitions(id, &text, visiting);
        visiting.pop();
    }

    /// Static checks of a definition: parameter types and keypoint joint names.
    fn register_action(&mut self, a: ActionDef) {
        let mut ok = true;
        if !matches!(a.pattern.first(), Some(PatternItem::Word(_))) {
            self.diags.push(
                Diagnostic::error(codes::BAD_ACTION, "an action pattern starts with a word")
                    .at(a.head_span, "here"),
            );
            ok = false;
        }
        fn params(items: &[PatternItem], out: &mut Vec<(Spanned<String>, Spanned<String>)>) {
            for it in items {
                match it {
                    PatternItem::Param { name, ty, .. } => out.push((name.clone(), ty.clone())),
                    PatternItem::Group(g) => params(g, out),
                    PatternItem::Word(_) => {}
                }
            }
        }
        let mut ps = Vec::new();
        params(&a.pattern, &mut ps);
        for (_, ty) in &ps {
            if !actions::PARAM_TYPES.contains(&ty.value.as_str()) {
                self.diags.push(
                    Diagnostic::error(
                        codes::BAD_ACTION,
                        format!("unknown parameter type `{}`", ty.value),
                    )
                    .at(ty.span, "not a type")
                    .help(format!("types: {}", actions::PARAM_TYPES.join(", "))),
                );
                ok = false;
            }
        }
        fn joints(body: &[BodyStmt], out: &mut Vec<Spanned<String>>) {
            for s in body {
                match &s.kind {
                    BodyKind::Keypoint(k) => out.push(k.joint.clone()),
                    BodyKind::If { then, otherwise, .. } => {
                        joints(then, out);
                        joints(otherwise, out);
                    }
                    _ => {}
                }
            }
        }
        let mut js = Vec::new();
        joints(&a.body, &mut js);
        for j in js {
            if joint_index(&j.value).is_none() {
                self.diags.push(unknown_joint(&j));
                ok = false;
            }
        }
        if ok {
            self.actions.push(a);
        }
    }
}

pub fn unknown_joint(j: &Spanned<String>) -> Diagnostic {
    let help = match did_you_mean(&j.value, JOINT_NAMES) {
        Some(s) => format!("did you mean `{s}`? joints: {}", JOINT_NAMES.join(", ")),
        None => format!("joints are the SMPL-24 names: {}", JOINT_NAMES.join(", ")),
    };
    Diagnostic::error(codes::UNKNOWN_JOINT, format!("unknown joint `{}`", j.value))
        .at(j.span, "not a joint")
        .help(help)
}
