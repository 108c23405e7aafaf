//! Building AST nodes in code (the analysis does, from demonstrations): the
//! nodes carry [`Span::DETACHED`], since they come from no source text, and
//! numbers are rounded to what a person reads and edits.

use super::ast::*;
use super::Span;

const D: Span = Span::DETACHED;

pub fn ident(name: &str) -> Ident {
    Ident {
        name: name.to_string(),
        span: D,
    }
}

pub fn unit(text: &str) -> Option<UnitName> {
    Some(UnitName {
        text: text.to_string(),
        span: D,
    })
}

/// `value unit`; `unit` "" for a unitless number.
pub fn quantity(value: f64, unit_text: &str) -> Quantity {
    Quantity {
        value,
        unit: if unit_text.is_empty() {
            None
        } else {
            unit(unit_text)
        },
        span: D,
    }
}

pub fn vector(components: &[f64]) -> Vector {
    Vector {
        components: components.to_vec(),
        span: D,
    }
}

pub fn vector_quantity(components: &[f64], unit_text: &str) -> VectorQuantity {
    VectorQuantity {
        vector: vector(components),
        unit: unit(unit_text),
        span: D,
    }
}

/// `key value unit` in an `evidence` block.
pub fn evidence_entry(key: &str, value: f64, unit_text: &str) -> EvidenceEntry {
    EvidenceEntry {
        key: ident(key),
        value: EvidenceValue::Scalar(quantity(value, unit_text)),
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

/// Rounds to `digits` significant digits (at least the unit's integer part):
/// what the analysis writes is read and edited by people.
pub fn significant(value: f64, digits: i32) -> f64 {
    if value == 0.0 || !value.is_finite() {
        return value;
    }
    let magnitude = value.abs().log10().floor() as i32;
    let scale = 10f64.powi(digits - 1 - magnitude);
    (value * scale).round() / scale
}

/// Rounds to a multiple of `step` (e.g. 0.001 mm).
pub fn to_step(value: f64, step: f64) -> f64 {
    let r = (value / step).round() * step;
    // Keep printed digits short: 0.1 + 0.2 style noise.
    let decimals = (-step.log10()).ceil().max(0.0) as i32;
    let scale = 10f64.powi(decimals);
    (r * scale).round() / scale
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn significant_digits() {
        assert_eq!(significant(0.81234, 2), 0.81);
        assert_eq!(significant(1234.5, 2), 1200.0);
        assert_eq!(significant(-0.0004567, 3), -0.000457);
        assert_eq!(significant(0.0, 3), 0.0);
    }

    #[test]
    fn steps() {
        assert_eq!(to_step(12.34567, 0.001), 12.346);
        assert_eq!(to_step(0.30000000000000004, 0.1), 0.3);
        assert_eq!(to_step(17.0, 5.0), 15.0);
    }

    #[test]
    fn comments_are_line_comments() {
        let c = comment_lines("first\nsecond");
        assert_eq!(c.len(), 2);
        assert_eq!(c[0].text, "// first");
    }
}
