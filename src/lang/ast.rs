//! The syntax tree of a choreo file, as parsed, with spans. Nothing here knows about scenes:
//! names stay names until `compile` resolves them.

use super::source::Span;

#[derive(Clone, Debug)]
pub struct File {
    pub items: Vec<Item>,
}

// An item is built once per line of a script and matched once: boxing the definition would
// only add indirection.
#[allow(clippy::large_enum_variant)]
#[derive(Clone, Debug)]
pub enum Item {
    Statement(Statement),
    Action(ActionDef),
}

#[derive(Clone, Debug)]
pub struct Statement {
    pub kind: StatementKind,
    pub span: Span,
}

#[derive(Clone, Debug)]
pub enum StatementKind {
    Scene { path: Spanned<String>, up: Option<Spanned<Axis>> },
    Start { at: Target, facing: Option<Target> },
    WalkTo { target: Target, via: Vec<Target> },
    Wait { duration: Quantity },
    Seed { value: Spanned<u64> },
    Use { path: Spanned<String> },
    Alias { name: Spanned<String>, members: Vec<Spanned<String>> },
    Pose { at: Target, keypoints: Vec<Keypoint>, facing: Option<Target>, hold: Option<Quantity> },
    Call { args: Vec<CallArg>, hold: Option<Quantity> },
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Axis {
    X,
    Y,
    Z,
}

#[derive(Clone, Debug)]
pub struct Spanned<T> {
    pub value: T,
    pub span: Span,
}

/// Where to go or look: an object name or a point literal.
#[derive(Clone, Debug)]
pub enum Target {
    Name(Spanned<String>),
    Point(Expr),
}

impl Target {
    pub fn span(&self) -> Span {
        match self {
            Target::Name(n) => n.span,
            Target::Point(e) => e.span,
        }
    }
}

/// A number with its unit as written; the unit is checked where the number is used.
#[derive(Clone, Debug)]
pub struct Quantity {
    pub value: f64,
    pub unit: Option<String>,
    pub span: Span,
}

#[derive(Clone, Debug)]
pub struct Keypoint {
    pub joint: Spanned<String>,
    pub value: Expr,
    pub span: Span,
}

/// One word or value of an action call (`grab shelf at 140cm with left hand`).
#[derive(Clone, Debug)]
pub enum CallArg {
    Word(Spanned<String>),
    Quantity(Quantity),
    Point(Expr),
    Str(Spanned<String>),
}

impl CallArg {
    pub fn span(&self) -> Span {
        match self {
            CallArg::Word(w) | CallArg::Str(w) => w.span,
            CallArg::Quantity(q) => q.span,
            CallArg::Point(e) => e.span,
        }
    }
}

#[derive(Clone, Debug)]
pub struct ActionDef {
    pub pattern: Vec<PatternItem>,
    pub body: Vec<BodyStmt>,
    /// The span of the `action …` head, for diagnostics and listings.
    pub head_span: Span,
    pub span: Span,
}

#[derive(Clone, Debug)]
pub enum PatternItem {
    Word(Spanned<String>),
    Param { name: Spanned<String>, ty: Spanned<String>, default: Option<CallArg> },
    Group(Vec<PatternItem>),
}

#[derive(Clone, Debug)]
pub struct BodyStmt {
    pub kind: BodyKind,
    pub span: Span,
}

#[derive(Clone, Debug)]
pub enum BodyKind {
    Let { name: Spanned<String>, value: Expr },
    StandAt(Expr),
    Face(Expr),
    Hold(Expr),
    Require { condition: Expr, message: Spanned<String>, help: Option<Spanned<String>> },
    If { condition: Expr, then: Vec<BodyStmt>, otherwise: Vec<BodyStmt> },
    Keypoint(Keypoint),
}

#[derive(Clone, Debug)]
pub struct Expr {
    pub kind: ExprKind,
    pub span: Span,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum BinOp {
    Add,
    Sub,
    Mul,
    Div,
    Lt,
    Le,
    Gt,
    Ge,
    Eq,
    Ne,
    And,
    Or,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum UnOp {
    Neg,
    Not,
}

#[derive(Clone, Debug)]
pub enum ExprKind {
    Quantity(Quantity),
    Str(String),
    Ident(String),
    /// `(a, b)` or `(a, b, c)`.
    Vector(Vec<Expr>),
    Unary(UnOp, Box<Expr>),
    Binary(BinOp, Box<Expr>, Box<Expr>),
    /// `f(args)`.
    Call(Spanned<String>, Vec<Expr>),
    /// `obj.name` or `obj.name(args)`.
    Member(Box<Expr>, Spanned<String>, Option<Vec<Expr>>),
}
