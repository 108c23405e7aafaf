//! Movemaster diagnostics are data, like the compiler's: a code, a message,
//! the script span from the plan's `Source`, notes and a help line. Only
//! [`render`] knows about ariadne; it prints the code in the message.

use super::codes::MCode;
use ariadne::{Config, IndexType, Label, Report, ReportKind, Source as AriadneSource};
use phd_compiler::plan::Source;

#[derive(Debug, Clone, PartialEq)]
pub struct MDiagnostic {
    pub code: MCode,
    pub message: String,
    /// Where in the script; `None` for whole-plan problems.
    pub source: Option<Source>,
    pub label: String,
    pub notes: Vec<String>,
    pub help: Option<String>,
}

impl MDiagnostic {
    pub fn new(code: MCode, source: Option<Source>, message: impl Into<String>) -> MDiagnostic {
        MDiagnostic {
            code,
            message: message.into(),
            source,
            label: "here".into(),
            notes: Vec::new(),
            help: None,
        }
    }

    pub fn with_label(mut self, label: impl Into<String>) -> MDiagnostic {
        self.label = label.into();
        self
    }

    pub fn with_note(mut self, note: impl Into<String>) -> MDiagnostic {
        self.notes.push(note.into());
        self
    }

    pub fn with_help(mut self, help: impl Into<String>) -> MDiagnostic {
        self.help = Some(help.into());
        self
    }
}

/// Renders one diagnostic against the script `source` named `file`.
pub fn render(d: &MDiagnostic, file: &str, source: &str, color: bool) -> String {
    let clamp = |a: u32, b: u32| (a as usize).min(source.len())..(b as usize).min(source.len());
    let span = d.source.map_or(0..0, |s| clamp(s.start, s.end));
    let mut report = Report::build(ReportKind::Error, (file, span.clone()))
        .with_config(
            Config::new()
                .with_index_type(IndexType::Byte)
                .with_color(color),
        )
        .with_message(format!("[{}] {}", d.code.id(), d.message));
    if d.source.is_some() {
        report = report.with_label(Label::new((file, span)).with_message(&d.label));
    }
    for note in &d.notes {
        report = report.with_note(note);
    }
    if let Some(help) = &d.help {
        report = report.with_help(help);
    }
    let mut out = Vec::new();
    // Writing into a Vec cannot fail.
    let _ = report
        .finish()
        .write((file, AriadneSource::from(source)), &mut out);
    String::from_utf8_lossy(&out).into_owned()
}

/// Renders all, in source order.
pub fn render_all(ds: &[MDiagnostic], file: &str, source: &str, color: bool) -> String {
    let mut sorted: Vec<&MDiagnostic> = ds.iter().collect();
    sorted.sort_by_key(|d| (d.source.map_or(0, |s| s.start), d.code));
    sorted
        .iter()
        .map(|d| render(d, file, source, color))
        .collect()
}
