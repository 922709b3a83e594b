//! Source files and spans. Every AST node carries a [`Span`] so that any later stage — name
//! resolution, unit checks, path planning, keypoint feasibility — can point back at the text.

use std::path::PathBuf;

/// Index of a file in a [`Sources`] table.
pub type SourceId = usize;

/// A byte range in one source file.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Default)]
pub struct Span {
    pub source: SourceId,
    pub start: usize,
    pub end: usize,
}

impl Span {
    pub fn new(source: SourceId, start: usize, end: usize) -> Self {
        Span { source, start, end }
    }

    /// The smallest span covering both.
    pub fn join(self, other: Span) -> Span {
        if self.source != other.source {
            return self;
        }
        Span::new(self.source, self.start.min(other.start), self.end.max(other.end))
    }
}

/// One loaded source: the user's script, a `use`d file or a standard-library file.
#[derive(Clone, Debug)]
pub struct Source {
    /// Name shown in diagnostics (the path as the user wrote it, or `stdlib/actions.choreo`).
    pub name: String,
    /// Where it lives on disk, for resolving relative paths (`use`, `scene`); `None` for
    /// embedded files.
    pub path: Option<PathBuf>,
    pub text: String,
}

/// All sources of one compilation, addressed by [`SourceId`].
#[derive(Clone, Debug, Default)]
pub struct Sources {
    files: Vec<Source>,
}

impl Sources {
    pub fn add(&mut self, source: Source) -> SourceId {
        self.files.push(source);
        self.files.len() - 1
    }

    pub fn get(&self, id: SourceId) -> &Source {
        &self.files[id]
    }

    pub fn iter(&self) -> impl Iterator<Item = (SourceId, &Source)> {
        self.files.iter().enumerate()
    }

    /// 1-based line and column (in characters) of a byte offset.
    pub fn line_col(&self, id: SourceId, offset: usize) -> (usize, usize) {
        let text = &self.files[id].text;
        let offset = offset.min(text.len());
        let before = &text[..floor_char_boundary(text, offset)];
        let line = before.matches('\n').count() + 1;
        let col = before.rsplit('\n').next().map_or(0, |l| l.chars().count()) + 1;
        (line, col)
    }

    /// The text a span covers.
    pub fn slice(&self, span: Span) -> &str {
        let text = &self.files[span.source].text;
        let start = floor_char_boundary(text, span.start.min(text.len()));
        let end = floor_char_boundary(text, span.end.min(text.len()));
        &text[start..end.max(start)]
    }
}

fn floor_char_boundary(text: &str, mut i: usize) -> usize {
    while i > 0 && !text.is_char_boundary(i) {
        i -= 1;
    }
    i
}
