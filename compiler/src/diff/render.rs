//! The diff as text for a reviewer: one line per change, subtasks marked
//! `+` added, `-` removed, `~` changed, new diagnostics marked `!`.

use super::{Change, Diff, Finding, Status, SubtaskDiff};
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

fn body(out: &mut String, changes: &[Change], new: &[Finding], resolved: &[Finding]) {
    for c in changes {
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
