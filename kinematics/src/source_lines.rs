//! Lines in the URDF text for error messages: urdf-rs keeps no positions, so
//! the line of a named element, or of the likely cause of a parse error, is
//! found again by a light scan of the text (no second XML parser).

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

/// The 1-based line of the `<element ... name="NAME"` start tag.
pub(crate) fn line_of(text: &str, element: &str, name: &str) -> Option<usize> {
    let double = format!("name=\"{name}\"");
    let single = format!("name='{name}'");
    tags(text)
        .find(|t| {
            !t.closing
                && t.name == element
                && (t.body.contains(&double) || t.body.contains(&single))
        })
        .map(|t| line_at(text, t.at))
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
