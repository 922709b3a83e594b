//! Executing an action's body: `let`, `stand at`, `face`, `hold`, `require`, `if` and
//! keypoints, in order, in the action's environment.

use super::ast::{BodyKind, BodyStmt};
use super::diagnostic::codes;
use super::eval::{Env, EvalError};
use super::source::Span;
use super::value::Dim;
use glam::Vec3;
use std::collections::BTreeMap;

#[derive(Default)]
pub(super) struct BodyOut {
    pub(super) keypoints: BTreeMap<String, (Vec3, Span)>,
    pub(super) hold: Option<f64>,
}

pub(super) enum Failure {
    Eval(EvalError),
    Require { condition: Span, message: String, help: Option<String> },
}

impl From<EvalError> for Failure {
    fn from(e: EvalError) -> Self {
        Failure::Eval(e)
    }
}

pub(super) fn exec(env: &mut Env, body: &[BodyStmt], out: &mut BodyOut) -> Result<(), Failure> {
    for s in body {
        match &s.kind {
            BodyKind::Let { name, value } => {
                let v = env.eval(value)?;
                env.vars.insert(name.value.clone(), v);
            }
            BodyKind::StandAt(e) => {
                let p = env.point(e)?;
                env.frame.here = Vec3::new(p.x, env.floor(), p.z);
            }
            BodyKind::Face(e) => {
                let d = env.point(e)?.with_y(0.0);
                if d.length() < 1e-6 {
                    return Err(EvalError::new(
                        codes::BAD_VALUE,
                        e.span,
                        "cannot face a zero direction",
                        "zero",
                    )
                    .into());
                }
                env.frame.forward = d.normalize();
            }
            BodyKind::Hold(e) => {
                let t = env.number(e, Dim::Time)?;
                out.hold = Some(t);
            }
            BodyKind::Require { condition, message, help } => {
                if !env.bool(condition)? {
                    return Err(Failure::Require {
                        condition: condition.span,
                        message: message.value.clone(),
                        help: help.as_ref().map(|h| h.value.clone()),
                    });
                }
            }
            BodyKind::If { condition, then, otherwise } => {
                if env.bool(condition)? {
                    exec(env, then, out)?;
                } else {
                    exec(env, otherwise, out)?;
                }
            }
            BodyKind::Keypoint(k) => {
                let p = env.point(&k.value)?;
                out.keypoints.insert(k.joint.value.clone(), (p, k.span));
            }
        }
    }
    Ok(())
}
