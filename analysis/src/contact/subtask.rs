//! A contact state's analysis as task-AST pieces for its `guarded` subtask:
//! the `comply` block (frame, stiffness bounds, nominal force; thesis §3.5),
//! the `evidence` entries the checker re-derives those bounds from (E0306),
//! and the `move along direction` of a state whose motion is a straight line
//! (two constraints, or ambiguous). The motion across one surface is a path
//! inside X_A, which the free-space planner builds from the state's
//! [`SurfacePath`](super::SurfacePath)s. Analysis builds AST nodes with the
//! detached span; the printer writes them.
//!
//! Numbers follow the builder's policy (angles 0.01°, lengths 0.001 mm,
//! forces 0.01 N, μ 0.001, directions 0.001, stiffness four significant
//! digits). The bounds are derived again from the evidence as printed and
//! rounded outwards (a lower bound up, an upper bound down), so the script
//! satisfies exactly the inequalities the checker derives from what it
//! reads.

use std::fmt;

use nalgebra::Vector3;
use phd_compiler::syntax::ast::{
    Block, Comparison, Comply, ComplyItem, Direction, EvidenceEntry, ForceMode, Frame, FrameArg,
    Item, Move, MoveTarget, NominalForce, StiffnessBound,
};
use phd_compiler::syntax::build::{
    bound as rounded_bound, direction, evidence_entry as entry, ident, quantity, rounded,
    BuildError, Measure, Rounding,
};
use phd_compiler::Span;

use super::compliance::{derive_bounds, ComplianceError, ComplianceEvidence, StiffnessBounds};
use super::state::{ComplianceResult, ContactAnalysis};

const D: Span = Span::DETACHED;

/// Why a contact state's `comply` block cannot be written.
#[derive(Debug, Clone, PartialEq)]
pub enum ComplyError {
    /// A number the builder refuses (not finite, a zero direction).
    Number(BuildError),
    /// The evidence as printed yields no stiffness (a misalignment that
    /// rounds to zero where the formula divides by it, an empty range).
    Compliance(ComplianceError),
}

impl fmt::Display for ComplyError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            ComplyError::Number(e) => write!(f, "comply block: {e}"),
            ComplyError::Compliance(e) => write!(f, "the evidence as printed: {e}"),
        }
    }
}

impl std::error::Error for ComplyError {}

impl From<BuildError> for ComplyError {
    fn from(e: BuildError) -> Self {
        ComplyError::Number(e)
    }
}

fn nearest(v: f64, m: Measure) -> Result<f64, BuildError> {
    rounded(v, m, Rounding::Nearest)
}

fn frame_arg(name: &str, v: &Vector3<f64>) -> Result<FrameArg, BuildError> {
    Ok(FrameArg {
        name: ident(name),
        vector: direction(v.as_slice())?,
        span: D,
    })
}

/// The evidence of the state with every number as it will be printed.
fn printed_evidence(c: &ComplianceResult) -> Result<ComplianceEvidence, BuildError> {
    use Measure::{Angle, Force, Length, Number};
    Ok(match c.evidence {
        ComplianceEvidence::OneSurface {
            misalignment_deg,
            buffer_mm,
            d_start_mm,
            d_mm,
            f_max_n,
            mu,
        } => ComplianceEvidence::OneSurface {
            misalignment_deg: nearest(misalignment_deg, Angle)?,
            buffer_mm: nearest(buffer_mm, Length)?,
            d_start_mm: nearest(d_start_mm, Length)?,
            d_mm: nearest(d_mm, Length)?,
            f_max_n: nearest(f_max_n, Force)?,
            mu: nearest(mu, Number)?,
        },
        ComplianceEvidence::TwoSurfaces {
            misalignment_deg,
            buffer_angle_deg,
            d_mm,
            f_max_n,
        } => ComplianceEvidence::TwoSurfaces {
            misalignment_deg: nearest(misalignment_deg, Angle)?,
            buffer_angle_deg: nearest(buffer_angle_deg, Angle)?,
            d_mm: nearest(d_mm, Length)?,
            f_max_n: nearest(f_max_n, Force)?,
        },
        ComplianceEvidence::Ambiguous {
            phi_x_deg,
            phi_y_deg,
            phi_z_deg,
            d_start_mm,
            d_mm,
            f_max_n,
        } => ComplianceEvidence::Ambiguous {
            phi_x_deg: nearest(phi_x_deg, Angle)?,
            phi_y_deg: nearest(phi_y_deg, Angle)?,
            phi_z_deg: nearest(phi_z_deg, Angle)?,
            d_start_mm: nearest(d_start_mm, Length)?,
            d_mm: nearest(d_mm, Length)?,
            f_max_n: nearest(f_max_n, Force)?,
        },
    })
}

/// A stiffness bound rounded outwards: a lower bound up, an upper bound
/// down, so the printed bound still satisfies the inequality it comes from.
fn bound(
    axis: &str,
    comparison: Comparison,
    k_n_per_mm: f64,
) -> Result<StiffnessBound, BuildError> {
    let rounding = match comparison {
        Comparison::Ge | Comparison::Gt => Rounding::Up,
        Comparison::Le | Comparison::Lt => Rounding::Down,
        Comparison::Eq => Rounding::Nearest,
    };
    Ok(StiffnessBound {
        axis: ident(axis),
        comparison,
        value: rounded_bound(k_n_per_mm, Measure::Stiffness, rounding)?,
        span: D,
    })
}

/// The stiffness bounds of each configuration, in the axis names of
/// grammar/LANGUAGE.md.
fn stiffness(
    evidence: &ComplianceEvidence,
    b: &StiffnessBounds,
) -> Result<Vec<StiffnessBound>, BuildError> {
    let k = |v: Option<super::compliance::Bound>| v.map(|b| b.stiffness_n_per_mm);
    let wanted: Vec<(&str, Comparison, Option<f64>)> = match evidence {
        // eq. 3.26 on x and z, eq. 3.29 on y (none when φ_max = 0).
        ComplianceEvidence::OneSurface { .. } => vec![
            ("x", Comparison::Ge, k(b.x.at_least)),
            ("y", Comparison::Le, k(b.y.at_most)),
            ("z", Comparison::Ge, k(b.z.at_least)),
        ],
        // eq. 3.33, the same on both constrained axes.
        ComplianceEvidence::TwoSurfaces { .. } => {
            vec![("across", Comparison::Le, k(b.y.at_most))]
        }
        // eq. 3.34/3.35 meet: the two-stage controller's one value
        // (eq. 3.36); y from eq. 3.33 and the rotation about x.
        ComplianceEvidence::Ambiguous { .. } => vec![
            ("z", Comparison::Eq, k(b.z.at_least)),
            ("y", Comparison::Le, k(b.y.at_most)),
        ],
    };
    wanted
        .into_iter()
        .filter_map(|(axis, c, v)| v.map(|v| bound(axis, c, v)))
        .collect()
}

/// The `comply` block of the state: `surface(normal f̂_cⁿ)` for one
/// constraint, `edge(direction v̂ⁿ, normal θⁿ)` for two, `surface(normal,
/// direction)` for an ambiguous state; the stiffness bounds and the nominal
/// force along the frame's normal. `Ok(None)` when the state has no
/// compliance (no constraint force: the configuration is free).
pub fn comply_block(a: &ContactAnalysis) -> Result<Option<Comply>, ComplyError> {
    let Some(c) = a.compliance.as_ref() else {
        return Ok(None);
    };
    let evidence = printed_evidence(c)?;
    let bounds = derive_bounds(&evidence).map_err(ComplyError::Compliance)?;
    let (kind, args) = match evidence {
        ComplianceEvidence::OneSurface { .. } => (
            "surface",
            vec![frame_arg("normal", &c.nominal_force_direction)?],
        ),
        ComplianceEvidence::TwoSurfaces { .. } => (
            "edge",
            vec![
                frame_arg("direction", &c.frame.x)?,
                frame_arg("normal", &c.nominal_force_direction)?,
            ],
        ),
        ComplianceEvidence::Ambiguous { .. } => (
            "surface",
            vec![
                frame_arg("normal", &c.frame.y)?,
                frame_arg("direction", &c.frame.x)?,
            ],
        ),
    };
    let mut items = Vec::new();
    let bounds_list = stiffness(&evidence, &bounds)?;
    if !bounds_list.is_empty() {
        items.push(Item::new(ComplyItem::Stiffness(bounds_list), D));
    }
    items.push(Item::new(
        ComplyItem::Force(NominalForce {
            // eq. 3.27–3.29 (f_max / 2) or eq. 3.32.
            magnitude: quantity(bounds.nominal_force_n, Measure::Force)?,
            mode: ForceMode::Along,
            direction: Direction::Named(ident("normal")),
            span: D,
        }),
        D,
    ));
    Ok(Some(Comply {
        frame: Frame {
            kind: ident(kind),
            args,
            span: D,
        },
        body: Block::new(items, D),
    }))
}

/// The `evidence` entries the bounds come from, under the keys of
/// `phd_compiler::check::EVIDENCE_KEYS`: `demos`, `misalignment` (φ_max),
/// `theta_b`, `buffer` (b), `d_start`, `d`, `f_max`, `mu`. An ambiguous
/// state writes its largest rotation as `misalignment` and φ_x as `theta_b`
/// (eq. 3.36 takes θ_b = φ_x); the checker does not re-derive that case.
pub fn evidence_entries(a: &ContactAnalysis) -> Result<Vec<EvidenceEntry>, BuildError> {
    use Measure::{Angle, Force, Length, Number};
    let mut out = vec![entry("demos", a.tests.len() as f64, Number)?];
    let Some(c) = a.compliance.as_ref() else {
        return Ok(out);
    };
    let mu_entry = a.mu.map(|mu| entry("mu", mu, Number)).transpose()?;
    match printed_evidence(c)? {
        ComplianceEvidence::OneSurface {
            misalignment_deg,
            buffer_mm,
            d_start_mm,
            d_mm,
            f_max_n,
            mu,
        } => out.extend([
            entry("misalignment", misalignment_deg, Angle)?,
            entry("buffer", buffer_mm, Length)?,
            entry("d_start", d_start_mm, Length)?,
            entry("d", d_mm, Length)?,
            entry("f_max", f_max_n, Force)?,
            entry("mu", mu, Number)?,
        ]),
        ComplianceEvidence::TwoSurfaces {
            misalignment_deg,
            buffer_angle_deg,
            d_mm,
            f_max_n,
        } => {
            out.extend([
                entry("misalignment", misalignment_deg, Angle)?,
                entry("theta_b", buffer_angle_deg, Angle)?,
                entry("d", d_mm, Length)?,
                entry("f_max", f_max_n, Force)?,
            ]);
            out.extend(mu_entry);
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
                    Angle,
                )?,
                entry("theta_b", phi_x_deg, Angle)?,
                entry("d_start", d_start_mm, Length)?,
                entry("d", d_mm, Length)?,
                entry("f_max", f_max_n, Force)?,
            ]);
            out.extend(mu_entry);
        }
    }
    Ok(out)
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
