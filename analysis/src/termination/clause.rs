//! A learned termination condition as task-AST nodes: the `until` clause
//! and the `evidence` entries that let the checker re-derive it. Analysis
//! builds the nodes and the printer writes them, never text by hand.
//!
//! Numbers follow the builder's policy (force 0.01 N, speed 0.01 mm/s),
//! rounded so that rounding never moves a threshold across the evidence:
//! the threshold down (it still fires in every demonstration), the
//! steady-state maximum up. A condition whose two would meet when printed
//! is not chosen ([`separable`]), so the checker's "threshold above
//! steady_max" holds of every script.

use phd_compiler::syntax::ast::{
    Comparison, Direction, EvidenceEntry, Predicate, PredicateKind, Signal, Until,
};
use phd_compiler::syntax::build::{
    bound, direction, evidence_entry, evidence_quantity, quantity, rounded, Measure, Rounding,
};
use phd_compiler::Span;

use super::{Termination, TerminationError};

const D: Span = Span::DETACHED;

fn measure_of(signal: Signal) -> Measure {
    match signal {
        Signal::Force => Measure::Force,
        Signal::Velocity => Measure::Speed,
    }
}

/// Whether a type 1 condition survives printing: its threshold (rounded
/// down, so every demonstration still reaches it) stays above its
/// steady-state maximum (rounded up, so no demonstration's steady part
/// exceeds it), so the checker's "threshold above steady_max" (E0307) holds
/// of what is printed.
pub fn separable(signal: Signal, threshold: f64, steady_max: f64) -> bool {
    let m = measure_of(signal);
    match (
        rounded(threshold, m, Rounding::Down),
        rounded(steady_max, m, Rounding::Up),
    ) {
        (Ok(th), Ok(st)) => th > st,
        _ => false,
    }
}

/// A type 1 condition's threshold and steady maximum, refused when they
/// meet at the printed resolution.
fn check_separable(t: &Termination) -> Result<(), TerminationError> {
    match *t {
        Termination::Condition {
            signal,
            threshold,
            steady_max,
            ..
        } if !separable(signal, threshold, steady_max) => Err(TerminationError::NotSeparable {
            signal,
            threshold,
            steady_max,
        }),
        _ => Ok(()),
    }
}

/// The `until` clause of a learned termination.
pub fn until_clause(t: &Termination) -> Result<Until, TerminationError> {
    check_separable(t)?;
    let kind = match t {
        // A force that rises to a level below zero is a push along the
        // opposite direction easing off (a contact lost): said as that
        // push falling to at most the level, never as a pull.
        Termination::Condition {
            signal: Signal::Force,
            direction_world,
            threshold,
            ..
        } if *threshold < 0.0 => PredicateKind::Component {
            signal: Signal::Force,
            direction: Some(Direction::Vector(direction((-direction_world).as_slice())?)),
            comparison: Comparison::Le,
            threshold: bound(-*threshold, Measure::Force, Rounding::Up)?,
            after: None,
        },
        Termination::Condition {
            signal,
            direction_world,
            threshold,
            ..
        } => PredicateKind::Component {
            signal: *signal,
            direction: Some(Direction::Vector(direction(direction_world.as_slice())?)),
            comparison: Comparison::Ge,
            threshold: bound(*threshold, measure_of(*signal), Rounding::Down)?,
            after: None,
        },
        Termination::Distance { distance_mm, .. } => PredicateKind::Distance {
            comparison: Comparison::Ge,
            threshold: quantity(*distance_mm, Measure::Length)?,
        },
    };
    Ok(Until {
        predicates: vec![Predicate { kind, span: D }],
        span: D,
    })
}

/// The `evidence` entries of a learned termination: `detectability`,
/// `steady_max`, `transition_min` (type 1) or `end_spread` (type 2). The
/// caller adds them to the subtask's evidence block beside its other keys.
pub fn evidence_entries(t: &Termination) -> Result<Vec<EvidenceEntry>, TerminationError> {
    check_separable(t)?;
    Ok(match t {
        Termination::Condition {
            signal,
            detectability,
            steady_max,
            transition_min,
            ..
        } => {
            let m = measure_of(*signal);
            vec![
                evidence_entry("detectability", *detectability, Measure::Number)?,
                evidence_quantity("steady_max", bound(*steady_max, m, Rounding::Up)?),
                evidence_quantity("transition_min", bound(*transition_min, m, Rounding::Down)?),
            ]
        }
        Termination::Distance { end_spread_mm, .. } => {
            vec![evidence_entry(
                "end_spread",
                *end_spread_mm,
                Measure::Length,
            )?]
        }
    })
}
