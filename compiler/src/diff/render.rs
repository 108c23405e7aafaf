//! The diff as text for a reviewer: one line per change, subtasks marked
//! `+` added, `-` removed, `~` changed, new diagnostics marked `!`.

use super::{Change, Diff, Finding, Part, Status, SubtaskDiff};
use std::fmt::Write;

/// Renders a diff of `name_a` to `name_b`; plain text, no colour.
pub fn render_text(diff: &Diff, name_a: &str, name_b: &str) -> String {
    let mut out = format!("--- {name_a}\n+++ {name_b}\n");
    if diff.is_empty() {
        out.push_str("no semantic change\n");
        return out;
    }
    let count = |f: fn(&SubtaskDiff) -> bool| diff.subtasks.iter().filter(|d| f(d)).count();
    let new = diff.new_diagnostics.len()
        + diff
            .subtasks
            .iter()
            .map(|s| s.new_diagnostics.len())
            .sum::<usize>();
    let _ = writeln!(
        out,
        "subtasks: {} added, {} removed, {} renamed, {} moved, {} changed; {new} new diagnostic(s)",
        count(|d| d.status == Status::Added),
        count(|d| d.status == Status::Removed),
        count(|d| d.renamed_from.is_some()),
        count(|d| d.moved.is_some()),
        count(|d| d.status == Status::Matched && !d.changes.is_empty()),
    );
    if !diff.task.is_empty()
        || !diff.new_diagnostics.is_empty()
        || !diff.resolved_diagnostics.is_empty()
    {
        out.push_str("~ task\n");
        body(
            &mut out,
            &diff.task,
            &diff.new_diagnostics,
            &diff.resolved_diagnostics,
        );
    }
    for s in &diff.subtasks {
        heading(&mut out, s);
        body(
            &mut out,
            &s.changes,
            &s.new_diagnostics,
            &s.resolved_diagnostics,
        );
    }
    out
}

fn heading(out: &mut String, s: &SubtaskDiff) {
    let mut notes = Vec::new();
    let mark = match s.status {
        Status::Added => {
            notes.push("added".to_string());
            '+'
        }
        Status::Removed => {
            notes.push("removed".to_string());
            '-'
        }
        Status::Matched => '~',
    };
    if let Some(from) = &s.renamed_from {
        notes.push(format!("renamed from `{from}`"));
    }
    if let Some(m) = s.moved {
        notes.push(format!("moved from position {} to {}", m.from, m.to));
    }
    if s.status == Status::Matched && !s.changes.is_empty() {
        notes.push(format!("{} change(s)", s.changes.len()));
    }
    let _ = writeln!(out, "{mark} subtask `{}`: {}", s.name, notes.join(", "));
}

/// Evidence is what the analysis measured: an edit or a removal is not an
/// ordinary change, it changes what the bounds are checked against.
fn evidence_line(c: &Change) -> Option<String> {
    if c.part != Part::Evidence {
        return None;
    }
    Some(match (&c.before, &c.after) {
        (Some(b), Some(a)) => format!(
            "  ! {} edited: {b} -> {a}; the analysis measured {b}, and the bounds are now checked against {a}",
            c.what
        ),
        (Some(b), None) => format!(
            "  ! {} removed (the analysis measured {b}): bounds and thresholds that need it are no longer checked",
            c.what
        ),
        (None, Some(a)) => format!("  ! {} added by hand: {a}, not measured by the analysis", c.what),
        (None, None) => return None,
    })
}

fn body(out: &mut String, changes: &[Change], new: &[Finding], resolved: &[Finding]) {
    for c in changes {
        if let Some(line) = evidence_line(c) {
            let _ = writeln!(out, "{line}");
            continue;
        }
        let _ = match (&c.before, &c.after) {
            (Some(b), Some(a)) => writeln!(out, "    {}: {b} -> {a}", c.what),
            (None, Some(a)) => writeln!(out, "    {}: added {a}", c.what),
            (Some(b), None) => writeln!(out, "    {}: removed {b}", c.what),
            (None, None) => Ok(()),
        };
    }
    for f in new {
        let _ = writeln!(out, "  ! new [{}] line {}: {}", f.code, f.line, f.message);
        if let Some(help) = &f.help {
            let _ = writeln!(out, "      help: {help}");
        }
    }
    for f in resolved {
        let _ = writeln!(
            out,
            "    fixed [{}] (was line {}): {}",
            f.code, f.line, f.message
        );
    }
}

/// Renders a diff as Markdown, for a pull-request comment: a heading, a
/// table of the subtasks touched, and the changes and new diagnostics.
pub fn render_markdown(diff: &Diff, name_a: &str, name_b: &str) -> String {
    let mut out = format!("### `phd diff` {name_a} → {name_b}\n\n");
    if diff.is_empty() {
        out.push_str("No semantic change.\n");
        return out;
    }
    let text = render_text(diff, name_a, name_b);
    let new: usize = diff.new_diagnostics.len()
        + diff
            .subtasks
            .iter()
            .map(|s| s.new_diagnostics.len())
            .sum::<usize>();
    if new > 0 {
        let _ = writeln!(out, "> [!WARNING]\n> {new} new diagnostic(s)\n");
    }
    out.push_str("| subtask | status | changes |\n|---|---|---|\n");
    for s in &diff.subtasks {
        let status = match s.status {
            Status::Added => "added",
            Status::Removed => "removed",
            Status::Matched if s.renamed_from.is_some() => "renamed",
            Status::Matched => "changed",
        };
        let _ = writeln!(out, "| `{}` | {status} | {} |", s.name, s.changes.len());
    }
    // The text lines after the header, as a code block.
    let details: Vec<&str> = text.lines().skip(2).collect();
    let _ = write!(out, "\n```text\n{}\n```\n", details.join("\n"));
    out
}
