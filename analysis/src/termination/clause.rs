//! A learned termination condition as task-AST nodes: the `until` clause
//! and the `evidence` entries that let the checker re-derive it. Analysis
//! builds the nodes and the printer writes them, never text by hand.
//!
//! Rounding never moves a threshold across the evidence: the printed
//! threshold is rounded down (it still fires in every demonstration) and the
//! steady-state maximum up, at the coarsest precision that keeps the first
//! above the second, so the checker's "threshold above steady_max" holds.

use phd_compiler::syntax::ast::{
    Comparison, Direction, EvidenceEntry, EvidenceValue, Predicate, PredicateKind, Quantity,
    Signal, Until, Vector,
};
use phd_compiler::syntax::build::{ident, quantity};
use phd_compiler::Span;

use super::Termination;

const D: Span = Span::DETACHED;

fn round_to(v: f64, decimals: i32) -> f64 {
    let s = 10f64.powi(decimals);
    // `+ 0.0` turns −0 into 0, which prints without a sign.
    (v * s).round() / s + 0.0
}

fn unit_of(signal: Signal) -> &'static str {
    match signal {
        Signal::Force => "N",
        Signal::Velocity => "mm/s",
    }
}

/// (threshold rounded down, steady maximum rounded up), at the coarsest
/// of 2–6 decimals that keeps them apart.
fn printed_bounds(threshold: f64, steady_max: f64) -> (f64, f64) {
    for decimals in 2..=6 {
        let s = 10f64.powi(decimals);
        let th = (threshold * s).floor() / s + 0.0;
        let st = (steady_max * s).ceil() / s + 0.0;
        if th > st {
            return (th, st);
        }
    }
    (threshold, steady_max)
}

/// The `until` clause of a learned termination.
pub fn until_clause(t: &Termination) -> Until {
    let kind = match t {
        Termination::Condition {
            signal,
            direction_world,
            threshold,
            steady_max,
            ..
        } => PredicateKind::Component {
            signal: *signal,
            direction: Some(Direction::Vector(Vector {
                components: direction_world.iter().map(|&c| round_to(c, 3)).collect(),
                span: D,
            })),
            // The thesis fires when C(t) reaches min C_tr,max; `>=` keeps
            // the demonstration that attains it.
            comparison: Comparison::Ge,
            threshold: quantity(printed_bounds(*threshold, *steady_max).0, unit_of(*signal)),
        },
        Termination::Distance { distance_mm, .. } => PredicateKind::Distance {
            comparison: Comparison::Ge,
            threshold: quantity(round_to(*distance_mm, 1), "mm"),
        },
    };
    Until {
        predicates: vec![Predicate { kind, span: D }],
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

/// The `evidence` entries of a learned termination: `detectability`,
/// `steady_max`, `transition_min` (type 1) or `end_spread` (type 2). The
/// caller adds them to the subtask's evidence block beside its other keys.
pub fn evidence_entries(t: &Termination) -> Vec<EvidenceEntry> {
    match t {
        Termination::Condition {
            signal,
            threshold,
            detectability,
            steady_max,
            transition_min,
            ..
        } => {
            let unit = unit_of(*signal);
            let (_, steady) = printed_bounds(*threshold, *steady_max);
            let (transition, _) = printed_bounds(*transition_min, *steady_max);
            vec![
                entry("detectability", quantity(round_to(*detectability, 3), "")),
                entry("steady_max", quantity(steady, unit)),
                entry("transition_min", quantity(transition, unit)),
            ]
        }
        Termination::Distance { end_spread_mm, .. } => {
            vec![entry(
                "end_spread",
                quantity(round_to(*end_spread_mm, 1), "mm"),
            )]
        }
    }
}
