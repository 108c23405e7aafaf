//! Checks that a script still agrees with its `evidence`: stiffness bounds
//! re-derived from the thesis inequalities (E0306) and termination
//! thresholds above the steady-state maximum (E0307). These catch a hand
//! edit that gives up what the analysis guaranteed.

use super::span_of;
use crate::diagnostics::{Code, Diagnostic};
use crate::plan::{Compliance, FrameKind, Plan};
use crate::syntax::ast::{ComplyItem, File, Guarded, StiffnessBound, SubtaskItem};
use crate::syntax::Span;

/// Scripts print bounds rounded (the thesis gives 0.8 N/mm where eq. 3.26
/// yields 0.823): a bound within this fraction of the derived one agrees.
pub const ROUNDING_TOLERANCE: f64 = 0.05;

mod bounds;

pub use bounds::{
    derive_bounds, intersect, Axis, AxisRange, Bound, ComplianceError, ComplianceEvidence,
    StiffnessBounds, PRINT_RESOLUTION_N_PER_MM,
};

/// The evidence a compliance's frame calls for, from a subtask's evidence
/// map (canonical units: rad, mm, N), when it carries every number the
/// configuration's inequalities need.
pub fn compliance_evidence(
    compliance: &Compliance,
    ambiguous: bool,
    evidence: &std::collections::BTreeMap<String, f64>,
) -> Option<ComplianceEvidence> {
    let e = |k: &str| evidence.get(k).copied();
    match compliance.frame {
        // The ambiguous case is a two-stage controller (eq. 3.34–3.36) from
        // the rotations about each frame axis, which the evidence keys do
        // not carry: not re-derived here.
        FrameKind::Surface if !ambiguous => Some(ComplianceEvidence::OneSurface {
            misalignment_deg: e("misalignment")?.to_degrees(),
            buffer_mm: e("buffer")?,
            d_start_mm: e("d_start").unwrap_or(0.0),
            d_mm: e("d")?,
            f_max_n: e("f_max")?,
            mu: e("mu")?,
        }),
        FrameKind::Edge => Some(ComplianceEvidence::TwoSurfaces {
            misalignment_deg: e("misalignment")?.to_degrees(),
            buffer_angle_deg: e("theta_b")?.to_degrees(),
            d_mm: e("d")?,
            f_max_n: e("f_max")?,
        }),
        _ => None,
    }
}

/// The bounds the evidence implies for a compliance (eq. 3.26/3.29 for a
/// surface, 3.33 for an edge); `None` when the evidence is incomplete or
/// unusable (b = 0, θ_b ≥ 90°: the value checks report those).
pub fn derive(
    compliance: &Compliance,
    ambiguous: bool,
    evidence: &std::collections::BTreeMap<String, f64>,
) -> Option<StiffnessBounds> {
    derive_bounds(&compliance_evidence(compliance, ambiguous, evidence)?).ok()
}

const AXES: [&str; 3] = ["x", "y", "z"];

/// Runs the evidence checks over a lowered plan, labelling the tree's spans.
pub fn check(file: &File, plan: &Plan) -> Vec<Diagnostic> {
    let mut out = Vec::new();
    for (g, s) in super::subtasks(file, plan) {
        let comply_span = span_of(g, |k| matches!(k, SubtaskItem::Comply(_)));
        let evidence_span = span_of(g, |k| matches!(k, SubtaskItem::Evidence(_)));
        if let Some(c) = &s.compliance {
            let ambiguous = g.body.items.iter().any(|i| match &i.kind {
                SubtaskItem::Comply(c) => c.frame.args.len() > 1,
                _ => false,
            });
            if let Some(bounds) = derive(c, ambiguous, &s.evidence) {
                stiffness(&mut out, g, c, &bounds, comply_span, evidence_span);
            } else if unbacked(c, ambiguous) {
                let at = stiffness_statement(g).unwrap_or(comply_span);
                out.push(unbacked_warning(s, c, at, evidence_span));
            }
        }
        thresholds(&mut out, g, s, evidence_span);
    }
    out
}

/// The `until` force thresholds of a subtask that end it on a rise
/// (`> x N`, `>= x N`): the value in N and the span of the quantity.
pub fn force_thresholds(g: &Guarded) -> Vec<(f64, Span)> {
    use crate::syntax::ast::{Comparison as C, PredicateKind, Signal};
    let untils = g.body.items.iter().filter_map(|i| match &i.kind {
        SubtaskItem::Until(u) => Some(u),
        _ => None,
    });
    let rising = untils
        .flat_map(|u| &u.predicates)
        .filter_map(|p| match &p.kind {
            PredicateKind::Component {
                signal: Signal::Force,
                comparison: C::Gt | C::Ge,
                threshold,
                ..
            } => Some(threshold),
            _ => None,
        });
    rising.map(|q| (in_base_units(q), q.span)).collect()
}

fn in_base_units(q: &crate::syntax::ast::Quantity) -> f64 {
    q.unit
        .as_ref()
        .and_then(|u| crate::units::Unit::parse(&u.text))
        .map_or(q.value, |u| u.to_base(q.value))
}

/// Termination thresholds outside (steady_max, transition_min] (thesis
/// §5.2): at or below the steady state (E0307), above the smallest
/// transition maximum (E0313, with the rounding slack of E0306).
fn thresholds(out: &mut Vec<Diagnostic>, g: &Guarded, s: &crate::plan::Subtask, evidence: Span) {
    let steady = s.evidence.get("steady_max").copied();
    let transition = s.evidence.get("transition_min").copied();
    for (threshold, at) in force_thresholds(g) {
        if let Some(t) = transition.filter(|t| threshold > t * (1.0 + ROUNDING_TOLERANCE)) {
            out.push(
                Diagnostic::error(
                    Code::ThresholdAboveTransition,
                    format!("subtask `{}` ends at {threshold} N, above its smallest transition maximum {t} N", s.name),
                )
                .with_label(at, "some demonstrations' transitions never reached this")
                .with_label(evidence, format!("transition_min {t} N measured here"))
                .with_help(format!("set the threshold in (steady_max, transition_min]: at most {t} N (thesis §5.2)")),
            );
        }
        if let Some(m) = steady.filter(|m| threshold <= *m) {
            out.push(
                Diagnostic::error(
                    Code::ThresholdBelowSteadyState,
                    format!("subtask `{}` ends at {threshold} N, not above its steady-state maximum {m} N", s.name),
                )
                .with_label(at, "would fire before the transition")
                .with_label(evidence, format!("steady_max {m} N measured here"))
                .with_help("the threshold of a type 1 condition is the smallest transition maximum (thesis §5.2): raise it above steady_max"),
            );
        }
    }
}

/// A compliance whose frame the bounds are derived for (one surface, or
/// an edge) and that bounds a stiffness, so it needs its evidence.
fn unbacked(c: &Compliance, ambiguous: bool) -> bool {
    let derivable =
        matches!(c.frame, FrameKind::Edge) || (c.frame == FrameKind::Surface && !ambiguous);
    let bounded = c
        .stiffness
        .iter()
        .any(|r| r.min_n_per_mm.is_some() || r.max_n_per_mm.is_some());
    derivable && bounded
}

/// The keys eq. 3.26/3.29 (one surface) and 3.33 (edge) need.
fn needed(c: &Compliance) -> &'static [&'static str] {
    match c.frame {
        FrameKind::Edge => &["misalignment", "theta_b", "d", "f_max"],
        _ => &["misalignment", "buffer", "d", "f_max", "mu"],
    }
}

fn unbacked_warning(
    s: &crate::plan::Subtask,
    c: &Compliance,
    comply: Span,
    evidence: Span,
) -> Diagnostic {
    let missing: Vec<&str> = needed(c)
        .iter()
        .copied()
        .filter(|k| !s.evidence.contains_key(*k))
        .collect();
    let what = if s.evidence.is_empty() {
        "it has no evidence".to_string()
    } else {
        format!("its evidence lacks {}", missing.join(", "))
    };
    let mut d = Diagnostic::error(
        Code::UnbackedStiffness,
        format!(
            "subtask `{}`: its stiffness bounds are not checked: {what}",
            s.name
        ),
    )
    .with_label(comply, "these bounds are unbacked");
    if !s.evidence.is_empty() {
        d = d.with_label(evidence, "evidence without them");
    }
    d.severity = crate::diagnostics::Severity::Warning;
    d.with_help(format!(
        "restore {} from the analysis (`phd diff` shows what was removed), or re-analyse the demonstrations",
        missing.join(", ")
    ))
}

/// The frame axes a stiffness term bounds (`across`: both constrained ones).
fn axes_of(name: &str) -> &'static [usize] {
    match name {
        "x" | "along" => &[0],
        "y" | "normal" => &[1],
        "z" => &[2],
        _ => &[1, 2],
    }
}

/// The span of a subtask's `stiffness` statement.
fn stiffness_statement(g: &Guarded) -> Option<Span> {
    g.body.items.iter().find_map(|i| match &i.kind {
        SubtaskItem::Comply(c) => c
            .body
            .items
            .iter()
            .find(|i| matches!(i.kind, ComplyItem::Stiffness(_)))
            .map(|i| i.span),
        _ => None,
    })
}

/// The term that bounds `axis` from below (`lower`) or above, if any.
fn term_for(g: &Guarded, axis: usize, lower: bool) -> Option<&StiffnessBound> {
    use crate::syntax::ast::Comparison as C;
    let comply = g.body.items.iter().find_map(|i| match &i.kind {
        SubtaskItem::Comply(c) => Some(c),
        _ => None,
    })?;
    let terms = comply.body.items.iter().filter_map(|i| match &i.kind {
        ComplyItem::Stiffness(b) => Some(b),
        _ => None,
    });
    terms.flatten().find(|b| {
        let side = match b.comparison {
            C::Ge | C::Gt => lower,
            C::Le | C::Lt => !lower,
            C::Eq => true,
        };
        side && axes_of(&b.axis.name).contains(&axis)
    })
}

fn stiffness(
    out: &mut Vec<Diagnostic>,
    g: &Guarded,
    c: &Compliance,
    b: &StiffnessBounds,
    comply: Span,
    evidence: Span,
) {
    let name = &g.name.name;
    // One report per term written: `across` bounds y and z at once.
    let mut reported: Vec<(u32, u32)> = Vec::new();
    for (axis, derived) in [b.x, b.y, b.z].iter().enumerate() {
        let range = c.stiffness[axis];
        let checks = [
            (true, derived.at_least, range.min_n_per_mm),
            (false, derived.at_most, range.max_n_per_mm),
        ];
        for (lower, bound, given) in checks {
            let Some(Bound {
                stiffness_n_per_mm: k,
                equation,
            }) = bound
            else {
                continue;
            };
            let ok = if lower {
                given.is_some_and(|m| m >= k * (1.0 - ROUNDING_TOLERANCE))
            } else {
                given.is_some_and(|m| m <= k * (1.0 + ROUNDING_TOLERANCE))
            };
            if ok {
                continue;
            }
            let term = term_for(g, axis, lower);
            let at = term.map_or(comply, |t| t.span);
            if reported.contains(&(at.start, at.end)) {
                continue;
            }
            reported.push((at.start, at.end));
            let axis_name = term.map_or(AXES[axis], |t| t.axis.name.as_str());
            let (side, sign) = if lower {
                ("lower", "≥")
            } else {
                ("upper", "≤")
            };
            let given = given.map_or(format!("no {side} bound"), |m| {
                format!("a{} {side} bound of {m} N/mm", if lower { "" } else { "n" })
            });
            out.push(mismatch(
                name,
                axis_name,
                &format!("eq. {equation}"),
                format!("k {sign} {k:.3} N/mm"),
                given,
                at,
                evidence,
            ));
        }
    }
}

fn mismatch(
    name: &str,
    axis: &str,
    eq: &str,
    need: String,
    given: String,
    comply: Span,
    evidence: Span,
) -> Diagnostic {
    Diagnostic::error(
        Code::StiffnessAgainstEvidence,
        format!("subtask `{name}`: the stiffness along `{axis}` has {given}, but its evidence requires {need} ({eq})"),
    )
    .with_label(comply, format!("`{axis}` must satisfy {need}"))
    .with_label(evidence, "re-derived from this evidence")
    .with_help(format!("bound `{axis}` as {eq} says, or correct the evidence if the measurement was wrong"))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::plan::StiffnessRange;

    /// The thesis's fifth state as a script's evidence map (canonical units,
    /// angles in rad) re-derives eq. 3.37/3.38 through the one
    /// implementation: 0.823 and 1.213 N/mm, printed 0.8 and 1.2.
    #[test]
    fn the_evidence_map_of_the_fifth_state_gives_the_thesis_bounds() {
        let map: std::collections::BTreeMap<String, f64> = [
            ("misalignment", 1.5f64.to_radians()),
            ("buffer", 10.0),
            ("d_start", 15.0),
            ("d", 189.0),
            ("f_max", 12.0),
            ("mu", 0.66),
        ]
        .into_iter()
        .map(|(k, v)| (k.to_string(), v))
        .collect();
        let c = Compliance {
            frame: FrameKind::Surface,
            rotation: nalgebra::Rotation3::identity(),
            stiffness: [StiffnessRange::default(); 3],
            nominal_force_n: None,
        };
        let b = derive(&c, false, &map).expect("complete evidence");
        let round = |v: Option<Bound>| v.map(|b| (b.stiffness_n_per_mm * 10.0).round() / 10.0);
        assert_eq!(round(b.x.at_least), Some(0.8));
        assert_eq!(round(b.z.at_least), Some(0.8));
        assert_eq!(round(b.y.at_most), Some(1.2));
    }
}
