//! The free-motion plan as a task-AST subtask: `guarded NAME { path [...] mm
//! buffer b mm  evidence { … } }`. Analysis builds the AST and the printer
//! writes it, never text by hand. Nodes carry the detached span; their
//! provenance is the evidence block.

use phd_compiler::syntax::ast::{
    Block, Evidence, EvidenceEntry, EvidenceValue, Guarded, Ident, Item, Path, Quantity,
    SubtaskItem, UnitName, Vector,
};
use phd_compiler::Span;

use super::FreeMotionPlan;

const D: Span = Span::DETACHED;

/// Coordinates and lengths are written to the micrometre: the buffer's
/// margin (`buffer::BUFFER_MARGIN_MM`) covers the rounding.
fn micrometres(v: f64) -> f64 {
    (v * 1000.0).round() / 1000.0
}

fn ident(name: &str) -> Ident {
    Ident {
        name: name.to_string(),
        span: D,
    }
}

fn mm() -> Option<UnitName> {
    Some(UnitName {
        text: "mm".into(),
        span: D,
    })
}

fn quantity(value: f64, unit: Option<UnitName>) -> Quantity {
    Quantity {
        value,
        unit,
        span: D,
    }
}

fn entry(key: &str, value: Quantity) -> EvidenceEntry {
    EvidenceEntry {
        key: ident(key),
        value: EvidenceValue::Scalar(value),
        span: D,
    }
}

/// The `guarded` subtask for a free-motion plan.
pub fn guarded_subtask(plan: &FreeMotionPlan, name: &str) -> Guarded {
    let path = Path {
        points: plan
            .path_mm
            .iter()
            .map(|p| Vector {
                components: p.iter().map(|&c| micrometres(c)).collect(),
                span: D,
            })
            .collect(),
        unit: mm(),
        frame: None,
        buffer: quantity(plan.buffer_mm, mm()),
        span: D,
    };
    let e = &plan.evidence;
    let evidence = Evidence {
        entries: vec![
            entry("demos", quantity(e.demos as f64, None)),
            entry(
                "shortest_demo",
                quantity(micrometres(e.shortest_demo_mm), mm()),
            ),
            entry("mean_demo", quantity(micrometres(e.mean_demo_mm), mm())),
            entry("path_length", quantity(micrometres(e.path_length_mm), mm())),
            entry(
                "min_clearance",
                quantity(micrometres(e.min_clearance_mm), mm()),
            ),
        ],
        span: D,
    };
    Guarded {
        name: ident(name),
        body: Block::new(
            vec![
                Item::new(SubtaskItem::Path(path), D),
                Item::new(SubtaskItem::Evidence(evidence), D),
            ],
            D,
        ),
    }
}
