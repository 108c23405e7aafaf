//! A semantic diff of two task scripts, for reviewing hand edits: which
//! subtasks were added, removed, renamed or moved, what changed inside each
//! one with units normalised (`20 mm/s` and `0.02 m/s` are no change), and
//! which diagnostics the edit introduces — a stiffness outside what its
//! evidence allows (E0306), a threshold under the steady-state maximum
//! (E0307). Comments and layout are never a change.
//!
//! Values are compared on the tree, normalised; where both scripts lower to
//! a plan, a difference of notation that lowers to the same plan (`move along
//! direction` and the same vector written out, `x > 0.8` and `x >= 0.8`
//! N/mm) is no change either.

mod align;
mod comply;
mod findings;
mod lowered;
mod matching;
mod normalise;
mod recovery;
mod render;
mod subtask;
mod task;
mod termination;

pub use render::{render_markdown, render_text};

use crate::check::Against;
use crate::diagnostics::Diagnostic;
use serde::Serialize;

/// What a change is about.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Part {
    /// Task-level: name, robot, tool, supervise, grips.
    Task,
    Motion,
    Speed,
    Comply,
    Until,
    /// `limit distance`.
    Limit,
    Evidence,
    /// `on failure`, a subtask's or the task's.
    Recovery,
}

/// One change: `before` is absent for an addition, `after` for a removal.
/// Both are written as in the scripts, with the base-unit value beside a
/// value whose unit differs between the two.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Change {
    pub part: Part,
    /// What changed, e.g. `speed`, `stiffness y`, `path point 2`, `evidence f_max`.
    pub what: String,
    pub before: Option<String>,
    pub after: Option<String>,
}

/// A diagnostic one side has and the other has not.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Finding {
    /// The stable code, `E0306`.
    pub code: &'static str,
    pub message: String,
    /// 1-based line in the script that has it.
    pub line: u32,
    pub help: Option<String>,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Status {
    /// Only in the second script.
    Added,
    /// Only in the first script.
    Removed,
    /// In both (by name, or renamed with equal or close content).
    Matched,
}

/// A subtask that moved: 1-based positions among the subtasks of each script.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
pub struct Moved {
    pub from: usize,
    pub to: usize,
}

/// One subtask with a difference. Unchanged subtasks are not listed.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SubtaskDiff {
    /// Its name in the second script (in the first, when removed).
    pub name: String,
    pub status: Status,
    pub renamed_from: Option<String>,
    pub moved: Option<Moved>,
    /// For an added subtask, its content; for a removed one, nothing.
    pub changes: Vec<Change>,
    /// Diagnostics of the second script on this subtask that the first has not.
    pub new_diagnostics: Vec<Finding>,
    /// Diagnostics of the first script on this subtask that are gone.
    pub resolved_diagnostics: Vec<Finding>,
}

/// The semantic difference between two scripts.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Diff {
    pub task: Vec<Change>,
    /// In the second script's order, removed subtasks where they were.
    pub subtasks: Vec<SubtaskDiff>,
    /// New diagnostics outside any subtask.
    pub new_diagnostics: Vec<Finding>,
    pub resolved_diagnostics: Vec<Finding>,
}

impl Diff {
    /// True when the scripts mean the same: exit status 0 of `phd diff`.
    pub fn is_empty(&self) -> bool {
        self.task.is_empty()
            && self.subtasks.is_empty()
            && self.new_diagnostics.is_empty()
            && self.resolved_diagnostics.is_empty()
    }
}

/// Which of the two scripts.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Side {
    A,
    B,
}

/// A script that does not parse has no meaning to compare.
#[derive(Debug)]
pub enum DiffError {
    Syntax {
        side: Side,
        diagnostics: Vec<Diagnostic>,
    },
}

/// Diffs two sources: the first is the script before the edit. The
/// diagnostics compared are those of the robot-free checks.
pub fn diff(a: &str, b: &str) -> Result<Diff, DiffError> {
    diff_against(a, b, &Against::default())
}

/// Diffs two sources, comparing the diagnostics of the checks against a
/// robot model and target too (E04xx, E05xx), as `phd check --robot` runs them.
pub fn diff_against(a: &str, b: &str, against: &Against<'_>) -> Result<Diff, DiffError> {
    let parsed_a = parsed(a, Side::A)?;
    let parsed_b = parsed(b, Side::B)?;
    let (Some(task_a), Some(task_b)) = (&parsed_a.task, &parsed_b.task) else {
        // A file without a task always has a syntax diagnostic; be safe anyway.
        let side = if parsed_a.task.is_none() {
            Side::A
        } else {
            Side::B
        };
        return Err(DiffError::Syntax {
            side,
            diagnostics: Vec::new(),
        });
    };
    let plans = lowered::Plans::of(&parsed_a, a, &parsed_b, b);
    let subs_a = task::subtasks(task_a);
    let subs_b = task::subtasks(task_b);
    let pairs = matching::pair(&subs_a, &subs_b);
    let mut out = Diff {
        task: task::changes(task_a, task_b, &subs_a, &subs_b, &pairs),
        subtasks: matching::subtask_diffs(&subs_a, &subs_b, &pairs, &plans),
        new_diagnostics: Vec::new(),
        resolved_diagnostics: Vec::new(),
    };
    findings::attach(
        &mut out,
        (a, &subs_a),
        (b, &subs_b),
        &pairs,
        plans.b_lowers(),
        against,
    );
    out.subtasks.retain(matching::worth_listing);
    Ok(out)
}

fn parsed(source: &str, side: Side) -> Result<crate::syntax::ast::File, DiffError> {
    let p = crate::parse(source);
    if p.diagnostics.is_empty() {
        Ok(p.file)
    } else {
        Err(DiffError::Syntax {
            side,
            diagnostics: p.diagnostics,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_script_that_does_not_parse_is_an_error_naming_its_side() {
        let good = "task t {\n  guarded a {\n    speed 20 mm/s\n  }\n}\n";
        for (a, b, side) in [("", good, Side::A), (good, "task t { speed }", Side::B)] {
            match diff(a, b) {
                Err(DiffError::Syntax {
                    side: s,
                    diagnostics,
                }) => {
                    assert_eq!(s, side);
                    assert!(!diagnostics.is_empty());
                }
                Ok(d) => panic!("{a:?} / {b:?} diffed: {d:#?}"),
            }
        }
    }
}
