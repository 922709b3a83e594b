//! Running a script's statements in order against a small state (where the body is, which
//! way it faces, what it walked to), producing the plan's steps; every problem becomes a
//! diagnostic at the statement's span and the run goes on.

use super::actions::{self, Binding};
use super::ast::*;
use super::body::{BodyOut, Failure, exec};
use super::checks;
use super::compile::{Compiler, DEFAULT_HOLD, REACH, unknown_joint};
use super::diagnostic::{Diagnostic, codes, did_you_mean};
use super::eval::{self, Ctx, Env, EvalError, Frame, SeatCache};
use super::names::Resolution;
use super::source::{SourceId, Span};
use super::value::{Dim, Value, quantity_value};
use crate::body::dimensions::{Dimensions, MAKEHUMAN};
use crate::body::joints::joint_index;
use crate::nav::{self, Destination, Grid, NavError};
use crate::plan::{self, Plan, p3};
use crate::scene::{Scene, surfaces};
use glam::Vec3;
use std::collections::BTreeMap;

/// How far from an action's standing point its approach walk may end.
const ACTION_SNAP: f32 = 1.0;
/// An action's standing point this far from the body or more gets its own approach walk.
const APPROACH_MIN: f32 = 0.3;

/// The body as the script runs.
struct State {
    pos: Vec3,
    facing: Vec3,
    current: Option<usize>,
}

pub(super) struct Run<'c, 's> {
    c: &'c mut Compiler,
    scene: &'s Scene,
    grid: &'s Grid,
    seats: &'s SeatCache,
    main: SourceId,
    seed: u64,
    state: Option<State>,
    start: Option<plan::Start>,
    start_facing_given: bool,
    steps: Vec<plan::Step>,
    /// What each action asks of the anchor stage.
    anchors: Vec<super::AnchorRequest>,
    body: Dimensions,
}

/// An action body evaluated at a place.
struct Attempt {
    frame: Frame,
    keypoints: BTreeMap<String, Vec3>,
    hold: f32,
}

fn ctx_current(state: &Option<State>) -> Option<usize> {
    state.as_ref().and_then(|s| s.current)
}

/// Where an action or pose will be done: the object and the point the body arrives at.
struct Approach {
    object: Option<usize>,
    at: Vec3,
}

impl<'c, 's> Run<'c, 's> {
    pub(super) fn new(
        c: &'c mut Compiler,
        scene: &'s Scene,
        grid: &'s Grid,
        seats: &'s SeatCache,
        main: SourceId,
        seed: u64,
    ) -> Self {
        Run {
            c,
            scene,
            grid,
            seats,
            main,
            seed,
            state: None,
            start: None,
            start_facing_given: false,
            steps: Vec::new(),
            anchors: Vec::new(),
            body: MAKEHUMAN,
        }
    }

    fn line(&self, span: Span) -> usize {
        self.c.sources.line_col(self.main, span.start).0
    }

    fn error(&mut self, d: Diagnostic) {
        self.c.diags.push(d);
    }

    fn diagnostic(&self, e: EvalError) -> Diagnostic {
        let mut d = Diagnostic::error(e.code, e.message).at(e.span, e.label);
        d.help = e.help;
        d
    }

    /// An error raised inside an action body: the user's call is the primary place, the line
    /// of the definition a secondary one.
    fn action_diagnostic(&self, e: EvalError, call: Span, action: &str) -> Diagnostic {
        if e.span.source == call.source && e.span.start >= call.start && e.span.end <= call.end {
            return self.diagnostic(e);
        }
        let mut d = Diagnostic::error(e.code, e.message)
            .at(call, format!("in this `{action}`"))
            .also(e.span, format!("{}, in `action {action}`", e.label));
        d.help = e.help;
        d
    }

    fn ctx(&self) -> Ctx<'_> {
        Ctx {
            scene: self.scene,
            aliases: &self.c.aliases,
            body: &MAKEHUMAN,
            current: self.state.as_ref().and_then(|s| s.current),
            seats: self.seats,
        }
    }

    /// The body's state, placing it at the default start on first use.
    fn state(&mut self) -> &mut State {
        if self.state.is_none() {
            let pos = self.default_start();
            self.state = Some(State { pos, facing: Vec3::Z, current: None });
            self.start = Some(plan::Start { position: p3(pos), facing: p3(Vec3::Z) });
        }
        self.state.as_mut().unwrap()
    }

    fn default_start(&self) -> Vec3 {
        if let Some((a, b)) = self.scene.default_start {
            let p = self.scene.floor_point(a, b);
            if self.grid.is_free(self.grid.cell_of(p)) {
                return p;
            }
            if let Some(c) = nav::search::nearest_free(self.grid, p, 1.0) {
                return self.grid.center(c);
            }
        }
        // The walkable cell with the most room around it.
        let best = self.grid.free_cells().max_by(|a, b| {
            let ia = self.grid.index(*a).unwrap();
            let ib = self.grid.index(*b).unwrap();
            self.grid.clearance[ia].total_cmp(&self.grid.clearance[ib])
        });
        best.map(|c| self.grid.center(c))
            .unwrap_or(self.scene.bounds.center().with_y(self.scene.floor_height))
    }

    pub(super) fn finish(mut self) -> Option<Plan> {
        self.state();
        self.c.anchor_requests = std::mem::take(&mut self.anchors);
        let mut start = self.start.clone().unwrap();
        if !self.start_facing_given
            && let Some(plan::Step::Walk(w)) =
                self.steps.iter().find(|s| matches!(s, plan::Step::Walk(_)))
            && let Some(g) = w.goals.first()
        {
            start.facing = g.tangent;
        }
        Some(Plan {
            version: plan::PLAN_VERSION,
            scene: plan::SceneRef {
                name: self.scene.name.clone(),
                up: self.scene.up.axis.to_string(),
                floor_height: plan::round(self.scene.floor_height),
            },
            seed: self.seed,
            fps: 30,
            start,
            steps: std::mem::take(&mut self.steps),
        })
    }

    pub(super) fn statement(&mut self, s: &Statement) {
        let r = match &s.kind {
            StatementKind::Start { at, facing } => self.start_at(at, facing.as_ref(), s.span),
            StatementKind::WalkTo { target, via } => self.walk_to(target, via, s.span),
            StatementKind::Wait { duration } => self.wait(duration, s.span),
            StatementKind::Pose { at, keypoints, facing, hold } => {
                self.pose(at, keypoints, facing.as_ref(), hold.as_ref(), s.span)
            }
            StatementKind::Call { args, hold } => self.call(args, hold.as_ref(), s.span),
            _ => Ok(()),
        };
        if let Err(d) = r {
            self.error(d);
        }
    }

    // ---- start, wait -------------------------------------------------------------------------

    fn start_at(
        &mut self,
        at: &Target,
        facing: Option<&Target>,
        span: Span,
    ) -> Result<(), Diagnostic> {
        if !self.steps.is_empty() || self.state.is_some() {
            return Err(Diagnostic::error(codes::BAD_VALUE, "`start` comes before any motion")
                .at(span, "too late")
                .help("move `start at …` to the top of the script"));
        }
        let (pos, object) = match at {
            Target::Point(e) => (self.floor_point(e)?, None),
            Target::Name(n) => {
                let ctx = self.ctx();
                let o = eval::resolve_object(&ctx, &n.value, n.span, self.scene.bounds.center())
                    .map_err(|e| self.diagnostic(e))?;
                let c = self.scene.objects[o].aabb.center();
                (
                    surfaces::nearest_footprint_point(
                        self.scene,
                        o,
                        c.with_y(self.scene.floor_height),
                    ),
                    Some(o),
                )
            }
        };
        let cell =
            nav::search::nearest_free(self.grid, pos, if object.is_some() { 1.5 } else { 0.3 })
                .ok_or_else(|| {
                    Diagnostic::error(
                        codes::UNREACHABLE,
                        format!(
                            "the start {} is not walkable floor",
                            self.scene.describe_floor_point(pos)
                        ),
                    )
                    .at(at.span(), "inside furniture, too close to it, or off the floor")
                    .help(format!(
                        "start at least {:.2} m from furniture and walls, on the floor",
                        self.grid.config.body_radius
                    ))
                })?;
        // A point a few centimetres from a wall moves off it, as a walk's end does.
        let pos = if object.is_some() {
            self.grid.center(cell)
        } else {
            nav::search::standing_spot(self.grid, pos)
        };
        let mut dir = match facing {
            Some(f) => Some(self.direction(f, pos)?),
            None => object.map(|o| {
                (pos - surfaces::nearest_footprint_point(self.scene, o, pos))
                    .with_y(0.0)
                    .normalize_or(Vec3::Z)
            }),
        };
        self.start_facing_given = dir.is_some();
        let f = dir.get_or_insert(Vec3::Z).normalize_or(Vec3::Z);
        self.state = Some(State { pos, facing: f, current: None });
        self.start = Some(plan::Start { position: p3(pos), facing: p3(f) });
        Ok(())
    }

    fn wait(&mut self, q: &Quantity, span: Span) -> Result<(), Diagnostic> {
        let t = self.duration(q)?;
        let line = self.line(span);
        self.state();
        self.steps.push(plan::Step::Wait(plan::Wait { line, duration: plan::round(t) }));
        Ok(())
    }

    fn duration(&self, q: &Quantity) -> Result<f32, Diagnostic> {
        let (v, d) =
            quantity_value(q).map_err(|u| self.diagnostic(eval::bad_unit_name(q.span, &u)))?;
        if d != Dim::Time {
            return Err(bad_unit(q, Dim::Time, d));
        }
        if !(v.is_finite() && v >= 0.0) || v > 3600.0 {
            return Err(Diagnostic::error(
                codes::BAD_VALUE,
                "a duration is between 0 s and one hour",
            )
            .at(q.span, "out of range"));
        }
        Ok(v as f32)
    }

    // ---- points and directions -----------------------------------------------------------------

    /// A 2-vector literal → world floor point.
    fn floor_point(&self, e: &Expr) -> Result<Vec3, Diagnostic> {
        let ExprKind::Vector(parts) = &e.kind else {
            unreachable!("grammar: targets are points or names")
        };
        if parts.len() != 2 {
            return Err(Diagnostic::error(
                codes::TYPE_MISMATCH,
                "a floor point has two coordinates",
            )
            .at(e.span, "here")
            .help("write `(x, y)` in the scene file's horizontal coordinates, metres"));
        }
        let ctx = self.ctx();
        let env = Env::new(&ctx, Frame { here: Vec3::ZERO, forward: Vec3::Z });
        env.point(e).map_err(|err| self.diagnostic(err))
    }

    /// `facing X`: a name faces toward the object, a 2-vector is a direction in the scene's
    /// horizontal coordinates.
    fn direction(&self, t: &Target, from: Vec3) -> Result<Vec3, Diagnostic> {
        match t {
            Target::Point(e) => {
                let ExprKind::Vector(parts) = &e.kind else { unreachable!() };
                if parts.len() != 2 {
                    return Err(Diagnostic::error(
                        codes::TYPE_MISMATCH,
                        "a facing direction has two coordinates",
                    )
                    .at(e.span, "here"));
                }
                let ctx = self.ctx();
                let env = Env::new(&ctx, Frame { here: Vec3::ZERO, forward: Vec3::Z });
                let a = env
                    .number(&parts[0], Dim::Scalar)
                    .or_else(|_| env.number(&parts[0], Dim::Length))
                    .map_err(|e| self.diagnostic(e))?;
                let b = env
                    .number(&parts[1], Dim::Scalar)
                    .or_else(|_| env.number(&parts[1], Dim::Length))
                    .map_err(|e| self.diagnostic(e))?;
                let d = self.scene.floor_direction(a as f32, b as f32);
                if d.length() < 1e-6 || !d.is_finite() {
                    return Err(Diagnostic::error(codes::BAD_VALUE, "a direction cannot be zero")
                        .at(e.span, "here"));
                }
                Ok(d.normalize())
            }
            Target::Name(n) => {
                let ctx = self.ctx();
                let o = eval::resolve_object(&ctx, &n.value, n.span, from)
                    .map_err(|e| self.diagnostic(e))?;
                let p = surfaces::nearest_footprint_point(self.scene, o, from);
                let mut d = (p - from).with_y(0.0);
                if d.length() < 1e-3 {
                    d = (self.scene.objects[o].aabb.center() - from).with_y(0.0);
                }
                Ok(d.normalize_or(Vec3::Z))
            }
        }
    }

    // ---- walking -----------------------------------------------------------------------------

    fn walk_to(&mut self, target: &Target, via: &[Target], span: Span) -> Result<(), Diagnostic> {
        self.state();
        let (dest, label) = match target {
            Target::Point(e) => {
                let p = self.floor_point(e)?;
                (Destination::Point(p), self.scene.describe_floor_point(p))
            }
            Target::Name(n) => {
                let objects = self.object_candidates(n)?;
                let label = if objects.len() == 1 {
                    format!("`{}`", self.scene.objects[objects[0]].instance)
                } else {
                    format!("any `{}`", n.value)
                };
                (Destination::NearObjects { objects, reach: REACH }, label)
            }
        };
        let mut via_points = Vec::new();
        for v in via {
            via_points.push(match v {
                Target::Point(e) => self.floor_point(e)?,
                Target::Name(n) => {
                    let here = self.state().pos;
                    let ctx = self.ctx();
                    let o = eval::resolve_object(&ctx, &n.value, n.span, here)
                        .map_err(|e| self.diagnostic(e))?;
                    let p = surfaces::nearest_footprint_point(self.scene, o, here);
                    nav::search::nearest_free(self.grid, p, 1.5)
                        .map(|c| self.grid.center(c))
                        .unwrap_or(p)
                }
            });
        }
        let mut spans: Vec<Span> = via.iter().map(|v| v.span()).collect();
        spans.push(target.span());
        let labels: Vec<String> = via_points
            .iter()
            .map(|p| self.scene.describe_floor_point(*p))
            .chain(std::iter::once(label))
            .collect();
        let walk = self.plan_walk(&via_points, &dest, &spans, &labels, span)?;
        let line = self.line(span);
        self.push_walk(walk, line);
        Ok(())
    }

    /// The instances a name stands for (one for an instance name).
    fn object_candidates(&self, n: &Spanned<String>) -> Result<Vec<usize>, Diagnostic> {
        match self.c.aliases.resolve(self.scene, &n.value) {
            Resolution::Instance(i) => Ok(vec![i]),
            Resolution::Category(v) => Ok(v),
            Resolution::Ambiguous(v) => {
                Err(self.diagnostic(eval::ambiguous_error(self.scene, &n.value, n.span, &v)))
            }
            Resolution::Unknown => Err(self.diagnostic(eval::unknown_object_error(
                self.scene,
                &self.c.aliases,
                &n.value,
                n.span,
            ))),
        }
    }

    fn plan_walk(
        &mut self,
        via: &[Vec3],
        dest: &Destination,
        spans: &[Span],
        labels: &[String],
        stmt: Span,
    ) -> Result<nav::Walk, Diagnostic> {
        let from = self.state().pos;
        let scene = self.scene;
        let facing = |end: Vec3, reached: Option<usize>| {
            reached.map(|o| {
                (surfaces::nearest_footprint_point(scene, o, end) - end)
                    .with_y(0.0)
                    .normalize_or(Vec3::Z)
            })
        };
        nav::plan_walk(self.grid, self.scene, from, via, dest, facing).map_err(|(leg, e)| {
            let span = spans.get(leg).copied().unwrap_or(stmt);
            let to = labels.get(leg).cloned().unwrap_or_default();
            let start = if leg == 0 {
                self.scene.describe_floor_point(from)
            } else {
                labels[leg - 1].clone()
            };
            self.nav_error(e, span, &start, &to)
        })
    }

    fn nav_error(&self, e: NavError, span: Span, from: &str, to: &str) -> Diagnostic {
        let r = self.grid.config.body_radius;
        match e {
            NavError::StartBlocked { at } => Diagnostic::error(codes::UNREACHABLE, format!("no walkable floor around the body at {}", self.scene.describe_floor_point(at)))
                .at(span, "cannot walk from there")
                .help("`start at` a free floor point, or walk out of the furniture first"),
            NavError::DestinationBlocked { at, blocker } => {
                let what = blocker.map(|b| format!(" (`{}` is there)", self.scene.objects[b].instance)).unwrap_or_default();
                Diagnostic::error(codes::UNREACHABLE, format!("{to} is not walkable{what}"))
                    .at(span, format!("no free floor near {}", self.scene.describe_floor_point(at)))
                    .help(format!("walk to a point on the floor at least {r:.2} m from furniture and walls"))
            }
            NavError::NoPath { .. } => Diagnostic::error(codes::UNREACHABLE, format!("no obstacle-free path from {from} to {to}"))
                .at(span, "unreachable")
                .help(format!("the target is closed off for a body {:.2} m wide; `choreo scene` shows the walkable floor", 2.0 * r)),
        }
    }

    fn push_walk(&mut self, w: nav::Walk, line: usize) {
        let target = w.reached;
        self.push_walk_to(w, line, target);
    }

    fn push_walk_to(&mut self, w: nav::Walk, line: usize, target: Option<usize>) {
        let facing = w.route.goals.last().map(|g| g.tangent).unwrap_or(Vec3::Z);
        let from = w.route.points.first().copied().unwrap_or(w.end);
        let state = self.state.as_mut().unwrap();
        state.pos = w.end;
        state.facing = facing;
        state.current = w.reached;
        if w.route.length < 0.05 {
            return;
        }
        self.steps.push(plan::Step::Walk(plan::Walk {
            line,
            target: target.map(|o| self.scene.objects[o].instance.clone()),
            from: p3(from),
            to: p3(w.end),
            facing: p3(facing),
            length: plan::round(w.route.length),
            path: w.route.points.iter().map(|p| p3(*p)).collect(),
            goals: w
                .route
                .goals
                .iter()
                .map(|g| plan::Goal { position: p3(g.position), tangent: p3(g.tangent) })
                .collect(),
        }));
    }

    /// Where an action on `objects` happens: the current object if it is one of them and the
    /// body is at it; otherwise the nearest reachable one, arrived at by a walk.
    fn approach(
        &mut self,
        objects: &[usize],
        span: Span,
        name: &str,
    ) -> Result<Approach, Diagnostic> {
        let st = self.state();
        let (pos, current) = (st.pos, st.current);
        if let Some(c) = current.filter(|c| objects.contains(c))
            && self.scene.distance_to_object(c, pos) <= REACH + APPROACH_MIN
        {
            return Ok(Approach { object: Some(c), at: pos });
        }
        let label = if objects.len() == 1 {
            format!("`{}`", self.scene.objects[objects[0]].instance)
        } else {
            format!("any `{name}`")
        };
        let walk = self.plan_walk(
            &[],
            &Destination::NearObjects { objects: objects.to_vec(), reach: REACH },
            &[span],
            &[label],
            span,
        )?;
        Ok(Approach { object: walk.reached, at: walk.end })
    }

    // ---- actions -----------------------------------------------------------------------------

    fn call(
        &mut self,
        args: &[CallArg],
        hold: Option<&Quantity>,
        span: Span,
    ) -> Result<(), Diagnostic> {
        let actions = std::mem::take(&mut self.c.actions);
        let result = self.call_with(&actions, args, hold, span);
        self.c.actions = actions;
        result
    }

    fn call_with(
        &mut self,
        actions: &[ActionDef],
        args: &[CallArg],
        hold: Option<&Quantity>,
        span: Span,
    ) -> Result<(), Diagnostic> {
        let Some((def, m)) =
            actions.iter().rev().find_map(|d| actions::match_call(d, args).map(|m| (d, m)))
        else {
            return Err(self.no_action(actions, args, span));
        };
        let name = actions::action_name(def);
        self.state();
        // Bind the parameters. The first object parameter is where the action happens; when it
        // is a category, the nearest instance on which the action can be done is taken.
        let mut vars: Vec<(String, Value)> = Vec::new();
        let mut place: Option<(String, Vec<usize>, Span)> = None;
        let mut lengths: Vec<Span> = Vec::new();
        for (pname, ty, binding) in &m.bindings {
            let arg = match binding {
                Binding::Given(a) | Binding::Default(a) => Some(*a),
                Binding::Missing => None,
            };
            let value = match (*ty, arg) {
                ("object", Some(CallArg::Word(w))) => {
                    let objects = self.object_candidates(w)?;
                    if place.is_none() {
                        place = Some((pname.value.clone(), objects, w.span));
                        continue;
                    }
                    let ctx = self.ctx();
                    let near = self.state.as_ref().unwrap().pos;
                    Value::Obj(
                        eval::resolve_object(&ctx, &w.value, w.span, near)
                            .map_err(|e| self.diagnostic(e))?,
                    )
                }
                ("object", None) => {
                    let Some(cur) = self.state().current else {
                        return Err(Diagnostic::error(
                            codes::NO_CURRENT_OBJECT,
                            format!("`{name}` needs an object, and none was walked to"),
                        )
                        .at(span, format!("which object should `{}` use?", pname.value))
                        .help(format!(
                            "name it (see `{}`) or `walk_to` an object first",
                            actions::signature(def)
                        )));
                    };
                    if place.is_none() {
                        place = Some((pname.value.clone(), vec![cur], span));
                        continue;
                    }
                    Value::Obj(cur)
                }
                ("length" | "duration" | "angle" | "number", Some(CallArg::Quantity(q))) => {
                    let want = match *ty {
                        "length" => Dim::Length,
                        "duration" => Dim::Time,
                        "angle" => Dim::Angle,
                        _ => Dim::Scalar,
                    };
                    let (v, d) = quantity_value(q)
                        .map_err(|u| self.diagnostic(eval::bad_unit_name(q.span, &u)))?;
                    if d != want {
                        return Err(bad_unit(q, want, d));
                    }
                    if !v.is_finite() {
                        return Err(Diagnostic::error(codes::BAD_VALUE, "not a finite number")
                            .at(q.span, "here"));
                    }
                    if want == Dim::Length {
                        lengths.push(q.span);
                    }
                    Value::Num(v, d)
                }
                ("hand" | "word", Some(CallArg::Word(w))) => Value::Str(w.value.clone()),
                (_, Some(a)) => {
                    return Err(Diagnostic::error(
                        codes::TYPE_MISMATCH,
                        format!("`{}` expects {ty}", pname.value),
                    )
                    .at(a.span(), "this does not fit"));
                }
                (_, None) => continue,
            };
            vars.push((pname.value.clone(), value));
        }
        let hold = match hold {
            Some(q) => Some(self.duration(q)?),
            None => None,
        };
        let start_pos = self.state.as_ref().unwrap().pos;
        let Some((param, mut candidates, word_span)) = place else {
            let act = self.attempt(def, &name, &vars, None, start_pos, span, &lengths)?;
            return self.finish_act(
                span,
                name,
                None,
                act.frame,
                act.keypoints,
                hold.unwrap_or(act.hold),
                start_pos,
            );
        };
        let several = candidates.len() > 1;
        let mut first_error: Option<Diagnostic> = None;
        let mut tried = 0;
        while !candidates.is_empty() && tried < 6 {
            tried += 1;
            let approach = match self.approach(
                &candidates,
                word_span,
                self.c.sources.slice(word_span).to_string().as_str(),
            ) {
                Ok(a) => a,
                Err(d) => {
                    first_error.get_or_insert(d);
                    break;
                }
            };
            let object = approach.object.unwrap_or(candidates[0]);
            let mut vars = vars.clone();
            vars.push((param.clone(), Value::Obj(object)));
            match self.attempt(
                def,
                &name,
                &vars,
                Some((object, approach.at)),
                start_pos,
                span,
                &lengths,
            ) {
                Ok(act) => {
                    return self.finish_act(
                        span,
                        name,
                        Some(object),
                        act.frame,
                        act.keypoints,
                        hold.unwrap_or(act.hold),
                        start_pos,
                    );
                }
                Err(d) => {
                    first_error.get_or_insert(d);
                    candidates.retain(|c| *c != object);
                    // The body's current object was one of the candidates and failed: later
                    // tries walk to the others.
                    if let Some(st) = self.state.as_mut()
                        && st.current == Some(object)
                    {
                        st.current = None;
                    }
                }
            }
        }
        let mut d = first_error.expect("at least one attempt");
        if several && tried > 1 {
            d = d.note(format!(
                "the {tried} nearest matching objects were tried; none allows `{name}`"
            ));
        }
        Err(d)
    }

    /// Evaluate an action body at a place and check its keypoints against the body.
    #[allow(clippy::too_many_arguments)]
    fn attempt(
        &self,
        def: &ActionDef,
        name: &str,
        vars: &[(String, Value)],
        place: Option<(usize, Vec3)>,
        start_pos: Vec3,
        span: Span,
        lengths: &[Span],
    ) -> Result<Attempt, Diagnostic> {
        let start_facing = self.state.as_ref().map(|s| s.facing).unwrap_or(Vec3::Z);
        let (at, forward) = match place {
            Some((o, at)) => {
                let d = (surfaces::nearest_footprint_point(self.scene, o, at) - at).with_y(0.0);
                (at, if d.length() > 1e-3 { d.normalize() } else { start_facing })
            }
            None => (start_pos, start_facing),
        };
        let ctx = Ctx { current: place.map(|p| p.0).or(ctx_current(&self.state)), ..self.ctx() };
        let mut env = Env::new(&ctx, Frame { here: at, forward });
        env.vars.extend(vars.iter().cloned());
        let mut out = BodyOut::default();
        match exec(&mut env, &def.body, &mut out) {
            Ok(()) => {}
            Err(Failure::Eval(e)) => return Err(self.action_diagnostic(e, span, name)),
            Err(Failure::Require { condition, message, help }) => {
                let mut d = Diagnostic::error(codes::REQUIREMENT, message)
                    .at(span, format!("this `{name}` cannot be done here"))
                    .also(condition, format!("required by `action {name}`"));
                d.help = help;
                return Err(d);
            }
        }
        let frame = env.frame;
        let keypoints: BTreeMap<String, Vec3> =
            out.keypoints.iter().map(|(k, (v, _))| (k.clone(), *v)).collect();
        if let Some(v) = checks::check_keypoints(&keypoints, self.scene.floor_height, &self.body)
            .into_iter()
            .next()
        {
            let mut d = Diagnostic::error(v.code, v.message)
                .at(span, format!("asks for an impossible `{}`", v.joint))
                .help(v.help);
            for l in lengths {
                d = d.also(*l, "asked here");
            }
            if let Some((_, s)) = out.keypoints.get(&v.joint) {
                d = d.also(*s, format!("`{}` placed here, in `action {name}`", v.joint));
            }
            return Err(d);
        }
        Ok(Attempt { frame, keypoints, hold: out.hold.map(|h| h as f32).unwrap_or(DEFAULT_HOLD) })
    }

    fn no_action(&self, actions: &[ActionDef], args: &[CallArg], span: Span) -> Diagnostic {
        let first = match args.first() {
            Some(CallArg::Word(w)) => w.value.clone(),
            _ => String::new(),
        };
        let same: Vec<String> = actions
            .iter()
            .filter(|a| actions::action_name(a).split(' ').next() == Some(first.as_str()))
            .map(actions::signature)
            .collect();
        let text = self.c.sources.slice(span).trim().to_string();
        let mut d = Diagnostic::error(codes::UNKNOWN_ACTION, format!("no action matches `{text}`"))
            .at(span, "unknown action");
        if !same.is_empty() {
            let mut same = same;
            same.dedup();
            d = d.help(format!("`{first}` is written: {}", same.join("  |  ")));
        } else {
            let mut names: Vec<String> = actions
                .iter()
                .map(|a| actions::action_name(a).split(' ').next().unwrap_or("").to_string())
                .collect();
            names.extend(
                ["walk_to", "start", "wait", "pose", "seed", "scene", "use", "alias"]
                    .map(String::from),
            );
            names.sort();
            names.dedup();
            d = d.help(match did_you_mean(&first, names.iter().map(|s| s.as_str())) {
                Some(s) => format!("did you mean `{s}`? statements: {}", names.join(", ")),
                None => format!("statements: {}", names.join(", ")),
            });
        }
        d
    }

    #[allow(clippy::too_many_arguments)]
    fn finish_act(
        &mut self,
        span: Span,
        action: String,
        object: Option<usize>,
        frame: Frame,
        keypoints: BTreeMap<String, Vec3>,
        hold: f32,
        start_pos: Vec3,
    ) -> Result<(), Diagnostic> {
        let line = self.line(span);
        let here = frame.here;
        if here.with_y(0.0).distance(start_pos.with_y(0.0)) > APPROACH_MIN {
            let label =
                format!("the place to `{action}` at {}", self.scene.describe_floor_point(here));
            let walk = self.plan_walk(
                &[],
                &Destination::Around(here, ACTION_SNAP),
                &[span],
                &[label],
                span,
            )?;
            self.push_walk_to(walk, line, object);
        }
        if let Some(o) = object {
            self.state.as_mut().unwrap().current = Some(o);
        }
        let st = self.state.as_mut().unwrap();
        st.pos = here;
        st.facing = frame.forward;
        self.anchors.push(super::AnchorRequest::new(
            self.steps.len(),
            &action,
            &keypoints,
            here,
            frame.forward,
            self.scene.floor_height,
            span,
        ));
        self.steps.push(plan::Step::Act(plan::Act {
            line,
            action,
            object: object.map(|o| self.scene.objects[o].instance.clone()),
            stand: p3(here),
            facing: p3(frame.forward),
            keypoints: keypoints.into_iter().map(|(k, v)| (k, p3(v))).collect(),
            hold: plan::round(hold),
            anchor: None,
        }));
        Ok(())
    }

    // ---- pose --------------------------------------------------------------------------------

    fn pose(
        &mut self,
        at: &Target,
        kps: &[Keypoint],
        facing: Option<&Target>,
        hold: Option<&Quantity>,
        span: Span,
    ) -> Result<(), Diagnostic> {
        self.state();
        let (object, here) = match at {
            Target::Point(e) => (None, self.floor_point(e)?),
            Target::Name(n) => {
                let objects = self.object_candidates(n)?;
                let a = self.approach(&objects, n.span, &n.value)?;
                (a.object, a.at)
            }
        };
        let forward = match (facing, object) {
            (Some(f), _) => self.direction(f, here)?,
            (None, Some(o)) => (surfaces::nearest_footprint_point(self.scene, o, here) - here)
                .with_y(0.0)
                .normalize_or(self.state().facing),
            (None, None) => self.state().facing,
        };
        let frame = Frame { here, forward };
        let mut values: BTreeMap<String, (Vec3, Span)> = BTreeMap::new();
        let mut errors = Vec::new();
        {
            let ctx = self.ctx();
            let env = Env::new(&ctx, frame);
            for k in kps {
                if joint_index(&k.joint.value).is_none() {
                    errors.push(unknown_joint(&k.joint));
                    continue;
                }
                match env.point(&k.value) {
                    Ok(p) => {
                        values.insert(k.joint.value.clone(), (p, k.span));
                    }
                    Err(e) => errors.push(self.diagnostic(e)),
                }
            }
        }
        self.c.diags.extend(errors);
        if values.len() != kps.len() {
            return Ok(()); // errors already reported
        }
        let hold = match hold {
            Some(q) => self.duration(q)?,
            None => DEFAULT_HOLD,
        };
        let plain: BTreeMap<String, Vec3> = values.iter().map(|(k, v)| (k.clone(), v.0)).collect();
        if let Some(v) =
            checks::check_keypoints(&plain, self.scene.floor_height, &self.body).into_iter().next()
        {
            let at = values.get(&v.joint).map(|x| x.1).unwrap_or(span);
            return Err(Diagnostic::error(v.code, v.message)
                .at(at, "no human can take this")
                .also(span, "in this pose")
                .help(v.help));
        }
        let start = self.state().pos;
        self.finish_act(span, "pose".into(), object, frame, plain, hold, start)
    }
}

fn bad_unit(q: &Quantity, want: Dim, got: Dim) -> Diagnostic {
    let text = format!("{}{}", q.value, q.unit.as_deref().unwrap_or(""));
    Diagnostic::error(
        codes::BAD_UNIT,
        format!("expected {}, found {} `{text}`", want.noun(), got.noun()),
    )
    .at(q.span, format!("this is {}", got.noun()))
    .help(format!("write {} with a unit: {}", want.noun(), want.units()))
}
