//! Checks that a script still agrees with its `evidence`: stiffness bounds
//! re-derived from the thesis inequalities (E0306) and termination
//! thresholds above the steady-state maximum (E0307). These catch a hand
//! edit that gives up what the analysis guaranteed.

use super::span_of;
use crate::diagnostics::{Code, Diagnostic};
use crate::plan::{Comparison, Compliance, FrameKind, Plan, Termination};
use crate::syntax::ast::{File, SubtaskItem};
use crate::syntax::Span;

/// Scripts print bounds rounded (the thesis gives 0.8 N/mm where eq. 3.26
/// yields 0.823): a bound within this fraction of the derived one agrees.
pub const ROUNDING_TOLERANCE: f64 = 0.05;

/// Stiffness bounds implied by the evidence, N/mm, per frame axis x, y, z.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DerivedBounds {
    pub min: [Option<f64>; 3],
    pub max: [Option<f64>; 3],
    /// Which equation gave each axis's bound, for messages.
    pub equation: [&'static str; 3],
}

/// One constraint (thesis §3.5.2.1): eq. 3.26 k_xz ≥ f_max (φ_max + μ) / b and
/// eq. 3.29 k_y ≤ f_max / (2 φ_max d). Angles in rad, lengths in mm.
pub fn one_constraint(
    phi_max_rad: f64,
    mu: f64,
    buffer_mm: f64,
    d_mm: f64,
    f_max_n: f64,
) -> DerivedBounds {
    let k_xz = f_max_n * (phi_max_rad + mu) / buffer_mm;
    let k_y = f_max_n / (2.0 * phi_max_rad * d_mm);
    DerivedBounds {
        min: [Some(k_xz), None, Some(k_xz)],
        max: [None, Some(k_y), None],
        equation: ["eq. 3.26", "eq. 3.29", "eq. 3.26"],
    }
}

/// Two constraints (thesis §3.5.2.2): eq. 3.33
/// k_yz ≤ f_max sin θ_b / (φ_max d (1 + sin θ_b)).
pub fn two_constraints(
    phi_max_rad: f64,
    theta_b_rad: f64,
    d_mm: f64,
    f_max_n: f64,
) -> DerivedBounds {
    let s = theta_b_rad.sin();
    let k_yz = f_max_n * s / (phi_max_rad * d_mm * (1.0 + s));
    DerivedBounds {
        min: [None; 3],
        max: [None, Some(k_yz), Some(k_yz)],
        equation: ["", "eq. 3.33", "eq. 3.33"],
    }
}

/// The bounds the evidence implies for a compliance, when it carries all
/// the numbers the configuration's inequalities need.
pub fn derive(
    compliance: &Compliance,
    ambiguous: bool,
    evidence: &std::collections::BTreeMap<String, f64>,
) -> Option<DerivedBounds> {
    let e = |k: &str| evidence.get(k).copied();
    match compliance.frame {
        // The ambiguous case is a two-stage controller (eq. 3.34–3.36): not re-derived here.
        FrameKind::Surface if !ambiguous => Some(one_constraint(
            e("misalignment")?,
            e("mu")?,
            e("buffer")?,
            e("d")?,
            e("f_max")?,
        )),
        FrameKind::Edge => Some(two_constraints(
            e("misalignment")?,
            e("theta_b")?,
            e("d")?,
            e("f_max")?,
        )),
        _ => None,
    }
}

const AXES: [&str; 3] = ["x", "y", "z"];

/// Runs the evidence checks over a lowered plan, labelling the tree's spans.
pub fn check(file: &File, plan: &Plan) -> Vec<Diagnostic> {
    let mut out = Vec::new();
    for (g, s) in super::subtasks(file, plan) {
        let comply_span = span_of(g, |k| matches!(k, SubtaskItem::Comply(_)));
        let until_span = span_of(g, |k| matches!(k, SubtaskItem::Until(_)));
        let evidence_span = span_of(g, |k| matches!(k, SubtaskItem::Evidence(_)));
        if let Some(c) = &s.compliance {
            let ambiguous = g.body.items.iter().any(|i| match &i.kind {
                SubtaskItem::Comply(c) => c.frame.args.len() > 1,
                _ => false,
            });
            if let Some(bounds) = derive(c, ambiguous, &s.evidence) {
                stiffness(&mut out, &s.name, c, &bounds, comply_span, evidence_span);
            }
        }
        if let Some(&steady) = s.evidence.get("steady_max") {
            for t in &s.until {
                let threshold = match t {
                    Termination::Force {
                        threshold_n,
                        comparison: Comparison::Above | Comparison::AtLeast,
                        ..
                    } => Some((*threshold_n, "N")),
                    _ => None,
                };
                if let Some((threshold, unit)) = threshold.filter(|(th, _)| *th <= steady) {
                    out.push(
                        Diagnostic::error(
                            Code::ThresholdBelowSteadyState,
                            format!("subtask `{}` ends at {threshold} {unit}, not above its steady-state maximum {steady} {unit}", s.name),
                        )
                        .with_label(until_span, "would fire before the transition")
                        .with_label(evidence_span, format!("steady_max {steady} {unit} measured here"))
                        .with_help("the threshold of a type 1 condition is the smallest transition maximum (thesis §5.2): raise it above steady_max"),
                    );
                }
            }
        }
    }
    out
}

fn stiffness(
    out: &mut Vec<Diagnostic>,
    name: &str,
    c: &Compliance,
    b: &DerivedBounds,
    comply: Span,
    evidence: Span,
) {
    for axis in 0..3 {
        let range = c.stiffness[axis];
        if let Some(lo) = b.min[axis] {
            let ok = range
                .min_n_per_mm
                .is_some_and(|m| m >= lo * (1.0 - ROUNDING_TOLERANCE));
            if !ok {
                let given = range
                    .min_n_per_mm
                    .map_or("no lower bound".to_string(), |m| {
                        format!("a lower bound of {m} N/mm")
                    });
                out.push(mismatch(
                    name,
                    AXES[axis],
                    b.equation[axis],
                    format!("k ≥ {lo:.3} N/mm"),
                    given,
                    comply,
                    evidence,
                ));
            }
        }
        if let Some(hi) = b.max[axis] {
            let ok = range
                .max_n_per_mm
                .is_some_and(|m| m <= hi * (1.0 + ROUNDING_TOLERANCE));
            if !ok {
                let given = range
                    .max_n_per_mm
                    .map_or("no upper bound".to_string(), |m| {
                        format!("an upper bound of {m} N/mm")
                    });
                out.push(mismatch(
                    name,
                    AXES[axis],
                    b.equation[axis],
                    format!("k ≤ {hi:.3} N/mm"),
                    given,
                    comply,
                    evidence,
                ));
            }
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

    /// The thesis's fifth contact state (§3.6): φ = 1.5°, b = 10 mm,
    /// d = 189 mm, f_max = 12 N, μ = 0.66 give k_xz ≥ 0.8 and k_y ≤ 1.2 N/mm
    /// as the thesis rounds them.
    #[test]
    fn reproduces_the_thesis_fifth_state() {
        let b = one_constraint(1.5f64.to_radians(), 0.66, 10.0, 189.0, 12.0);
        assert_eq!((b.min[0].unwrap_or_default() * 10.0).round() / 10.0, 0.8);
        assert_eq!((b.max[1].unwrap_or_default() * 10.0).round() / 10.0, 1.2);
    }
}
