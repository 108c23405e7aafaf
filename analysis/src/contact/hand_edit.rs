//! Checks a `comply` block as written (possibly edited by hand) against the
//! bounds re-derived from its `evidence` (thesis eq. 3.26–3.33): a stiffness
//! range that admits a value outside the derived range, or a nominal force
//! that the stiffness can push past f_max or below zero, is a violation.

use std::fmt;

use super::compliance::{derive_bounds, Axis, Bound, ComplianceError, ComplianceEvidence};

/// A stiffness range as a script states it (`x >= 0.8 N/mm`, `y <= 1.2`,
/// `z = 1.0` sets both sides).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct StatedRange {
    pub at_least_n_per_mm: Option<f64>,
    pub at_most_n_per_mm: Option<f64>,
}

/// A `comply` block as a script states it.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct StatedCompliance {
    pub x: StatedRange,
    pub y: StatedRange,
    pub z: StatedRange,
    pub nominal_force_n: Option<f64>,
}

/// One way the stated block breaks the thesis inequalities.
#[derive(Debug, Clone, PartialEq)]
pub enum Violation {
    /// The stated range admits stiffness below a derived lower bound
    /// (`stated` is `None` when the script gives no lower bound at all).
    BelowMinimum {
        axis: Axis,
        stated: Option<f64>,
        derived: Bound,
    },
    /// The stated range admits stiffness above a derived upper bound.
    AboveMaximum {
        axis: Axis,
        stated: Option<f64>,
        derived: Bound,
    },
    /// The nominal force, moved by the largest admitted stiffness times the
    /// misalignment, leaves [0, f_max] (eq. 3.27/3.28) or the force-direction
    /// buffer (eq. 3.31).
    ForceOutOfRange {
        stated_n: f64,
        low_n: f64,
        high_n: f64,
        equation: &'static str,
    },
}

impl fmt::Display for Violation {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let stated = |s: &Option<f64>, op: &str| match s {
            Some(v) => format!("k {op} {v} N/mm"),
            None => "no bound".to_string(),
        };
        match self {
            Violation::BelowMinimum { axis, stated: s, derived } => write!(
                f,
                "stiffness {axis}: {} admits values below {:.3} N/mm required by eq. {}",
                stated(s, ">="),
                derived.stiffness_n_per_mm,
                derived.equation
            ),
            Violation::AboveMaximum { axis, stated: s, derived } => write!(
                f,
                "stiffness {axis}: {} admits values above {:.3} N/mm allowed by eq. {}",
                stated(s, "<="),
                derived.stiffness_n_per_mm,
                derived.equation
            ),
            Violation::ForceOutOfRange { stated_n, low_n, high_n, equation } => write!(
                f,
                "nominal force {stated_n} N must lie in [{low_n:.2}, {high_n:.2}] N with this stiffness (eq. {equation})"
            ),
        }
    }
}

/// Compares a stated block with the bounds derived from `evidence`;
/// `tolerance_n_per_mm` absorbs printing (half of 0.1 N/mm for the thesis's
/// rounding). An error when the evidence itself admits no stiffness.
pub fn check_stated(
    evidence: &ComplianceEvidence,
    stated: &StatedCompliance,
    tolerance_n_per_mm: f64,
) -> Result<Vec<Violation>, ComplianceError> {
    let derived = derive_bounds(evidence)?;
    let mut out = Vec::new();
    for (axis, s) in [
        (Axis::X, stated.x),
        (Axis::Y, stated.y),
        (Axis::Z, stated.z),
    ] {
        let range = derived.axis(axis);
        if let Some(lower) = range.at_least {
            if s.at_least_n_per_mm
                .is_none_or(|v| v < lower.stiffness_n_per_mm - tolerance_n_per_mm)
            {
                out.push(Violation::BelowMinimum {
                    axis,
                    stated: s.at_least_n_per_mm,
                    derived: lower,
                });
            }
        }
        if let Some(upper) = range.at_most {
            if s.at_most_n_per_mm
                .is_none_or(|v| v > upper.stiffness_n_per_mm + tolerance_n_per_mm)
            {
                out.push(Violation::AboveMaximum {
                    axis,
                    stated: s.at_most_n_per_mm,
                    derived: upper,
                });
            }
        }
    }
    if let Some(f_n) = stated.nominal_force_n {
        if let Some(v) = force_violation(evidence, stated, f_n) {
            out.push(v);
        }
    }
    Ok(out)
}

/// The force change the stiffest admitted spring makes over the state.
fn force_violation(
    evidence: &ComplianceEvidence,
    stated: &StatedCompliance,
    f_n: f64,
) -> Option<Violation> {
    match *evidence {
        ComplianceEvidence::OneSurface {
            misalignment_deg,
            d_mm,
            f_max_n,
            ..
        } => {
            // eq. 3.27/3.28: 0 <= fⁿ ± k_y φ_max d <= f_max
            let k_y = stated.y.at_most_n_per_mm?;
            let delta = k_y * misalignment_deg.to_radians() * d_mm;
            let (low, high) = (delta, f_max_n - delta);
            (f_n < low - 1e-9 || f_n > high + 1e-9).then_some(Violation::ForceOutOfRange {
                stated_n: f_n,
                low_n: low,
                high_n: high,
                equation: "3.27/3.28",
            })
        }
        ComplianceEvidence::TwoSurfaces {
            misalignment_deg,
            buffer_angle_deg,
            d_mm,
            f_max_n,
        } => {
            // eq. 3.30/3.31: Δf = k_yz φ d must fit the circle of Fig. 3.18:
            // Δf <= fⁿ sin θ_b and fⁿ + Δf <= f_max.
            let k = match (stated.y.at_most_n_per_mm, stated.z.at_most_n_per_mm) {
                (Some(a), Some(b)) => a.max(b),
                (a, b) => a.or(b)?,
            };
            let delta = k * misalignment_deg.to_radians() * d_mm;
            let (low, high) = (delta / buffer_angle_deg.to_radians().sin(), f_max_n - delta);
            (f_n < low - 1e-9 || f_n > high + 1e-9).then_some(Violation::ForceOutOfRange {
                stated_n: f_n,
                low_n: low,
                high_n: high,
                equation: "3.30/3.31",
            })
        }
        ComplianceEvidence::Ambiguous { .. } => None,
    }
}
