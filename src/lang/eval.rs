//! Expression evaluation for action bodies and pose blocks: values, units, the standing frame
//! and the object queries the standard library is written against.

use super::ast::{BinOp, Expr, ExprKind, UnOp};
use super::diagnostic::{codes, did_you_mean};
use super::names::{Aliases, Resolution};
use super::source::Span;
use super::value::{Dim, Value, quantity_value};
use crate::body::dimensions::Dimensions;
use crate::scene::{Scene, surfaces};
use glam::Vec3;
use std::collections::HashMap;

/// An evaluation failure, located at the expression that failed.
#[derive(Clone, Debug)]
pub struct EvalError {
    pub code: &'static str,
    pub message: String,
    pub label: String,
    pub span: Span,
    pub help: Option<String>,
}

impl EvalError {
    pub fn new(
        code: &'static str,
        span: Span,
        message: impl Into<String>,
        label: impl Into<String>,
    ) -> Self {
        EvalError { code, message: message.into(), label: label.into(), span, help: None }
    }

    pub fn help(mut self, h: impl Into<String>) -> Self {
        self.help = Some(h.into());
        self
    }
}

pub type EResult<T> = Result<T, EvalError>;

/// What evaluation can see of the world.
pub struct Ctx<'a> {
    pub scene: &'a Scene,
    pub aliases: &'a Aliases,
    pub body: &'a Dimensions,
    /// The object walked to last, preferred when a category names it.
    pub current: Option<usize>,
    /// Seat searches are the costliest query and a body asks several things of one seat.
    pub seats: &'a SeatCache,
}

/// Seats by object and approach point (to the centimetre).
#[derive(Default)]
pub struct SeatCache(std::cell::RefCell<HashMap<(usize, i32, i32), Option<surfaces::Seat>>>);

impl SeatCache {
    pub fn get(&self, scene: &Scene, object: usize, from: Vec3) -> Option<surfaces::Seat> {
        let key = (object, (from.x * 100.0).round() as i32, (from.z * 100.0).round() as i32);
        self.0
            .borrow_mut()
            .entry(key)
            .or_insert_with(|| surfaces::seat(scene, object, from))
            .clone()
    }
}

/// The standing frame: `here` on the floor, `forward` horizontal; right = forward × up.
#[derive(Clone, Copy, Debug)]
pub struct Frame {
    pub here: Vec3,
    pub forward: Vec3,
}

impl Frame {
    pub fn right(&self) -> Vec3 {
        self.forward.cross(Vec3::Y)
    }

    /// A (right, up, forward) offset → world vector.
    pub fn local(&self, v: Vec3) -> Vec3 {
        self.right() * v.x + Vec3::Y * v.y + self.forward * v.z
    }
}

pub struct Env<'a, 'c> {
    pub ctx: &'c Ctx<'a>,
    pub vars: HashMap<String, Value>,
    pub frame: Frame,
}

/// Resolve an object name to one instance: a named instance, the current object if the
/// category names it, otherwise the instance nearest to `near`.
pub fn resolve_object(ctx: &Ctx, word: &str, span: Span, near: Vec3) -> EResult<usize> {
    match ctx.aliases.resolve(ctx.scene, word) {
        Resolution::Instance(i) => Ok(i),
        Resolution::Category(list) => {
            if let Some(c) = ctx.current.filter(|c| list.contains(c)) {
                return Ok(c);
            }
            Ok(*list
                .iter()
                .min_by(|a, b| {
                    ctx.scene
                        .distance_to_object(**a, near)
                        .total_cmp(&ctx.scene.distance_to_object(**b, near))
                })
                .expect("a category resolution has instances"))
        }
        Resolution::Ambiguous(list) => Err(ambiguous_error(ctx.scene, word, span, &list)),
        Resolution::Unknown => Err(unknown_object_error(ctx.scene, ctx.aliases, word, span)),
    }
}

pub fn ambiguous_error(scene: &Scene, word: &str, span: Span, list: &[usize]) -> EvalError {
    let names: Vec<&str> =
        list.iter().take(8).map(|&i| scene.objects[i].instance.as_str()).collect();
    let more = if list.len() > 8 { format!(" and {} more", list.len() - 8) } else { String::new() };
    EvalError::new(
        codes::AMBIGUOUS_NAME,
        span,
        format!("`{word}` names {} objects", list.len()),
        "ambiguous",
    )
    .help(format!(
        "write the full instance name: {}{more}; or a category (`{}`) to take the nearest",
        names.join(", "),
        scene.objects[list[0]].category
    ))
}

pub fn unknown_object_error(scene: &Scene, aliases: &Aliases, word: &str, span: Span) -> EvalError {
    let cats = scene.categories();
    let mut candidates: Vec<&str> = cats.iter().map(|s| s.as_str()).collect();
    candidates.extend(aliases.names());
    candidates.extend(scene.objects.iter().map(|o| o.instance.as_str()));
    let suggestion = did_you_mean(word, candidates);
    let mut help = match &suggestion {
        Some(s) => format!("did you mean `{s}`? "),
        None => String::new(),
    };
    help.push_str(&format!("this scene has: {}", cats.join(", ")));
    EvalError::new(
        codes::UNKNOWN_OBJECT,
        span,
        format!("no object `{word}` in the scene"),
        "not found in the scene",
    )
    .help(help)
}

fn type_error(span: Span, expected: &str, got: &Value) -> EvalError {
    let code = match got {
        Value::Num(..) => codes::BAD_UNIT,
        _ => codes::TYPE_MISMATCH,
    };
    EvalError::new(
        code,
        span,
        format!("expected {expected}, found {}", got.kind()),
        format!("this is {}", got.kind()),
    )
}

impl<'a, 'c> Env<'a, 'c> {
    pub fn new(ctx: &'c Ctx<'a>, frame: Frame) -> Self {
        Env { ctx, vars: HashMap::new(), frame }
    }

    pub fn floor(&self) -> f32 {
        self.ctx.scene.floor_height
    }

    pub fn eval(&self, e: &Expr) -> EResult<Value> {
        match &e.kind {
            ExprKind::Quantity(q) => {
                let (v, d) = quantity_value(q).map_err(|u| bad_unit_name(q.span, &u))?;
                Ok(Value::Num(v, d))
            }
            ExprKind::Str(s) => Ok(Value::Str(s.clone())),
            ExprKind::Ident(name) => self.ident(name, e.span),
            ExprKind::Vector(parts) => self.vector(parts, e.span),
            ExprKind::Unary(op, x) => {
                let v = self.eval(x)?;
                match (op, v) {
                    (UnOp::Neg, Value::Num(n, d)) => Ok(Value::Num(-n, d)),
                    (UnOp::Neg, Value::Vec(v)) => Ok(Value::Vec(-v)),
                    (UnOp::Not, Value::Bool(b)) => Ok(Value::Bool(!b)),
                    (UnOp::Neg, v) => Err(type_error(x.span, "a number or a point", &v)),
                    (UnOp::Not, v) => Err(type_error(x.span, "a condition", &v)),
                }
            }
            ExprKind::Binary(op, a, b) => self.binary(*op, a, b, e.span),
            ExprKind::Call(name, args) => self.call(&name.value, name.span, args, e.span),
            ExprKind::Member(obj, name, args) => {
                self.member(obj, &name.value, name.span, args.as_deref(), e.span)
            }
        }
    }

    fn ident(&self, name: &str, span: Span) -> EResult<Value> {
        if let Some(v) = self.vars.get(name) {
            return Ok(v.clone());
        }
        let f = self.frame;
        Ok(match name {
            "here" => Value::Vec(f.here),
            "forward" => Value::Vec(f.forward),
            "back" => Value::Vec(-f.forward),
            "right" => Value::Vec(f.right()),
            "left" => Value::Vec(-f.right()),
            "up" => Value::Vec(Vec3::Y),
            "down" => Value::Vec(-Vec3::Y),
            "body" => Value::Body,
            "true" => Value::Bool(true),
            "false" => Value::Bool(false),
            _ => Value::Obj(resolve_object(self.ctx, name, span, f.here)?),
        })
    }

    /// `(a, b)`: a floor point in the scene file's horizontal coordinates.
    /// `(r, u, f)`: an offset in the standing frame.
    fn vector(&self, parts: &[Expr], span: Span) -> EResult<Value> {
        let mut xs = Vec::with_capacity(3);
        for p in parts {
            match self.eval(p)? {
                Value::Num(n, Dim::Scalar | Dim::Length) if n.is_finite() => xs.push(n as f32),
                Value::Num(n, _) if !n.is_finite() => {
                    return Err(EvalError::new(
                        codes::BAD_VALUE,
                        p.span,
                        "a coordinate is not a finite number",
                        "here",
                    ));
                }
                v => return Err(type_error(p.span, "a length (m) for a coordinate", &v)),
            }
        }
        Ok(Value::Vec(match xs.len() {
            2 => self.ctx.scene.floor_point(xs[0], xs[1]),
            3 => self.frame.local(Vec3::new(xs[0], xs[1], xs[2])),
            _ => {
                return Err(EvalError::new(
                    codes::TYPE_MISMATCH,
                    span,
                    "a point has 2 or 3 coordinates",
                    "here",
                ));
            }
        }))
    }

    fn binary(&self, op: BinOp, a: &Expr, b: &Expr, span: Span) -> EResult<Value> {
        if matches!(op, BinOp::And | BinOp::Or) {
            let x = self.bool(a)?;
            // Short-circuit, so `has_seat and seat_height > …` is safe.
            return Ok(Value::Bool(match op {
                BinOp::And => x && self.bool(b)?,
                _ => x || self.bool(b)?,
            }));
        }
        let x = self.eval(a)?;
        let y = self.eval(b)?;
        use BinOp::*;
        use Value::*;
        let mismatch = |what: &str| {
            EvalError::new(
                codes::BAD_UNIT,
                span,
                format!("cannot {what} {} and {}", x.kind(), y.kind()),
                "here",
            )
            .help("lengths need a unit (`0.3m`); a plain number only scales")
        };
        Ok(match (op, &x, &y) {
            (Add, Num(p, d), Num(q, e)) if d == e => Num(p + q, *d),
            (Sub, Num(p, d), Num(q, e)) if d == e => Num(p - q, *d),
            (Add, Vec(p), Vec(q)) => Vec(*p + *q),
            (Sub, Vec(p), Vec(q)) => Vec(*p - *q),
            (Mul, Num(p, d), Num(q, e)) => {
                Num(p * q, mul_dim(*d, *e).ok_or_else(|| mismatch("multiply"))?)
            }
            (Div, Num(p, d), Num(q, e)) => {
                if *q == 0.0 {
                    return Err(EvalError::new(
                        codes::BAD_VALUE,
                        b.span,
                        "division by zero",
                        "this is zero",
                    ));
                }
                Num(p / q, div_dim(*d, *e).ok_or_else(|| mismatch("divide"))?)
            }
            (Mul, Vec(v), Num(n, Dim::Scalar | Dim::Length))
            | (Mul, Num(n, Dim::Scalar | Dim::Length), Vec(v)) => Vec(*v * *n as f32),
            (Div, Vec(v), Num(n, Dim::Scalar)) if *n != 0.0 => Vec(*v / *n as f32),
            (Lt | Le | Gt | Ge, Num(p, d), Num(q, e)) if d == e => Bool(match op {
                Lt => p < q,
                Le => p <= q,
                Gt => p > q,
                _ => p >= q,
            }),
            (Eq, Num(p, d), Num(q, e)) if d == e => Bool(p == q),
            (Ne, Num(p, d), Num(q, e)) if d == e => Bool(p != q),
            (Eq, Str(p), Str(q)) => Bool(p == q),
            (Ne, Str(p), Str(q)) => Bool(p != q),
            (Eq, Bool(p), Bool(q)) => Bool(p == q),
            (Ne, Bool(p), Bool(q)) => Bool(p != q),
            (Eq, Obj(p), Obj(q)) => Bool(p == q),
            (Ne, Obj(p), Obj(q)) => Bool(p != q),
            (Add | Sub, Obj(_), _) | (Add | Sub, _, Obj(_)) => {
                return Err(EvalError::new(
                    codes::TYPE_MISMATCH,
                    span,
                    "an object is not a point",
                    "here",
                )
                .help("use one of its points: `.center`, `.top`, `.front`, `.seat`"));
            }
            (Add, ..) => return Err(mismatch("add")),
            (Sub, ..) => return Err(mismatch("subtract")),
            (Mul, ..) => return Err(mismatch("multiply")),
            (Div, ..) => return Err(mismatch("divide")),
            _ => return Err(mismatch("compare")),
        })
    }

    pub fn bool(&self, e: &Expr) -> EResult<bool> {
        match self.eval(e)? {
            Value::Bool(b) => Ok(b),
            v => Err(type_error(e.span, "a condition", &v)),
        }
    }

    pub fn point(&self, e: &Expr) -> EResult<Vec3> {
        match self.eval(e)? {
            Value::Vec(v) => Ok(v),
            Value::Obj(_) => Err(EvalError::new(
                codes::TYPE_MISMATCH,
                e.span,
                "expected a point, found an object",
                "an object",
            )
            .help("use one of its points: `.center`, `.top`, `.front`, `.seat`")),
            v => Err(type_error(e.span, "a point", &v)),
        }
    }

    pub fn number(&self, e: &Expr, dim: Dim) -> EResult<f64> {
        match self.eval(e)? {
            Value::Num(n, d) if d == dim => Ok(n),
            v => Err(type_error(e.span, &format!("{} ({})", dim.noun(), dim.units()), &v)),
        }
    }

    fn call(&self, name: &str, name_span: Span, args: &[Expr], span: Span) -> EResult<Value> {
        let arity = |n: usize| {
            if args.len() != n {
                Err(EvalError::new(
                    codes::TYPE_MISMATCH,
                    span,
                    format!("`{name}` takes {n} argument{}", if n == 1 { "" } else { "s" }),
                    "here",
                ))
            } else {
                Ok(())
            }
        };
        let floor = self.floor();
        let here = self.frame.here;
        Ok(match name {
            "on_floor" => {
                arity(1)?;
                let p = self.point(&args[0])?;
                Value::Vec(Vec3::new(p.x, floor, p.z))
            }
            "at_height" => {
                arity(2)?;
                let p = self.point(&args[0])?;
                let h = self.number(&args[1], Dim::Length)?;
                Value::Vec(Vec3::new(p.x, floor + h as f32, p.z))
            }
            "distance" | "horizontal_distance" => {
                arity(2)?;
                let (a, b) = (self.point(&args[0])?, self.point(&args[1])?);
                let d =
                    if name == "distance" { a.distance(b) } else { (a - b).with_y(0.0).length() };
                Value::Num(d as f64, Dim::Length)
            }
            "toward" | "away_from" => {
                arity(1)?;
                let p = self.point_or_object(&args[0])?;
                let d = (p - here).with_y(0.0);
                if d.length() < 1e-4 {
                    return Err(EvalError::new(
                        codes::BAD_VALUE,
                        args[0].span,
                        "the point is where the body stands, so it gives no direction",
                        "here",
                    ));
                }
                let d = d.normalize();
                Value::Vec(if name == "toward" { d } else { -d })
            }
            "normalize" | "horizontal" => {
                arity(1)?;
                let v = self.point(&args[0])?;
                let v = if name == "horizontal" { v.with_y(0.0) } else { v };
                Value::Vec(if name == "normalize" { v.normalize_or_zero() } else { v })
            }
            "min" | "max" => {
                arity(2)?;
                match (self.eval(&args[0])?, self.eval(&args[1])?) {
                    (Value::Num(a, d), Value::Num(b, e)) if d == e => {
                        Value::Num(if name == "min" { a.min(b) } else { a.max(b) }, d)
                    }
                    (a, _) => return Err(type_error(span, "two numbers of the same unit", &a)),
                }
            }
            "clamp" => {
                arity(3)?;
                match (self.eval(&args[0])?, self.eval(&args[1])?, self.eval(&args[2])?) {
                    (Value::Num(x, d), Value::Num(lo, e), Value::Num(hi, f))
                        if d == e && e == f =>
                    {
                        Value::Num(x.max(lo).min(hi), d)
                    }
                    (a, _, _) => {
                        return Err(type_error(span, "three numbers of the same unit", &a));
                    }
                }
            }
            "abs" => {
                arity(1)?;
                match self.eval(&args[0])? {
                    Value::Num(x, d) => Value::Num(x.abs(), d),
                    v => return Err(type_error(args[0].span, "a number", &v)),
                }
            }
            "lerp" => {
                arity(3)?;
                let (a, b) = (self.point(&args[0])?, self.point(&args[1])?);
                let t = self.number(&args[2], Dim::Scalar)?;
                Value::Vec(a.lerp(b, t as f32))
            }
            _ => {
                let known = [
                    "on_floor",
                    "at_height",
                    "distance",
                    "horizontal_distance",
                    "toward",
                    "away_from",
                    "normalize",
                    "horizontal",
                    "min",
                    "max",
                    "clamp",
                    "abs",
                    "lerp",
                ];
                let mut err = EvalError::new(
                    codes::UNKNOWN_NAME,
                    name_span,
                    format!("unknown function `{name}`"),
                    "not a function",
                );
                err.help = Some(match did_you_mean(name, known) {
                    Some(s) => format!("did you mean `{s}`? functions: {}", known.join(", ")),
                    None => format!("functions: {}", known.join(", ")),
                });
                return Err(err);
            }
        })
    }

    fn point_or_object(&self, e: &Expr) -> EResult<Vec3> {
        match self.eval(e)? {
            Value::Vec(v) => Ok(v),
            Value::Obj(o) => {
                Ok(surfaces::nearest_footprint_point(self.ctx.scene, o, self.frame.here))
            }
            v => Err(type_error(e.span, "a point or an object", &v)),
        }
    }

    fn member(
        &self,
        obj: &Expr,
        name: &str,
        name_span: Span,
        args: Option<&[Expr]>,
        span: Span,
    ) -> EResult<Value> {
        let base = self.eval(obj)?;
        let floor = self.floor();
        let here = self.frame.here;
        let no_args = |v: Value| -> EResult<Value> {
            match args {
                Some(_) => Err(EvalError::new(
                    codes::TYPE_MISMATCH,
                    span,
                    format!("`.{name}` takes no arguments"),
                    "here",
                )),
                None => Ok(v),
            }
        };
        match base {
            Value::Vec(p) => no_args(match name {
                "x" => Value::Num(p.x as f64, Dim::Length),
                "y" => Value::Num(p.y as f64, Dim::Length),
                "z" => Value::Num(p.z as f64, Dim::Length),
                "height" => Value::Num((p.y - floor) as f64, Dim::Length),
                _ => {
                    return Err(unknown_member(
                        name_span,
                        name,
                        "a point",
                        &["x", "y", "z", "height"],
                    ));
                }
            }),
            Value::Body => {
                let b = self.ctx.body;
                let v = match name {
                    "height" => b.height,
                    "pelvis_height" => b.pelvis_height,
                    "leg_length" => b.leg_length,
                    "ankle_height" => b.ankle_height,
                    "hip_width" => b.hip_width,
                    "shoulder_height" => b.shoulder_height,
                    "arm_length" => b.arm_length,
                    "torso_length" => b.torso_length,
                    "pelvis_over_seat" => b.pelvis_over_seat,
                    "max_reach_height" => b.max_reach_height,
                    _ => return Err(unknown_member(name_span, name, "the body", &BODY_MEMBERS)),
                };
                no_args(Value::Num(v as f64, Dim::Length))
            }
            Value::Obj(o) => self.object_member(o, name, name_span, args, span, floor, here),
            v => Err(EvalError::new(
                codes::TYPE_MISMATCH,
                obj.span,
                format!("{} has no `.{name}`", v.kind()),
                "here",
            )),
        }
    }

    #[allow(clippy::too_many_arguments)]
    fn object_member(
        &self,
        o: usize,
        name: &str,
        name_span: Span,
        args: Option<&[Expr]>,
        span: Span,
        floor: f32,
        here: Vec3,
    ) -> EResult<Value> {
        let scene = self.ctx.scene;
        let ob = &scene.objects[o];
        let b = ob.aabb;
        let len = |x: f32| Value::Num(x as f64, Dim::Length);
        if name == "face" || name == "face_normal" {
            let args = args.unwrap_or(&[]);
            if args.len() != 1 {
                return Err(EvalError::new(
                    codes::TYPE_MISMATCH,
                    span,
                    format!("`.{name}(height)` takes one length"),
                    "here",
                ));
            }
            let h = self.number(&args[0], Dim::Length)?;
            let (p, n) = surfaces::face_at_height(scene, o, here, h as f32);
            return Ok(Value::Vec(if name == "face" { p } else { n }));
        }
        if args.is_some() {
            return Err(EvalError::new(
                codes::TYPE_MISMATCH,
                span,
                format!("`.{name}` takes no arguments"),
                "here",
            ));
        }
        let no_seat = || {
            EvalError::new(codes::NO_SEAT, span, format!("`{}` has no surface at sitting height", ob.instance), "nothing to sit on")
                .help(format!(
                    "a seat is a horizontal surface {:.2}–{:.2} m above the floor, at least {:.0} × {:.0} cm; \
                     `choreo scene` lists the sittable objects",
                    surfaces::SEAT_MIN_HEIGHT, surfaces::SEAT_MAX_HEIGHT, surfaces::SEAT_MIN_AREA.sqrt() * 100.0, surfaces::SEAT_MIN_AREA.sqrt() * 100.0
                ))
        };
        let no_surface = || {
            EvalError::new(
                codes::NO_SEAT,
                span,
                format!("`{}` has no horizontal top surface", ob.instance),
                "no surface",
            )
        };
        Ok(match name {
            "center" => Value::Vec(b.center()),
            "top" => Value::Vec(Vec3::new(b.center().x, b.max.y, b.center().z)),
            "bottom" => Value::Vec(Vec3::new(b.center().x, b.min.y, b.center().z)),
            "front" => Value::Vec(surfaces::nearest_footprint_point(scene, o, here)),
            "height" => len(b.max.y - floor),
            "width" => len(b.size().x),
            "depth" => len(b.size().z),
            "name" => Value::Str(ob.instance.clone()),
            "category" => Value::Str(ob.category.clone()),
            "has_seat" => Value::Bool(self.ctx.seats.get(scene, o, here).is_some()),
            "seat" => Value::Vec(self.ctx.seats.get(scene, o, here).ok_or_else(no_seat)?.point),
            "seat_height" => len(self.ctx.seats.get(scene, o, here).ok_or_else(no_seat)?.height),
            "seat_front" => {
                Value::Vec(self.ctx.seats.get(scene, o, here).ok_or_else(no_seat)?.front)
            }
            "seat_facing" => {
                Value::Vec(self.ctx.seats.get(scene, o, here).ok_or_else(no_seat)?.facing)
            }
            "has_backrest" => {
                Value::Bool(self.ctx.seats.get(scene, o, here).ok_or_else(no_seat)?.has_backrest)
            }
            "surface" => {
                let s = surfaces::top_surface(scene, o).ok_or_else(no_surface)?;
                Value::Vec(s.nearest_point(here, floor))
            }
            "surface_height" => len(surfaces::top_surface(scene, o).ok_or_else(no_surface)?.height),
            _ => return Err(unknown_member(name_span, name, "an object", &OBJECT_MEMBERS)),
        })
    }
}

pub const OBJECT_MEMBERS: [&str; 19] = [
    "center",
    "top",
    "bottom",
    "front",
    "height",
    "width",
    "depth",
    "name",
    "category",
    "has_seat",
    "seat",
    "seat_height",
    "seat_front",
    "seat_facing",
    "has_backrest",
    "surface",
    "surface_height",
    "face(height)",
    "face_normal(height)",
];

pub const BODY_MEMBERS: [&str; 10] = [
    "height",
    "pelvis_height",
    "leg_length",
    "ankle_height",
    "hip_width",
    "shoulder_height",
    "arm_length",
    "torso_length",
    "pelvis_over_seat",
    "max_reach_height",
];

fn unknown_member(span: Span, name: &str, what: &str, known: &[&str]) -> EvalError {
    let mut e =
        EvalError::new(codes::UNKNOWN_NAME, span, format!("{what} has no `.{name}`"), "unknown");
    e.help = Some(match did_you_mean(name, known.iter().copied()) {
        Some(s) => format!("did you mean `.{s}`? {what} has: {}", known.join(", ")),
        None => format!("{what} has: {}", known.join(", ")),
    });
    e
}

pub fn bad_unit_name(span: Span, unit: &str) -> EvalError {
    EvalError::new(codes::BAD_UNIT, span, format!("unknown unit `{unit}`"), "not a unit")
        .help("units are m, cm, mm (lengths), s, ms (durations) and deg (angles)")
}

fn mul_dim(a: Dim, b: Dim) -> Option<Dim> {
    match (a, b) {
        (Dim::Scalar, d) | (d, Dim::Scalar) => Some(d),
        _ => None,
    }
}

fn div_dim(a: Dim, b: Dim) -> Option<Dim> {
    match (a, b) {
        (d, Dim::Scalar) => Some(d),
        (d, e) if d == e => Some(Dim::Scalar),
        _ => None,
    }
}
