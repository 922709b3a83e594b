//! Diagnostics: what went wrong, where, and what to do about it. Rendered with ariadne for
//! terminals and as JSON for editors (`--format json`); both come from the same values.
//!
//! Codes are stable (tests and editor integrations rely on them); `docs/diagnostics.md` lists
//! them all.

use super::source::{Sources, Span};
use serde::Serialize;

#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Severity {
    Error,
    Warning,
}

/// Stable diagnostic codes.
pub mod codes {
    pub const SYNTAX: &str = "E0001";
    pub const UNKNOWN_OBJECT: &str = "E0002";
    pub const AMBIGUOUS_NAME: &str = "E0003";
    pub const UNKNOWN_JOINT: &str = "E0004";
    pub const BAD_UNIT: &str = "E0005";
    pub const UNREACHABLE: &str = "E0006";
    pub const OUT_OF_REACH: &str = "E0007";
    pub const IMPOSSIBLE_POSE: &str = "E0008";
    pub const NO_SEAT: &str = "E0009";
    pub const UNKNOWN_ACTION: &str = "E0010";
    pub const TYPE_MISMATCH: &str = "E0011";
    pub const UNKNOWN_NAME: &str = "E0012";
    pub const NO_CURRENT_OBJECT: &str = "E0013";
    pub const FILE: &str = "E0014";
    pub const SCENE: &str = "E0015";
    pub const REQUIREMENT: &str = "E0016";
    pub const BAD_ACTION: &str = "E0017";
    pub const BAD_VALUE: &str = "E0018";
    pub const UP_AXIS: &str = "W0001";
    pub const UNUSUAL_POSE: &str = "W0002";
    pub const OUTSIDE_FLOOR: &str = "W0003";
}

#[derive(Clone, Debug)]
pub struct Label {
    pub span: Span,
    pub message: String,
}

#[derive(Clone, Debug)]
pub struct Diagnostic {
    pub severity: Severity,
    pub code: &'static str,
    pub message: String,
    /// The main place: where the user has to look. `None` only for problems with no text
    /// behind them (a scene given on the command line).
    pub primary: Option<Label>,
    /// Further places, e.g. the line of the standard library that raised a requirement.
    pub secondary: Vec<Label>,
    pub help: Option<String>,
    pub notes: Vec<String>,
}

impl Diagnostic {
    pub fn error(code: &'static str, message: impl Into<String>) -> Self {
        Diagnostic {
            severity: Severity::Error,
            code,
            message: message.into(),
            primary: None,
            secondary: Vec::new(),
            help: None,
            notes: Vec::new(),
        }
    }

    pub fn warning(code: &'static str, message: impl Into<String>) -> Self {
        Diagnostic { severity: Severity::Warning, ..Diagnostic::error(code, message) }
    }

    pub fn at(mut self, span: Span, label: impl Into<String>) -> Self {
        self.primary = Some(Label { span, message: label.into() });
        self
    }

    pub fn also(mut self, span: Span, label: impl Into<String>) -> Self {
        self.secondary.push(Label { span, message: label.into() });
        self
    }

    pub fn help(mut self, help: impl Into<String>) -> Self {
        self.help = Some(help.into());
        self
    }

    pub fn note(mut self, note: impl Into<String>) -> Self {
        self.notes.push(note.into());
        self
    }

    pub fn is_error(&self) -> bool {
        self.severity == Severity::Error
    }

    /// Render for a terminal, with source excerpts.
    pub fn render(&self, sources: &Sources, color: bool) -> String {
        use ariadne::{Config, IndexType, Label as ALabel, Report, ReportKind};
        let kind = match self.severity {
            Severity::Error => ReportKind::Error,
            Severity::Warning => ReportKind::Warning,
        };
        let config = Config::default().with_color(color).with_index_type(IndexType::Byte);
        let name = |span: Span| sources.get(span.source).name.clone();
        let mut out = Vec::new();
        if let Some(primary) = &self.primary {
            let range = clamp(sources, primary.span);
            let mut report = Report::build(kind, (name(primary.span), range.clone()))
                .with_config(config)
                .with_code(self.code)
                .with_message(&self.message)
                .with_label(
                    ALabel::new((name(primary.span), range)).with_message(&primary.message),
                );
            for label in &self.secondary {
                report = report.with_label(
                    ALabel::new((name(label.span), clamp(sources, label.span)))
                        .with_message(&label.message),
                );
            }
            if let Some(help) = &self.help {
                report = report.with_help(help);
            }
            for note in &self.notes {
                report = report.with_note(note);
            }
            let cache =
                ariadne::sources(sources.iter().map(|(_, s)| (s.name.clone(), s.text.clone())));
            if report.finish().write(cache, &mut out).is_err() {
                out.clear();
            }
        }
        if out.is_empty() {
            let word = match self.severity {
                Severity::Error => "error",
                Severity::Warning => "warning",
            };
            let mut text = format!("{word}[{}]: {}\n", self.code, self.message);
            if let Some(help) = &self.help {
                text.push_str(&format!("  help: {help}\n"));
            }
            for note in &self.notes {
                text.push_str(&format!("  note: {note}\n"));
            }
            return text;
        }
        String::from_utf8_lossy(&out).into_owned()
    }

    /// The editor-facing form: positions as byte offsets and 1-based line/column.
    pub fn to_json(&self, sources: &Sources) -> serde_json::Value {
        let label = |l: &Label| {
            let (line, column) = sources.line_col(l.span.source, l.span.start);
            let (end_line, end_column) = sources.line_col(l.span.source, l.span.end);
            serde_json::json!({
                "file": sources.get(l.span.source).name,
                "start": l.span.start, "end": l.span.end,
                "line": line, "column": column, "end_line": end_line, "end_column": end_column,
                "message": l.message,
            })
        };
        serde_json::json!({
            "severity": self.severity,
            "code": self.code,
            "message": self.message,
            "primary": self.primary.as_ref().map(label),
            "secondary": self.secondary.iter().map(label).collect::<Vec<_>>(),
            "help": self.help,
            "notes": self.notes,
        })
    }
}

fn clamp(sources: &Sources, span: Span) -> std::ops::Range<usize> {
    let len = sources.get(span.source).text.len();
    let start = span.start.min(len);
    start..span.end.clamp(start, len)
}

/// "did you mean" over a list of candidates, by edit distance.
pub fn did_you_mean<'a>(
    word: &str,
    candidates: impl IntoIterator<Item = &'a str>,
) -> Option<String> {
    let word_l = word.to_lowercase();
    candidates
        .into_iter()
        .map(|c| (strsim::damerau_levenshtein(&word_l, &c.to_lowercase()), c))
        .filter(|(d, c)| *d <= (c.len().max(word.len()) / 3).max(1) + 1 && *d > 0)
        .min_by_key(|(d, _)| *d)
        .map(|(_, c)| c.to_string())
}
