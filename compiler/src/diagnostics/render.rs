//! Rendering diagnostics with ariadne. Spans are byte offsets, so reports
//! use ariadne's byte index type; the code is printed in the message.

use super::{Diagnostic, Severity};
use ariadne::{Config, IndexType, Label, Report, ReportKind, Source};

/// Renders one diagnostic against `source` (named `file` in the report).
/// `color` is off for files and snapshots, on for terminals.
pub fn render(diagnostic: &Diagnostic, file: &str, source: &str, color: bool) -> String {
    let kind = match diagnostic.severity {
        Severity::Error => ReportKind::Error,
        Severity::Warning => ReportKind::Warning,
    };
    let clamp = |r: std::ops::Range<usize>| r.start.min(source.len())..r.end.min(source.len());
    let primary = clamp(diagnostic.primary_span().range());
    let mut report = Report::build(kind, (file, primary))
        .with_config(
            Config::new()
                .with_index_type(IndexType::Byte)
                .with_color(color),
        )
        .with_message(format!("[{}] {}", diagnostic.code.id(), diagnostic.message));
    for (i, label) in diagnostic.labels.iter().enumerate() {
        let mut l = Label::new((file, clamp(label.span.range()))).with_message(&label.message);
        if i == 0 {
            l = l.with_priority(1);
        }
        report = report.with_label(l);
    }
    for note in &diagnostic.notes {
        report = report.with_note(note);
    }
    if let Some(help) = &diagnostic.help {
        report = report.with_help(help);
    }
    let mut out = Vec::new();
    // Writing into a Vec cannot fail.
    let _ = report
        .finish()
        .write((file, Source::from(source)), &mut out);
    String::from_utf8_lossy(&out).into_owned()
}

/// Renders all diagnostics, in source order.
pub fn render_all(diagnostics: &[Diagnostic], file: &str, source: &str, color: bool) -> String {
    let mut sorted: Vec<&Diagnostic> = diagnostics.iter().collect();
    sorted.sort_by_key(|d| (d.primary_span().start, d.code));
    sorted
        .iter()
        .map(|d| render(d, file, source, color))
        .collect()
}

/// A 1-based line and column (in characters) of a byte offset.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
pub struct Position {
    pub line: usize,
    pub column: usize,
}

/// The position of byte `offset` in `source` (clamped to its length).
pub fn position(source: &str, offset: usize) -> Position {
    let mut offset = offset.min(source.len());
    while !source.is_char_boundary(offset) {
        offset -= 1;
    }
    let before = &source[..offset];
    let line_start = before.rfind('\n').map_or(0, |i| i + 1);
    Position {
        line: before.matches('\n').count() + 1,
        column: before[line_start..].chars().count() + 1,
    }
}

/// A secondary span of a located diagnostic.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Related {
    pub line: usize,
    pub column: usize,
    pub end: Position,
    pub message: String,
}

/// A diagnostic with line and column numbers, as tools want it (the
/// `--format json` objects, one per diagnostic).
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Located {
    pub code: &'static str,
    pub severity: &'static str,
    pub file: String,
    pub line: usize,
    pub column: usize,
    pub end: Position,
    pub message: String,
    pub help: Option<String>,
    pub notes: Vec<String>,
    pub related: Vec<Related>,
}

fn severity(s: Severity) -> &'static str {
    match s {
        Severity::Error => "error",
        Severity::Warning => "warning",
    }
}

/// Locates a diagnostic in `source`.
pub fn locate(diagnostic: &Diagnostic, file: &str, source: &str) -> Located {
    let span = diagnostic.primary_span();
    let start = position(source, span.start as usize);
    let related = diagnostic
        .labels
        .iter()
        .skip(1)
        .map(|l| {
            let p = position(source, l.span.start as usize);
            Related {
                line: p.line,
                column: p.column,
                end: position(source, l.span.end as usize),
                message: l.message.clone(),
            }
        })
        .collect();
    Located {
        code: diagnostic.code.id(),
        severity: severity(diagnostic.severity),
        file: file.to_string(),
        line: start.line,
        column: start.column,
        end: position(source, span.end as usize),
        message: diagnostic.message.clone(),
        help: diagnostic.help.clone(),
        notes: diagnostic.notes.clone(),
        related,
    }
}

/// One line per diagnostic, `file:line:col: severity[CODE]: message`, the
/// form editors' problem matchers (vim's errorformat, emacs' compile mode,
/// VS Code's `$gcc`-like matchers) read.
pub fn render_short(diagnostics: &[Diagnostic], file: &str, source: &str) -> String {
    let mut sorted: Vec<&Diagnostic> = diagnostics.iter().collect();
    sorted.sort_by_key(|d| (d.primary_span().start, d.code));
    sorted
        .iter()
        .map(|d| {
            let l = locate(d, file, source);
            format!(
                "{}:{}:{}: {}[{}]: {}\n",
                l.file, l.line, l.column, l.severity, l.code, l.message
            )
        })
        .collect()
}
