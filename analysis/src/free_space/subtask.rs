//! The free-motion plan as a task-AST subtask: `guarded NAME { path [...] mm
//! buffer b mm  evidence { … } }`. Analysis builds the AST and the printer
//! writes it, never text by hand. Nodes carry the detached span; their
//! provenance is the evidence block. Coordinates and lengths are rounded by
//! the builder's policy, to the micrometre: the buffer's margin
//! (`buffer::BUFFER_MARGIN_MM`) covers that rounding.

use phd_compiler::syntax::ast::{Evidence, Guarded, SubtaskItem};
use phd_compiler::syntax::build::{block, evidence_entry, ident, item, path, BuildError, Measure};
use phd_compiler::Span;

use super::FreeMotionPlan;

/// The `guarded` subtask for a free-motion plan.
pub fn guarded_subtask(plan: &FreeMotionPlan, name: &str) -> Result<Guarded, BuildError> {
    guarded_subtask_in(plan, name, None)
}

/// [`guarded_subtask`] with the path's points `in frame` (`start`: from
/// where the subtask starts).
pub fn guarded_subtask_in(
    plan: &FreeMotionPlan,
    name: &str,
    frame: Option<&str>,
) -> Result<Guarded, BuildError> {
    let path = path(
        plan.path_mm.iter().map(|p| p.as_slice()),
        frame,
        plan.buffer_mm,
    )?;
    let e = &plan.evidence;
    let length = |key: &str, v: f64| evidence_entry(key, v, Measure::Length);
    let mut entries = vec![
        evidence_entry("demos", e.demos as f64, Measure::Number)?,
        length("shortest_demo", e.shortest_demo_mm)?,
        length("mean_demo", e.mean_demo_mm)?,
        length("path_length", e.path_length_mm)?,
    ];
    // A path that lies wholly in the start and target zones (a short
    // move) has no stretch where the buffer holds, so no clearance to
    // report: infinite, which no script can say.
    if e.min_clearance_mm.is_finite() {
        entries.push(length("min_clearance", e.min_clearance_mm)?);
    }
    let evidence = Evidence {
        entries,
        span: Span::DETACHED,
    };
    Ok(Guarded {
        name: ident(name),
        body: block(vec![
            item(SubtaskItem::Path(path)),
            item(SubtaskItem::Evidence(evidence)),
        ]),
    })
}
