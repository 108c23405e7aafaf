//! Building AST nodes in code (the analysis does, from demonstrations): the
//! nodes carry [`Span::DETACHED`], since they come from no source text, and
//! every number goes through the one number policy ([`number`]): rounded by
//! what it measures, never `-0`, never NaN or infinite.

mod number;

pub use number::{direction_components, rounded, BuildError, Measure, Rounding};

use super::ast::*;
use super::Span;

const D: Span = Span::DETACHED;

pub fn ident(name: &str) -> Ident {
    Ident {
        name: name.to_string(),
        span: D,
    }
}

/// The unit a measure is written in (`mm` for a length).
pub fn unit(measure: Measure) -> Option<UnitName> {
    measure.unit().map(|text| UnitName {
        text: text.into(),
        span: D,
    })
}

/// `value unit`, rounded to the nearest value the policy writes.
pub fn quantity(value: f64, measure: Measure) -> Result<Quantity, BuildError> {
    bound(value, measure, Rounding::Nearest)
}

/// `value unit`, rounded on the side `rounding` asks: a bound or threshold
/// that must stay on its side of what it was derived from.
pub fn bound(value: f64, measure: Measure, rounding: Rounding) -> Result<Quantity, BuildError> {
    Ok(Quantity {
        value: rounded(value, measure, rounding)?,
        unit: unit(measure),
        span: D,
    })
}

/// A vector of `measure` components (a position, a point of a path).
pub fn vector(components: &[f64], measure: Measure) -> Result<Vector, BuildError> {
    Ok(Vector {
        components: components
            .iter()
            .map(|&c| rounded(c, measure, Rounding::Nearest))
            .collect::<Result<_, _>>()?,
        span: D,
    })
}

/// A unit direction: `components` normalised, each rounded to 0.001.
pub fn direction(components: &[f64]) -> Result<Vector, BuildError> {
    Ok(Vector {
        components: direction_components(components)?,
        span: D,
    })
}

/// `[x, y, z] unit`.
pub fn vector_quantity(components: &[f64], measure: Measure) -> Result<VectorQuantity, BuildError> {
    Ok(VectorQuantity {
        vector: vector(components, measure)?,
        unit: unit(measure),
        span: D,
    })
}

/// `path [p, ...] mm [in FRAME] buffer b mm`. Points that round to the
/// same one say nothing twice and are written once.
pub fn path<'a>(
    points: impl IntoIterator<Item = &'a [f64]>,
    frame: Option<&str>,
    buffer_mm: f64,
) -> Result<Path, BuildError> {
    let mut rounded: Vec<Vector> = points
        .into_iter()
        .map(|p| vector(p, Measure::Length))
        .collect::<Result<_, _>>()?;
    rounded.dedup_by(|a, b| a.components == b.components);
    Ok(Path {
        points: rounded,
        unit: unit(Measure::Length),
        frame: frame.map(ident),
        buffer: quantity(buffer_mm, Measure::Length)?,
        span: D,
    })
}

/// `key value unit` in an `evidence` block.
pub fn evidence_entry(
    key: &str,
    value: f64,
    measure: Measure,
) -> Result<EvidenceEntry, BuildError> {
    Ok(evidence_quantity(key, quantity(value, measure)?))
}

/// `key value unit` of a value already rounded (a directed bound).
pub fn evidence_quantity(key: &str, value: Quantity) -> EvidenceEntry {
    EvidenceEntry {
        key: ident(key),
        value: EvidenceValue::Scalar(value),
        span: D,
    }
}

pub fn item<K>(kind: K) -> Item<K> {
    Item::new(kind, D)
}

/// An item with a `// …` comment on the line above it.
pub fn commented<K>(kind: K, comment: &str) -> Item<K> {
    let mut item = Item::new(kind, D);
    item.comments.leading = comment_lines(comment);
    item
}

/// `// ` line comments, one per line of `text`.
pub fn comment_lines(text: &str) -> Vec<Comment> {
    text.lines()
        .map(|line| Comment {
            kind: CommentKind::Line,
            text: format!("// {line}").trim_end().to_string(),
            span: D,
        })
        .collect()
}

pub fn block<K>(items: Vec<Item<K>>) -> Block<K> {
    Block::new(items, D)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn comments_are_line_comments() {
        let c = comment_lines("first\nsecond");
        assert_eq!(c.len(), 2);
        assert_eq!(c[0].text, "// first");
    }
}
