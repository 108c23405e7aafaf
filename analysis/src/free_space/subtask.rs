//! The free-motion plan as a task-AST subtask: `guarded NAME { path [...] mm
//! buffer b mm  evidence { … } }`. Analysis builds the AST and the printer
//! writes it, never text by hand. Nodes carry the detached span; their
//! provenance is the evidence block.

use phd_compiler::syntax::ast::{Evidence, Guarded, Path, SubtaskItem, Vector};
use phd_compiler::syntax::build::{block, evidence_entry, ident, item, quantity, unit};
use phd_compiler::Span;

use super::FreeMotionPlan;

/// Coordinates and lengths are written to the micrometre: the buffer's
/// margin (`buffer::BUFFER_MARGIN_MM`) covers the rounding.
fn micrometres(v: f64) -> f64 {
    (v * 1000.0).round() / 1000.0
}

/// The `guarded` subtask for a free-motion plan.
pub fn guarded_subtask(plan: &FreeMotionPlan, name: &str) -> Guarded {
    let mut points: Vec<Vector> = plan
        .path_mm
        .iter()
        .map(|p| Vector {
            components: p.iter().map(|&c| micrometres(c)).collect(),
            span: Span::DETACHED,
        })
        .collect();
    // Points of a buffer arc that round to the same micrometre say nothing twice.
    points.dedup_by(|a, b| a.components == b.components);
    let path = Path {
        points,
        unit: unit("mm"),
        frame: None,
        buffer: quantity(plan.buffer_mm, "mm"),
        span: Span::DETACHED,
    };
    let e = &plan.evidence;
    let evidence = Evidence {
        entries: vec![
            evidence_entry("demos", e.demos as f64, ""),
            evidence_entry("shortest_demo", micrometres(e.shortest_demo_mm), "mm"),
            evidence_entry("mean_demo", micrometres(e.mean_demo_mm), "mm"),
            evidence_entry("path_length", micrometres(e.path_length_mm), "mm"),
            evidence_entry("min_clearance", micrometres(e.min_clearance_mm), "mm"),
        ],
        span: Span::DETACHED,
    };
    Guarded {
        name: ident(name),
        body: block(vec![
            item(SubtaskItem::Path(path)),
            item(SubtaskItem::Evidence(evidence)),
        ]),
    }
}
