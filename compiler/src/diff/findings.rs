//! The diagnostics an edit introduces or removes: both scripts go through
//! the whole check pipeline (`check::check_all`: names, units, values, and
//! the evidence re-derivation of eq. 3.26/3.29/3.33 and §5.2), and each
//! diagnostic is attached to the subtask whose statement holds it.

use super::matching::Pairing;
use super::task::Sub;
use super::{Diff, Finding, Status};
use crate::check::{check_all, Against};
use crate::diagnostics::Diagnostic;

/// A diagnostic with the index of its subtask, if it lies inside one.
struct Located<'a> {
    diagnostic: &'a Diagnostic,
    subtask: Option<usize>,
}

fn locate<'a>(diagnostics: &'a [Diagnostic], subs: &[Sub<'_>]) -> Vec<Located<'a>> {
    diagnostics
        .iter()
        .map(|d| {
            let at = d.primary_span();
            Located {
                diagnostic: d,
                subtask: subs.iter().position(|s| {
                    at.start >= s.span.start && at.start < s.span.end.max(s.span.start + 1)
                }),
            }
        })
        .collect()
}

fn line(source: &str, offset: u32) -> u32 {
    let end = (offset as usize).min(source.len());
    source.as_bytes()[..end]
        .iter()
        .filter(|&&b| b == b'\n')
        .count() as u32
        + 1
}

fn finding(d: &Diagnostic, source: &str) -> Finding {
    Finding {
        code: d.code.id(),
        message: d.message.clone(),
        line: line(source, d.primary_span().start),
        help: d.help.clone(),
    }
}

/// Whether `x` (one script) is `y` (the other): the same code on the
/// matched subtask, and the same message once subtask names are mapped.
fn same(x: &Located<'_>, x_name: Option<&str>, y: &Located<'_>, y_name: Option<&str>) -> bool {
    if x.diagnostic.code != y.diagnostic.code {
        return false;
    }
    match (x_name, y_name) {
        (Some(nx), Some(ny)) => {
            x.diagnostic
                .message
                .replace(&format!("`{nx}`"), &format!("`{ny}`"))
                == y.diagnostic.message
        }
        (None, None) => x.diagnostic.message == y.diagnostic.message,
        _ => false,
    }
}

/// Runs the checks on both scripts and records, on each subtask entry of
/// `out` (still unfiltered), the diagnostics that are new and those fixed.
pub(super) fn attach(
    out: &mut Diff,
    (source_a, subs_a): (&str, &[Sub<'_>]),
    (source_b, subs_b): (&str, &[Sub<'_>]),
    pairing: &Pairing,
    b_lowers: bool,
    against: &Against<'_>,
) {
    let (diags_a, diags_b) = (check_all(source_a, against), check_all(source_b, against));
    let (la, lb) = (locate(&diags_a, subs_a), locate(&diags_b, subs_b));
    // Where a diagnostic of the first script would be in the second:
    // None at task level, Some(None) when its subtask was removed.
    let in_b = |x: &Located<'_>| x.subtask.map(|i| pairing.a_to_b[i]);
    let name_a = |x: &Located<'_>| x.subtask.map(|i| subs_a[i].name());
    let name_b = |y: &Located<'_>| y.subtask.map(|j| subs_b[j].name());
    // Pair equal diagnostics one to one: three E0301 where there were two is one new.
    let mut used = vec![false; la.len()];
    let mut new = Vec::new();
    for y in &lb {
        let partner = (0..la.len()).find(|&k| {
            let on_same = match (in_b(&la[k]), y.subtask) {
                (Some(Some(j)), Some(m)) => j == m,
                (None, None) => true,
                _ => false,
            };
            !used[k] && on_same && same(&la[k], name_a(&la[k]), y, name_b(y))
        });
        match partner {
            Some(k) => used[k] = true,
            None => new.push(y),
        }
    }
    for y in new {
        let f = finding(y.diagnostic, source_b);
        match name_b(y) {
            Some(name) => entry(out, name).new_diagnostics.push(f),
            None => out.new_diagnostics.push(f),
        }
    }
    if !b_lowers {
        // The second script's checks stopped early: absence proves nothing.
        return;
    }
    for (x, _) in la.iter().zip(&used).filter(|(_, &u)| !u) {
        let f = finding(x.diagnostic, source_a);
        match in_b(x) {
            Some(Some(j)) => entry(out, subs_b[j].name()).resolved_diagnostics.push(f),
            None => out.resolved_diagnostics.push(f),
            // Its subtask was removed; its diagnostics went with it.
            Some(None) => {}
        }
    }
}

/// The entry of a subtask of the second script.
fn entry<'a>(out: &'a mut Diff, name: &str) -> &'a mut super::SubtaskDiff {
    let k = out
        .subtasks
        .iter()
        .position(|s| s.name == name && s.status != Status::Removed)
        .unwrap_or_else(|| {
            // Every subtask of the second script has an entry before filtering.
            out.subtasks.push(super::SubtaskDiff {
                name: name.to_string(),
                status: Status::Matched,
                renamed_from: None,
                moved: None,
                changes: Vec::new(),
                new_diagnostics: Vec::new(),
                resolved_diagnostics: Vec::new(),
            });
            out.subtasks.len() - 1
        });
    &mut out.subtasks[k]
}
