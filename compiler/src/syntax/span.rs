//! Source locations.

use std::ops::Range;

/// A byte range in one source file. Small and `Copy`, on every AST node.
///
/// Spans are locations, not content: two spans always compare equal, so
/// that two trees with the same content are equal wherever they were parsed
/// from (`parse(print(ast)) == ast`). Use [`Span::same_location`] to compare
/// positions.
#[derive(Debug, Clone, Copy, Default, Eq)]
pub struct Span {
    pub start: u32,
    pub end: u32,
}

impl PartialEq for Span {
    fn eq(&self, _: &Self) -> bool {
        true
    }
}

impl std::hash::Hash for Span {
    fn hash<H: std::hash::Hasher>(&self, _: &mut H) {}
}

impl Span {
    /// The span of nodes that analysis creates: they have no source text;
    /// their provenance is in the `evidence` block.
    pub const DETACHED: Span = Span { start: 0, end: 0 };

    pub fn new(range: Range<usize>) -> Span {
        // Source files are far below 4 GiB; saturate rather than wrap.
        let clamp = |x: usize| u32::try_from(x).unwrap_or(u32::MAX);
        Span {
            start: clamp(range.start),
            end: clamp(range.end),
        }
    }

    pub fn range(self) -> Range<usize> {
        self.start as usize..self.end as usize
    }

    pub fn same_location(self, other: Span) -> bool {
        self.start == other.start && self.end == other.end
    }

    /// The smallest span that covers both.
    pub fn to(self, other: Span) -> Span {
        Span {
            start: self.start.min(other.start),
            end: self.end.max(other.end),
        }
    }

    pub fn contains(self, offset: u32) -> bool {
        self.start <= offset && offset < self.end
    }
}

impl From<chumsky::span::SimpleSpan> for Span {
    fn from(s: chumsky::span::SimpleSpan) -> Span {
        Span::new(s.start..s.end)
    }
}
