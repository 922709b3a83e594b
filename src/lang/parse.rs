//! Text → AST with the pest grammar in `grammar/choreo.pest`.

use super::ast::*;
use super::diagnostic::{Diagnostic, codes};
use super::source::{SourceId, Span};
use pest::Parser;
use pest::iterators::Pair;

#[derive(pest_derive::Parser)]
#[grammar = "../grammar/choreo.pest"]
struct ChoreoParser;

/// Parse one file. A syntax error is a single diagnostic at the first place the grammar could
/// not continue, listing what it expected there in words a user knows.
pub fn parse(source: SourceId, text: &str) -> Result<File, Diagnostic> {
    check_nesting(source, text)?;
    let mut pairs =
        ChoreoParser::parse(Rule::file, text).map_err(|e| syntax_error(source, text, e))?;
    let file = pairs.next().expect("grammar: file");
    let b = Builder { source };
    let mut items = Vec::new();
    for pair in file.into_inner() {
        match pair.as_rule() {
            Rule::action_def => items.push(Item::Action(b.action(pair))),
            Rule::EOI => {}
            _ => items.push(Item::Statement(b.statement(pair))),
        }
    }
    Ok(File { items })
}

/// Deepest `(`/`{`/`[` nesting accepted. The parser and the evaluator recurse per level, and
/// no choreography needs more than a handful.
pub const MAX_NESTING: usize = 48;

fn check_nesting(source: SourceId, text: &str) -> Result<(), Diagnostic> {
    let mut depth = 0usize;
    let mut in_string = false;
    let mut in_comment = false;
    for (i, c) in text.char_indices() {
        match c {
            '\n' => {
                in_comment = false;
                in_string = false;
            }
            _ if in_comment => {}
            '"' => in_string = !in_string,
            _ if in_string => {}
            '#' => in_comment = true,
            '(' | '{' | '[' => {
                depth += 1;
                if depth > MAX_NESTING {
                    return Err(Diagnostic::error(
                        codes::SYNTAX,
                        "syntax error: nested too deeply",
                    )
                    .at(
                        Span::new(source, i, i + 1),
                        format!("more than {MAX_NESTING} levels of brackets"),
                    )
                    .help("split the expression with `let` in an action, or simplify it"));
                }
            }
            ')' | '}' | ']' => depth = depth.saturating_sub(1),
            _ => {}
        }
    }
    Ok(())
}

fn syntax_error(source: SourceId, text: &str, e: pest::error::Error<Rule>) -> Diagnostic {
    let pos = match e.location {
        pest::error::InputLocation::Pos(p) => p,
        pest::error::InputLocation::Span((s, _)) => s,
    };
    // Point at the offending token, not at a zero-width gap.
    let rest = &text[pos.min(text.len())..];
    let len = rest
        .char_indices()
        .find(|(_, c)| c.is_whitespace() || *c == ';')
        .map_or(rest.len(), |(i, _)| i)
        .max(rest.chars().next().map_or(0, |c| c.len_utf8()));
    let span = Span::new(source, pos, pos + len);
    let found = if rest.is_empty() || rest.starts_with('\n') {
        "the end of the line".to_string()
    } else {
        format!("`{}`", &rest[..len])
    };
    let expected: Vec<String> = match &e.variant {
        pest::error::ErrorVariant::ParsingError { positives, .. } => {
            let mut v: Vec<String> =
                positives.iter().filter_map(|r| describe(*r)).map(String::from).collect();
            v.sort();
            v.dedup();
            v
        }
        pest::error::ErrorVariant::CustomError { .. } => Vec::new(),
    };
    let label = if expected.is_empty() {
        "unexpected here".to_string()
    } else {
        format!("expected {}", join_or(&expected))
    };
    Diagnostic::error(codes::SYNTAX, format!("syntax error: unexpected {found}"))
        .at(span, label)
        .help(
            "statements look like `walk_to sofa`, `grab at 1.4m`, `sit on couch for 3s`, \
             `wait 2s`, `pose at (1, 2) { left_foot: … }`; see docs/language.md",
        )
}

fn describe(rule: Rule) -> Option<&'static str> {
    Some(match rule {
        Rule::quantity | Rule::signed_quantity | Rule::number => {
            "a number with a unit (`1.4m`, `3s`)"
        }
        Rule::integer => "a whole number",
        Rule::string | Rule::string_inner => "a quoted string",
        Rule::point | Rule::paren => "a point `(x, y)`",
        Rule::name | Rule::ident | Rule::call_word | Rule::pattern_word => "a name",
        Rule::target => "an object name or a point `(x, y)`",
        Rule::axis => "`x`, `y` or `z`",
        Rule::expr
        | Rule::or_expr
        | Rule::and_expr
        | Rule::cmp_expr
        | Rule::sum
        | Rule::product
        | Rule::unary
        | Rule::postfix
        | Rule::call => "an expression",
        Rule::keypoint => "a keypoint `joint: expression`",
        Rule::keypoints => "a keypoint block `{ joint: expression, … }`",
        Rule::block => "a block `{ … }`",
        Rule::facing_clause => "`facing`",
        Rule::hold_clause => "`for <duration>`",
        Rule::via_clause => "`via`",
        Rule::up_clause => "`up`",
        Rule::statement
        | Rule::call_stmt
        | Rule::scene_stmt
        | Rule::start_stmt
        | Rule::walk_stmt
        | Rule::wait_stmt
        | Rule::seed_stmt
        | Rule::use_stmt
        | Rule::alias_stmt
        | Rule::pose_stmt
        | Rule::action_def => "a statement",
        Rule::add_op | Rule::mul_op | Rule::cmp_op => "an operator",
        Rule::EOI => "the end of the file",
        Rule::pattern_param => "a parameter `<name: type>`",
        Rule::body_stmt
        | Rule::let_stmt
        | Rule::stand_stmt
        | Rule::face_stmt
        | Rule::hold_stmt
        | Rule::require_stmt
        | Rule::if_stmt => "an action body statement",
        Rule::unit | Rule::bad_unit => "a unit",
        _ => return None,
    })
}

fn join_or(items: &[String]) -> String {
    match items {
        [] => String::new(),
        [one] => one.clone(),
        [init @ .., last] => format!("{} or {}", init.join(", "), last),
    }
}

struct Builder {
    source: SourceId,
}

impl Builder {
    /// The pair's span without the whitespace pest lets trail inside it.
    fn span(&self, pair: &Pair<Rule>) -> Span {
        let start = pair.as_span().start();
        Span::new(self.source, start, start + pair.as_str().trim_end().len())
    }

    fn spanned_str(&self, pair: &Pair<Rule>) -> Spanned<String> {
        Spanned { value: pair.as_str().to_string(), span: self.span(pair) }
    }

    fn string(&self, pair: Pair<Rule>) -> Spanned<String> {
        let span = self.span(&pair);
        let inner = pair.into_inner().next().map_or(String::new(), |p| p.as_str().to_string());
        Spanned { value: inner, span }
    }

    fn statement(&self, pair: Pair<Rule>) -> Statement {
        let span = self.span(&pair);
        let rule = pair.as_rule();
        let mut inner = pair.into_inner();
        let kind = match rule {
            Rule::scene_stmt => {
                let path = self.string(inner.next().unwrap());
                let up = inner.next().map(|up| {
                    let axis = up.into_inner().next().unwrap();
                    let value = match axis.as_str() {
                        "x" => Axis::X,
                        "y" => Axis::Y,
                        _ => Axis::Z,
                    };
                    Spanned { value, span: self.span(&axis) }
                });
                StatementKind::Scene { path, up }
            }
            Rule::start_stmt => {
                let at = self.target(inner.next().unwrap());
                let facing = inner.next().map(|f| self.target(f.into_inner().next().unwrap()));
                StatementKind::Start { at, facing }
            }
            Rule::walk_stmt => {
                let target = self.target(inner.next().unwrap());
                let via = inner
                    .next()
                    .map(|v| v.into_inner().map(|t| self.target(t)).collect())
                    .unwrap_or_default();
                StatementKind::WalkTo { target, via }
            }
            Rule::wait_stmt => {
                StatementKind::Wait { duration: self.signed_quantity(inner.next().unwrap()) }
            }
            Rule::seed_stmt => {
                let p = inner.next().unwrap();
                // The grammar admits any digit string; one too long for u64 wraps to its low bits
                // rather than failing, since a seed only needs to be reproducible.
                let value = p
                    .as_str()
                    .bytes()
                    .fold(0u64, |a, d| a.wrapping_mul(10).wrapping_add((d - b'0') as u64));
                StatementKind::Seed { value: Spanned { value, span: self.span(&p) } }
            }
            Rule::use_stmt => StatementKind::Use { path: self.string(inner.next().unwrap()) },
            Rule::alias_stmt => {
                let name = self.spanned_str(&inner.next().unwrap());
                let members = inner.map(|m| self.spanned_str(&m)).collect();
                StatementKind::Alias { name, members }
            }
            Rule::pose_stmt => {
                let at = self.target(inner.next().unwrap());
                let keypoints =
                    inner.next().unwrap().into_inner().map(|k| self.keypoint(k)).collect();
                let mut facing = None;
                let mut hold = None;
                for p in inner {
                    match p.as_rule() {
                        Rule::facing_clause => {
                            facing = Some(self.target(p.into_inner().next().unwrap()))
                        }
                        Rule::hold_clause => {
                            hold = Some(self.signed_quantity(p.into_inner().nth(1).unwrap()))
                        }
                        _ => {}
                    }
                }
                StatementKind::Pose { at, keypoints, facing, hold }
            }
            Rule::call_stmt => {
                let mut args = Vec::new();
                let mut hold = None;
                for p in inner {
                    match p.as_rule() {
                        Rule::hold_clause => {
                            hold = Some(self.signed_quantity(p.into_inner().nth(1).unwrap()))
                        }
                        _ => args.push(self.call_arg(p)),
                    }
                }
                StatementKind::Call { args, hold }
            }
            r => unreachable!("grammar: statement {r:?}"),
        };
        Statement { kind, span }
    }

    fn call_arg(&self, p: Pair<Rule>) -> CallArg {
        match p.as_rule() {
            Rule::call_word | Rule::ident => CallArg::Word(self.spanned_str(&p)),
            Rule::signed_quantity => CallArg::Quantity(self.signed_quantity(p)),
            Rule::quantity => CallArg::Quantity(self.quantity(p, false)),
            Rule::point => CallArg::Point(self.point(p)),
            Rule::string => CallArg::Str(self.string(p)),
            r => unreachable!("grammar: call arg {r:?}"),
        }
    }

    fn target(&self, p: Pair<Rule>) -> Target {
        let inner = p.into_inner().next().unwrap();
        match inner.as_rule() {
            Rule::point => Target::Point(self.point(inner)),
            _ => Target::Name(self.spanned_str(&inner)),
        }
    }

    fn point(&self, p: Pair<Rule>) -> Expr {
        let span = self.span(&p);
        let parts = p.into_inner().map(|e| self.expr(e)).collect();
        Expr { kind: ExprKind::Vector(parts), span }
    }

    fn signed_quantity(&self, p: Pair<Rule>) -> Quantity {
        let span = self.span(&p);
        let mut inner = p.into_inner();
        let first = inner.next().unwrap();
        let mut q = if first.as_rule() == Rule::neg {
            self.quantity(inner.next().unwrap(), true)
        } else {
            self.quantity(first, false)
        };
        q.span = span;
        q
    }

    fn quantity(&self, p: Pair<Rule>, negative: bool) -> Quantity {
        let span = self.span(&p);
        let mut inner = p.into_inner();
        let number: f64 = inner.next().unwrap().as_str().parse().unwrap_or(f64::NAN);
        let unit = inner.next().map(|u| u.as_str().to_string());
        Quantity { value: if negative { -number } else { number }, unit, span }
    }

    fn keypoint(&self, p: Pair<Rule>) -> Keypoint {
        let span = self.span(&p);
        let mut inner = p.into_inner();
        let joint = self.spanned_str(&inner.next().unwrap());
        let value = self.expr(inner.next().unwrap());
        Keypoint { joint, value, span }
    }

    fn action(&self, p: Pair<Rule>) -> ActionDef {
        let span = self.span(&p);
        let mut pattern = Vec::new();
        let mut body = Vec::new();
        let mut head_end = span.start;
        for item in p.into_inner() {
            match item.as_rule() {
                Rule::block => body = self.block(item),
                _ => {
                    head_end = item.as_span().end();
                    pattern.push(self.pattern_item(item));
                }
            }
        }
        ActionDef { pattern, body, head_span: Span::new(self.source, span.start, head_end), span }
    }

    fn pattern_item(&self, p: Pair<Rule>) -> PatternItem {
        match p.as_rule() {
            Rule::pattern_word => PatternItem::Word(self.spanned_str(&p)),
            Rule::pattern_group => {
                PatternItem::Group(p.into_inner().map(|i| self.pattern_item(i)).collect())
            }
            Rule::pattern_param => {
                let mut inner = p.into_inner();
                let name = self.spanned_str(&inner.next().unwrap());
                let ty = self.spanned_str(&inner.next().unwrap());
                let default = inner.next().map(|d| {
                    let d = d.into_inner().next().unwrap();
                    match d.as_rule() {
                        Rule::ident => CallArg::Word(self.spanned_str(&d)),
                        _ => self.call_arg(d),
                    }
                });
                PatternItem::Param { name, ty, default }
            }
            r => unreachable!("grammar: pattern {r:?}"),
        }
    }

    fn block(&self, p: Pair<Rule>) -> Vec<BodyStmt> {
        p.into_inner().map(|s| self.body_stmt(s)).collect()
    }

    fn body_stmt(&self, p: Pair<Rule>) -> BodyStmt {
        let span = self.span(&p);
        let rule = p.as_rule();
        let mut inner = p.into_inner();
        let kind = match rule {
            Rule::let_stmt => {
                let name = self.spanned_str(&inner.next().unwrap());
                BodyKind::Let { name, value: self.expr(inner.next().unwrap()) }
            }
            Rule::stand_stmt => BodyKind::StandAt(self.expr(inner.next().unwrap())),
            Rule::face_stmt => BodyKind::Face(self.expr(inner.next().unwrap())),
            Rule::hold_stmt => BodyKind::Hold(self.expr(inner.next().unwrap())),
            Rule::require_stmt => {
                let condition = self.expr(inner.next().unwrap());
                let message = self.string(inner.next().unwrap());
                let help = inner.next().map(|h| self.string(h.into_inner().next().unwrap()));
                BodyKind::Require { condition, message, help }
            }
            Rule::if_stmt => return self.if_stmt(span, inner),
            Rule::keypoint => {
                // Re-wrap: keypoint pairs are built by `keypoint`, which needs the whole pair.
                let joint = self.spanned_str(&inner.next().unwrap());
                let value = self.expr(inner.next().unwrap());
                BodyKind::Keypoint(Keypoint { joint, value, span })
            }
            r => unreachable!("grammar: body {r:?}"),
        };
        BodyStmt { kind, span }
    }

    fn if_stmt(&self, span: Span, mut inner: pest::iterators::Pairs<Rule>) -> BodyStmt {
        let condition = self.expr(inner.next().unwrap());
        let then = self.block(inner.next().unwrap());
        let otherwise = match inner.next() {
            None => Vec::new(),
            Some(else_clause) => {
                let e = else_clause.into_inner().next().unwrap();
                match e.as_rule() {
                    Rule::block => self.block(e),
                    _ => vec![self.body_stmt(e)],
                }
            }
        };
        BodyStmt { kind: BodyKind::If { condition, then, otherwise }, span }
    }

    fn expr(&self, p: Pair<Rule>) -> Expr {
        let span = self.span(&p);
        match p.as_rule() {
            Rule::expr => self.expr(p.into_inner().next().unwrap()),
            Rule::or_expr | Rule::and_expr | Rule::sum | Rule::product | Rule::cmp_expr => {
                let mut inner = p.into_inner();
                let mut left = self.expr(inner.next().unwrap());
                while let Some(op) = inner.next() {
                    let right = self.expr(inner.next().unwrap());
                    let op = match op.as_str() {
                        "+" => BinOp::Add,
                        "-" => BinOp::Sub,
                        "*" => BinOp::Mul,
                        "/" => BinOp::Div,
                        "<" => BinOp::Lt,
                        "<=" => BinOp::Le,
                        ">" => BinOp::Gt,
                        ">=" => BinOp::Ge,
                        "==" => BinOp::Eq,
                        "!=" => BinOp::Ne,
                        "and" => BinOp::And,
                        _ => BinOp::Or,
                    };
                    let span = left.span.join(right.span);
                    left =
                        Expr { kind: ExprKind::Binary(op, Box::new(left), Box::new(right)), span };
                }
                left
            }
            Rule::unary => {
                let parts: Vec<_> = p.into_inner().collect();
                let (ops, operand) = parts.split_at(parts.len() - 1);
                let mut e = self.expr(operand[0].clone());
                for op in ops.iter().rev() {
                    let op = if op.as_str() == "-" { UnOp::Neg } else { UnOp::Not };
                    e = Expr { kind: ExprKind::Unary(op, Box::new(e)), span };
                }
                e
            }
            Rule::postfix => {
                let mut inner = p.into_inner();
                let mut e = self.expr(inner.next().unwrap());
                for m in inner {
                    let mspan = self.span(&m);
                    let mut mi = m.into_inner();
                    let name = self.spanned_str(&mi.next().unwrap());
                    let args = mi.next().map(|a| a.into_inner().map(|x| self.expr(x)).collect());
                    let span = e.span.join(mspan);
                    e = Expr { kind: ExprKind::Member(Box::new(e), name, args), span };
                }
                e
            }
            Rule::call => {
                let mut inner = p.into_inner();
                let name = self.spanned_str(&inner.next().unwrap());
                let args = inner.next().unwrap().into_inner().map(|x| self.expr(x)).collect();
                Expr { kind: ExprKind::Call(name, args), span }
            }
            Rule::quantity => Expr { kind: ExprKind::Quantity(self.quantity(p, false)), span },
            Rule::point => self.point(p),
            Rule::paren => {
                let mut parts: Vec<Expr> = p.into_inner().map(|x| self.expr(x)).collect();
                if parts.len() == 1 {
                    parts.pop().unwrap()
                } else {
                    Expr { kind: ExprKind::Vector(parts), span }
                }
            }
            Rule::string => Expr { kind: ExprKind::Str(self.string(p).value), span },
            Rule::ident => Expr { kind: ExprKind::Ident(p.as_str().to_string()), span },
            r => unreachable!("grammar: expr {r:?}"),
        }
    }
}
