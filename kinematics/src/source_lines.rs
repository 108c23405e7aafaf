//! Lines in the URDF text for error messages: urdf-rs keeps no positions, so
//! the line of a named element, or of the likely cause of a parse error, is
//! found again by a light scan of the text (no second XML parser).

use std::collections::HashMap;

use crate::error::ModelError;
use crate::{MAX_URDF_BYTES, MAX_URDF_DEPTH};

/// Attributes whose values are numbers (or lists of numbers) in URDF.
const NUMERIC_ATTRIBUTES: &[&str] = &[
    "xyz",
    "rpy",
    "lower",
    "upper",
    "effort",
    "velocity",
    "value",
    "ixx",
    "ixy",
    "ixz",
    "iyy",
    "iyz",
    "izz",
    "radius",
    "length",
    "size",
    "scale",
    "rgba",
    "multiplier",
    "offset",
    "damping",
    "friction",
];

fn line_at(text: &str, byte: usize) -> usize {
    text[..byte.min(text.len())].matches('\n').count() + 1
}

/// One tag of the text: its byte offset, name, and whether it closes or is
/// self-closing. Comments, declarations and processing instructions are
/// skipped.
struct Tag<'a> {
    at: usize,
    name: &'a str,
    body: &'a str,
    closing: bool,
    self_closing: bool,
}

fn tags(text: &str) -> impl Iterator<Item = Tag<'_>> {
    let mut from = 0;
    std::iter::from_fn(move || loop {
        let start = from + text[from..].find('<')?;
        let rest = &text[start..];
        let skip_to = |end: &str| rest.find(end).map(|e| start + e + end.len());
        if rest.starts_with("<!--") {
            from = skip_to("-->")?;
            continue;
        }
        if rest.starts_with("<?") || rest.starts_with("<!") {
            from = skip_to(">")?;
            continue;
        }
        let end = rest.find('>').map_or(text.len(), |e| start + e);
        from = (end + 1).min(text.len());
        let inner = &text[start + 1..end];
        let closing = inner.starts_with('/');
        let self_closing = inner.ends_with('/');
        let inner = inner.trim_start_matches('/').trim_end_matches('/');
        let name_end = inner
            .find(|c: char| c.is_whitespace())
            .unwrap_or(inner.len());
        return Some(Tag {
            at: start,
            name: &inner[..name_end],
            body: &inner[name_end..],
            closing,
            self_closing,
        });
    })
}

/// The value of the `name` attribute in a tag's body.
fn name_attribute(body: &str) -> Option<&str> {
    let mut rest = body;
    while let Some(i) = rest.find("name=") {
        let preceded = rest[..i]
            .chars()
            .next_back()
            .is_none_or(char::is_whitespace);
        let after = &rest[i + 5..];
        if preceded {
            let quote = after.chars().next().filter(|c| *c == '"' || *c == '\'')?;
            return after[1..].split(quote).next();
        }
        rest = after;
    }
    None
}

/// Lines of named start tags, found in one pass over the text (a lookup
/// per joint of a scan from the start was quadratic: 20 000 joints took
/// 89 s).
pub(crate) struct SourceIndex {
    named: HashMap<(String, String), usize>,
}

impl SourceIndex {
    pub(crate) fn new(text: &str) -> Self {
        let starts: Vec<usize> = std::iter::once(0)
            .chain(text.match_indices('\n').map(|(i, _)| i + 1))
            .collect();
        let mut named = HashMap::new();
        for t in tags(text).filter(|t| !t.closing) {
            if let Some(name) = name_attribute(t.body) {
                let line = starts.partition_point(|&s| s <= t.at);
                named
                    .entry((t.name.to_string(), name.to_string()))
                    .or_insert(line);
            }
        }
        SourceIndex { named }
    }

    /// The 1-based line of the first `<element ... name="NAME"` start tag.
    pub(crate) fn line_of(&self, element: &str, name: &str) -> Option<usize> {
        self.named
            .get(&(element.to_string(), name.to_string()))
            .copied()
    }
}

/// Refuses a text too large or nested too deep to hand to the XML reader.
pub(crate) fn check_bounds(text: &str) -> Result<(), ModelError> {
    if text.len() > MAX_URDF_BYTES {
        return Err(ModelError::TooLarge { bytes: text.len() });
    }
    let mut depth = 0usize;
    for tag in tags(text) {
        if tag.closing {
            depth = depth.saturating_sub(1);
        } else if !tag.self_closing {
            depth += 1;
            if depth > MAX_URDF_DEPTH {
                return Err(ModelError::TooDeep {
                    line: line_at(text, tag.at),
                });
            }
        }
    }
    Ok(())
}

/// The line most likely to hold the cause of a urdf-rs parse error.
pub(crate) fn locate_parse_error(text: &str, message: &str) -> Option<usize> {
    mismatched_tag(text)
        .or_else(|| bad_number(text))
        .or_else(|| missing_child(text, message))
}

/// A closing tag that does not match the open one, or a tag never closed.
fn mismatched_tag(text: &str) -> Option<usize> {
    let mut open: Vec<(&str, usize)> = Vec::new();
    for tag in tags(text) {
        if tag.closing {
            match open.pop() {
                Some((name, _)) if name == tag.name => {}
                _ => return Some(line_at(text, tag.at)),
            }
        } else if !tag.self_closing {
            open.push((tag.name, tag.at));
        }
    }
    open.first().map(|(_, at)| line_at(text, *at))
}

/// A numeric attribute whose value does not parse as numbers.
fn bad_number(text: &str) -> Option<usize> {
    for tag in tags(text).filter(|t| !t.closing) {
        for attr in NUMERIC_ATTRIBUTES {
            for quote in ['"', '\''] {
                let key = format!(" {attr}={quote}");
                let Some(start) = tag.body.find(&key).map(|s| s + key.len()) else {
                    continue;
                };
                let value = tag.body[start..].split(quote).next().unwrap_or("");
                if value.split_whitespace().any(|v| v.parse::<f64>().is_err()) {
                    return Some(line_at(text, tag.at));
                }
            }
        }
    }
    None
}

/// For "missing field `X`": the first joint without an `<X>` child element.
fn missing_child(text: &str, message: &str) -> Option<usize> {
    let field = message.split('`').nth(1)?;
    let mut current: Option<(usize, bool)> = None;
    for tag in tags(text) {
        match (tag.name, tag.closing) {
            ("joint", false) if !tag.self_closing => current = Some((tag.at, false)),
            ("joint", true) => {
                if let Some((at, false)) = current {
                    return Some(line_at(text, at));
                }
                current = None;
            }
            (name, false) if name == field => {
                if let Some((_, seen)) = current.as_mut() {
                    *seen = true;
                }
            }
            _ => {}
        }
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_index_finds_the_first_named_tag_and_bounds_are_checked() {
        let text = "<robot name=\"r\">\n<link name=\"a\"/>\n<joint type=\"fixed\" name='j'>\n</joint>\n<link name=\"a\"/>\n</robot>\n";
        let index = SourceIndex::new(text);
        assert_eq!(index.line_of("link", "a"), Some(2));
        assert_eq!(index.line_of("joint", "j"), Some(3));
        assert_eq!(index.line_of("joint", "a"), None);
        assert!(check_bounds(text).is_ok());
        let deep = format!("{}{}", "<a>\n".repeat(65), "</a>".repeat(65));
        assert!(matches!(
            check_bounds(&deep),
            Err(ModelError::TooDeep { line: 65 })
        ));
        let chain: String = (0..20_000)
            .map(|i| format!("<joint name=\"j{i}\" type=\"revolute\">\n</joint>\n"))
            .collect();
        let started = std::time::Instant::now();
        let index = SourceIndex::new(&chain);
        for i in (0..20_000).step_by(997) {
            assert_eq!(index.line_of("joint", &format!("j{i}")), Some(2 * i + 1));
        }
        // One pass: well under a second for 20 000 joints (was 89 s).
        assert!(started.elapsed().as_secs_f64() < 5.0);
    }
}
