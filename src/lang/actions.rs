//! Action definitions and how a call statement finds its action: calls are sequences of words
//! and values, matched against each action's pattern (literal words, typed parameters and
//! optional `[ … ]` groups). The last definition that matches wins, so a user's action
//! overrides the standard library's.

use super::ast::{ActionDef, CallArg, PatternItem, Spanned};

/// One alternative of a pattern with its optional groups resolved: a flat list.
#[derive(Clone, Debug)]
enum Flat<'a> {
    Word(&'a str),
    Param { name: &'a Spanned<String>, ty: &'a str },
}

#[derive(Clone, Debug)]
pub enum Binding<'a> {
    Given(&'a CallArg),
    Default(&'a CallArg),
    /// An optional parameter left out, with no default (an object: the current one).
    Missing,
}

#[derive(Clone, Debug)]
pub struct Match<'a> {
    pub bindings: Vec<(&'a Spanned<String>, &'a str, Binding<'a>)>,
}

pub const PARAM_TYPES: [&str; 7] =
    ["object", "length", "duration", "angle", "number", "hand", "word"];

/// The action's name: its leading literal words (`sit on`, `stand up`, `grab`).
pub fn action_name(def: &ActionDef) -> String {
    let words: Vec<&str> = def
        .pattern
        .iter()
        .map_while(|p| match p {
            PatternItem::Word(w) => Some(w.value.as_str()),
            _ => None,
        })
        .collect();
    words.join(" ")
}

/// The pattern as a user would read it in a listing or a help line.
pub fn signature(def: &ActionDef) -> String {
    fn item(p: &PatternItem) -> String {
        match p {
            PatternItem::Word(w) => w.value.clone(),
            PatternItem::Param { name, ty, default } => match default {
                Some(d) => format!("<{}: {} = {}>", name.value, ty.value, default_text(d)),
                None => format!("<{}: {}>", name.value, ty.value),
            },
            PatternItem::Group(items) => {
                format!("[{}]", items.iter().map(item).collect::<Vec<_>>().join(" "))
            }
        }
    }
    def.pattern.iter().map(item).collect::<Vec<_>>().join(" ")
}

fn default_text(d: &CallArg) -> String {
    match d {
        CallArg::Word(w) => w.value.clone(),
        CallArg::Str(s) => format!("\"{}\"", s.value),
        CallArg::Quantity(q) => format!("{}{}", q.value, q.unit.as_deref().unwrap_or("")),
        CallArg::Point(_) => "(…)".into(),
    }
}

/// One way to read a pattern: its flat items, plus the parameters of the groups left out (name,
/// type, default).
type Alternative<'a> = (Vec<Flat<'a>>, Vec<(&'a Spanned<String>, &'a str, Option<&'a CallArg>)>);

fn alternatives(items: &[PatternItem]) -> Vec<Alternative<'_>> {
    let mut out: Vec<Alternative> = vec![(Vec::new(), Vec::new())];
    for it in items {
        match it {
            PatternItem::Word(w) => out.iter_mut().for_each(|a| a.0.push(Flat::Word(&w.value))),
            PatternItem::Param { name, ty, .. } => {
                out.iter_mut().for_each(|a| a.0.push(Flat::Param { name, ty: &ty.value }))
            }
            PatternItem::Group(g) => {
                let inner = alternatives(g);
                let mut next = Vec::new();
                for a in &out {
                    // With the group (each of its own alternatives) first: the longer match wins.
                    for (flat, skipped) in &inner {
                        let mut f = a.0.clone();
                        f.extend(flat.iter().cloned());
                        let mut s = a.1.clone();
                        s.extend(skipped.iter().cloned());
                        next.push((f, s));
                    }
                    let mut s = a.1.clone();
                    s.extend(params_of(g));
                    next.push((a.0.clone(), s));
                }
                out = next;
            }
        }
    }
    out
}

fn params_of(items: &[PatternItem]) -> Vec<(&Spanned<String>, &str, Option<&CallArg>)> {
    let mut v = Vec::new();
    for it in items {
        match it {
            PatternItem::Param { name, ty, default } => {
                v.push((name, ty.value.as_str(), default.as_ref()))
            }
            PatternItem::Group(g) => v.extend(params_of(g)),
            PatternItem::Word(_) => {}
        }
    }
    v
}

/// Defaults of all parameters, including those inside groups that are present.
fn default_of<'a>(items: &'a [PatternItem], name: &str) -> Option<&'a CallArg> {
    params_of(items).into_iter().find(|p| p.0.value == name).and_then(|p| p.2)
}

/// Whether an argument can stand for a parameter of this type, by its shape only; units and
/// names are checked after the match, so `grab at 3s` matches and gets a unit error.
fn fits(ty: &str, arg: &CallArg) -> bool {
    match (ty, arg) {
        ("object" | "word", CallArg::Word(_)) => true,
        ("length" | "duration" | "angle" | "number", CallArg::Quantity(_)) => true,
        ("hand", CallArg::Word(w)) => matches!(w.value.as_str(), "left" | "right" | "both"),
        _ => false,
    }
}

pub fn match_call<'a>(def: &'a ActionDef, args: &'a [CallArg]) -> Option<Match<'a>> {
    for (flat, skipped) in alternatives(&def.pattern) {
        if flat.len() != args.len() {
            continue;
        }
        let mut bindings = Vec::new();
        let mut ok = true;
        for (f, a) in flat.iter().zip(args) {
            match f {
                Flat::Word(w) => {
                    if !matches!(a, CallArg::Word(x) if x.value == *w) {
                        ok = false;
                        break;
                    }
                }
                Flat::Param { name, ty } => {
                    if !fits(ty, a) {
                        ok = false;
                        break;
                    }
                    bindings.push((*name, *ty, Binding::Given(a)));
                }
            }
        }
        if !ok {
            continue;
        }
        for (name, ty, _) in skipped {
            let b = match default_of(&def.pattern, &name.value) {
                Some(d) => Binding::Default(d),
                None => Binding::Missing,
            };
            bindings.push((name, ty, b));
        }
        return Some(Match { bindings });
    }
    None
}
