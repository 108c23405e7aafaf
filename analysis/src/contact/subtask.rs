//! A contact state's analysis as task-AST pieces for its `guarded` subtask:
//! the `comply` block (frame, stiffness bounds, nominal force; thesis §3.5),
//! the `evidence` entries the checker re-derives those bounds from (E0306),
//! and the `move along direction` of a state whose motion is a straight line
//! (two constraints, or ambiguous). The motion across one surface is a path
//! inside X_A, which the free-space planner builds from the state's
//! [`SurfacePath`](super::SurfacePath)s. Analysis builds AST nodes with the
//! detached span; the printer writes them.
//!
//! Printed numbers are rounded to four significant digits, and the bounds
//! are derived again from the rounded evidence and rounded outwards (a lower
//! bound up, an upper bound down), so the script satisfies exactly the
//! inequalities the checker derives from what it reads.

use nalgebra::Vector3;
use phd_compiler::syntax::ast::{
    Block, Comparison, Comply, ComplyItem, Direction, EvidenceEntry, ForceMode, Frame, FrameArg,
    Item, Move, MoveTarget, NominalForce, StiffnessBound, Vector,
};
use phd_compiler::syntax::build::{evidence_entry as entry, ident, quantity};
use phd_compiler::Span;

use super::compliance::{derive_bounds, ComplianceEvidence, StiffnessBounds};
use super::state::{ComplianceResult, ContactAnalysis};

const D: Span = Span::DETACHED;
const DIGITS: i32 = 4;

/// `v` to four significant digits, by `round` (nearest, up or down).
fn significant(v: f64, round: fn(f64) -> f64) -> f64 {
    if v == 0.0 || !v.is_finite() {
        return v;
    }
    let e = DIGITS - 1 - v.abs().log10().floor() as i32;
    // An integer divided by a power of ten is the f64 nearest the decimal,
    // so the printed number reads back as this value.
    if e >= 0 {
        let s = 10f64.powi(e);
        round(v * s) / s
    } else {
        let s = 10f64.powi(-e);
        round(v / s) * s
    }
}

fn nearest(v: f64) -> f64 {
    significant(v, f64::round)
}

/// A unit direction to four decimals (within the checker's 0.02 of unit
/// length by far).
fn vector(v: &Vector3<f64>) -> Vector {
    let u = v.normalize();
    Vector {
        components: u.iter().map(|c| (c * 1e4).round() / 1e4 + 0.0).collect(),
        span: D,
    }
}

fn frame_arg(name: &str, v: &Vector3<f64>) -> FrameArg {
    FrameArg {
        name: ident(name),
        vector: vector(v),
        span: D,
    }
}

/// The evidence of the state with every number as it will be printed.
fn printed_evidence(c: &ComplianceResult) -> ComplianceEvidence {
    match c.evidence {
        ComplianceEvidence::OneSurface {
            misalignment_deg,
            buffer_mm,
            d_start_mm,
            d_mm,
            f_max_n,
            mu,
        } => ComplianceEvidence::OneSurface {
            misalignment_deg: nearest(misalignment_deg),
            buffer_mm: nearest(buffer_mm),
            d_start_mm: nearest(d_start_mm),
            d_mm: nearest(d_mm),
            f_max_n: nearest(f_max_n),
            mu: nearest(mu),
        },
        ComplianceEvidence::TwoSurfaces {
            misalignment_deg,
            buffer_angle_deg,
            d_mm,
            f_max_n,
        } => ComplianceEvidence::TwoSurfaces {
            misalignment_deg: nearest(misalignment_deg),
            buffer_angle_deg: nearest(buffer_angle_deg),
            d_mm: nearest(d_mm),
            f_max_n: nearest(f_max_n),
        },
        ComplianceEvidence::Ambiguous {
            phi_x_deg,
            phi_y_deg,
            phi_z_deg,
            d_start_mm,
            d_mm,
            f_max_n,
        } => ComplianceEvidence::Ambiguous {
            phi_x_deg: nearest(phi_x_deg),
            phi_y_deg: nearest(phi_y_deg),
            phi_z_deg: nearest(phi_z_deg),
            d_start_mm: nearest(d_start_mm),
            d_mm: nearest(d_mm),
            f_max_n: nearest(f_max_n),
        },
    }
}

fn bound(axis: &str, comparison: Comparison, k_n_per_mm: f64) -> StiffnessBound {
    let value = match comparison {
        Comparison::Ge | Comparison::Gt => significant(k_n_per_mm, f64::ceil),
        Comparison::Le | Comparison::Lt => significant(k_n_per_mm, f64::floor),
        Comparison::Eq => nearest(k_n_per_mm),
    };
    StiffnessBound {
        axis: ident(axis),
        comparison,
        value: quantity(value, "N/mm"),
        span: D,
    }
}

/// The stiffness bounds of each configuration, in the axis names of
/// grammar/LANGUAGE.md.
fn stiffness(evidence: &ComplianceEvidence, b: &StiffnessBounds) -> Vec<StiffnessBound> {
    let k = |v: Option<super::compliance::Bound>| v.map(|b| b.stiffness_n_per_mm);
    let mut out = Vec::new();
    match evidence {
        ComplianceEvidence::OneSurface { .. } => {
            // eq. 3.26 on x and z, eq. 3.29 on y (none when φ_max = 0).
            if let Some(v) = k(b.x.at_least) {
                out.push(bound("x", Comparison::Ge, v));
            }
            if let Some(v) = k(b.y.at_most) {
                out.push(bound("y", Comparison::Le, v));
            }
            if let Some(v) = k(b.z.at_least) {
                out.push(bound("z", Comparison::Ge, v));
            }
        }
        ComplianceEvidence::TwoSurfaces { .. } => {
            // eq. 3.33, the same on both constrained axes.
            if let Some(v) = k(b.y.at_most) {
                out.push(bound("across", Comparison::Le, v));
            }
        }
        ComplianceEvidence::Ambiguous { .. } => {
            // eq. 3.34/3.35 meet: the two-stage controller's one value
            // (eq. 3.36); y from eq. 3.33 and the rotation about x.
            if let Some(v) = k(b.z.at_least) {
                out.push(bound("z", Comparison::Eq, v));
            }
            if let Some(v) = k(b.y.at_most) {
                out.push(bound("y", Comparison::Le, v));
            }
        }
    }
    out
}

/// The `comply` block of the state: `surface(normal f̂_cⁿ)` for one
/// constraint, `edge(direction v̂ⁿ, normal θⁿ)` for two, `surface(normal,
/// direction)` for an ambiguous state; the stiffness bounds and the nominal
/// force along the frame's normal. `None` in free motion.
pub fn comply_block(a: &ContactAnalysis) -> Option<Comply> {
    let c = a.compliance.as_ref()?;
    let evidence = printed_evidence(c);
    let bounds = derive_bounds(&evidence).ok()?;
    let (kind, args) = match evidence {
        ComplianceEvidence::OneSurface { .. } => (
            "surface",
            vec![frame_arg("normal", &c.nominal_force_direction)],
        ),
        ComplianceEvidence::TwoSurfaces { .. } => (
            "edge",
            vec![
                frame_arg("direction", &c.frame.x),
                frame_arg("normal", &c.nominal_force_direction),
            ],
        ),
        ComplianceEvidence::Ambiguous { .. } => (
            "surface",
            vec![
                frame_arg("normal", &c.frame.y),
                frame_arg("direction", &c.frame.x),
            ],
        ),
    };
    let mut items = Vec::new();
    let bounds_list = stiffness(&evidence, &bounds);
    if !bounds_list.is_empty() {
        items.push(Item::new(ComplyItem::Stiffness(bounds_list), D));
    }
    items.push(Item::new(
        ComplyItem::Force(NominalForce {
            // eq. 3.27–3.29 (f_max / 2) or eq. 3.32.
            magnitude: quantity(nearest(bounds.nominal_force_n), "N"),
            mode: ForceMode::Along,
            direction: Direction::Named(ident("normal")),
            span: D,
        }),
        D,
    ));
    Some(Comply {
        frame: Frame {
            kind: ident(kind),
            args,
            span: D,
        },
        body: Block::new(items, D),
    })
}

/// The `evidence` entries the bounds come from, under the keys of
/// `phd_compiler::check::EVIDENCE_KEYS`: `demos`, `misalignment` (φ_max),
/// `theta_b`, `buffer` (b), `d_start`, `d`, `f_max`, `mu`. An ambiguous
/// state writes its largest rotation as `misalignment` and φ_x as `theta_b`
/// (eq. 3.36 takes θ_b = φ_x); the checker does not re-derive that case.
pub fn evidence_entries(a: &ContactAnalysis) -> Vec<EvidenceEntry> {
    let mut out = vec![entry("demos", a.tests.len() as f64, "")];
    let Some(c) = a.compliance.as_ref() else {
        return out;
    };
    match printed_evidence(c) {
        ComplianceEvidence::OneSurface {
            misalignment_deg,
            buffer_mm,
            d_start_mm,
            d_mm,
            f_max_n,
            mu,
        } => out.extend([
            entry("misalignment", misalignment_deg, "deg"),
            entry("buffer", buffer_mm, "mm"),
            entry("d_start", d_start_mm, "mm"),
            entry("d", d_mm, "mm"),
            entry("f_max", f_max_n, "N"),
            entry("mu", mu, ""),
        ]),
        ComplianceEvidence::TwoSurfaces {
            misalignment_deg,
            buffer_angle_deg,
            d_mm,
            f_max_n,
        } => {
            out.extend([
                entry("misalignment", misalignment_deg, "deg"),
                entry("theta_b", buffer_angle_deg, "deg"),
                entry("d", d_mm, "mm"),
                entry("f_max", f_max_n, "N"),
            ]);
            out.extend(a.mu.map(|mu| entry("mu", nearest(mu), "")));
        }
        ComplianceEvidence::Ambiguous {
            phi_x_deg,
            phi_y_deg,
            phi_z_deg,
            d_start_mm,
            d_mm,
            f_max_n,
        } => {
            out.extend([
                entry(
                    "misalignment",
                    phi_x_deg.max(phi_y_deg).max(phi_z_deg),
                    "deg",
                ),
                entry("theta_b", phi_x_deg, "deg"),
                entry("d_start", d_start_mm, "mm"),
                entry("d", d_mm, "mm"),
                entry("f_max", f_max_n, "N"),
            ]);
            out.extend(a.mu.map(|mu| entry("mu", nearest(mu), "")));
        }
    }
    out
}

/// The motion the contact analysis decides: along the nominal direction v̂ⁿ
/// (the frame's `direction`) when the state's motion is a straight line
/// (two constraints, §3.5.2.2, or ambiguous, §3.5.2.3). `None` for one
/// surface, whose path in X_A is the free-space planner's, and in free motion.
pub fn motion(a: &ContactAnalysis) -> Option<Move> {
    let c = a.compliance.as_ref()?;
    match c.evidence {
        ComplianceEvidence::OneSurface { .. } => None,
        ComplianceEvidence::TwoSurfaces { .. } | ComplianceEvidence::Ambiguous { .. } => {
            Some(Move {
                target: MoveTarget::Along(Direction::Named(ident("direction"))),
                span: D,
            })
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn four_significant_digits_round_the_asked_way() {
        assert_eq!(nearest(0.823_456), 0.8235);
        assert_eq!(significant(0.823_41, f64::ceil), 0.8235);
        assert_eq!(significant(1.213_49, f64::floor), 1.213);
        assert_eq!(nearest(189.04), 189.0);
        assert_eq!(nearest(1234.5), 1235.0);
        assert_eq!(significant(12_345.0, f64::floor), 12_340.0);
        assert_eq!(nearest(0.0), 0.0);
    }
}
