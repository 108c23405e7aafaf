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
