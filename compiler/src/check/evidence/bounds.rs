//! The compliance-selection formulas of thesis §3.5.2, the single
//! implementation the checker (E0306) and the contact analysis both use: the
//! range of a diagonal stiffness K in the surface frame (eq. 3.24) and the
//! nominal force for which a compliance controller `f = K(x_ref − x)` (3.22,
//! reference 3.23) succeeds despite the misalignment seen in the
//! demonstrations: one constraint (eq. 3.26, 3.29), two (3.32, 3.33), and the
//! ambiguous case's two-stage controller (3.34–3.36).
//!
//! Everything here is a pure function of the `evidence` numbers a `.phd`
//! script carries, so the checker re-derives the bounds after a hand edit.
//! Bounds are exact; the thesis prints them to 0.1 N/mm (see
//! [`StiffnessBounds::rounded_like_thesis`]).

use std::fmt;

/// The measured numbers the bounds come from, in the units a script prints.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum ComplianceEvidence {
    /// §3.5.2.1: one constraint surface.
    OneSurface {
        /// φ_max, largest detected misalignment, degrees.
        misalignment_deg: f64,
        /// b, buffer to the boundary of X_A, mm.
        buffer_mm: f64,
        /// d_start, start length without the buffer requirement, mm.
        d_start_mm: f64,
        /// d, largest distance from the state's start, mm.
        d_mm: f64,
        /// f_max, largest demonstrated constraint force, N.
        f_max_n: f64,
        /// μ, largest demonstrated friction coefficient (eq. 3.7).
        mu: f64,
    },
    /// §3.5.2.2: two constraint surfaces (an edge).
    TwoSurfaces {
        misalignment_deg: f64,
        /// θ_b, buffer angle of the force direction inside F_A, degrees.
        buffer_angle_deg: f64,
        d_mm: f64,
        f_max_n: f64,
    },
    /// §3.5.2.3: one or two surfaces; the two-stage controller (3.36).
    Ambiguous {
        /// Largest rotations about the frame axes (x = v̂ⁿ, y = f̂_cⁿ), deg.
        phi_x_deg: f64,
        phi_y_deg: f64,
        phi_z_deg: f64,
        d_start_mm: f64,
        d_mm: f64,
        f_max_n: f64,
    },
}

/// A surface-frame axis of the stiffness matrix (eq. 3.24).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Axis {
    X,
    Y,
    Z,
}

impl fmt::Display for Axis {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            Axis::X => "x",
            Axis::Y => "y",
            Axis::Z => "z",
        })
    }
}

/// One side of a stiffness range and the inequality it comes from.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Bound {
    pub stiffness_n_per_mm: f64,
    /// The thesis equation, e.g. `"3.26"`.
    pub equation: &'static str,
}

/// The acceptable range of one diagonal stiffness component.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct AxisRange {
    pub at_least: Option<Bound>,
    pub at_most: Option<Bound>,
}

/// Bounds on the diagonal stiffness in the surface frame, and the force.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StiffnessBounds {
    pub x: AxisRange,
    pub y: AxisRange,
    pub z: AxisRange,
    /// Nominal constraint force magnitude fⁿ, N (f_max/2, or eq. 3.32).
    pub nominal_force_n: f64,
    /// Equation of the nominal force.
    pub nominal_force_equation: &'static str,
    /// Two-stage controller (3.36): the stiffness holds up to this distance,
    /// after which the detected directions replace the nominal ones.
    pub first_stage_mm: Option<f64>,
}

/// The resolution at which the thesis prints stiffness (0.8, 1.2 N/mm).
pub const PRINT_RESOLUTION_N_PER_MM: f64 = 0.1;

impl StiffnessBounds {
    pub fn axis(&self, axis: Axis) -> &AxisRange {
        match axis {
            Axis::X => &self.x,
            Axis::Y => &self.y,
            Axis::Z => &self.z,
        }
    }

    /// Rounded to the nearest 0.1 N/mm, as §3.6 prints them: 0.823 → 0.8
    /// (3.37) and 1.213 → 1.2 (3.38). Nearest rounding can move a lower
    /// bound down (0.8 < 0.823): the checker should compare against the
    /// exact bounds with half the print resolution as tolerance.
    pub fn rounded_like_thesis(&self) -> StiffnessBounds {
        let round = |b: Option<Bound>| {
            b.map(|b| Bound {
                stiffness_n_per_mm: (b.stiffness_n_per_mm / PRINT_RESOLUTION_N_PER_MM).round()
                    * PRINT_RESOLUTION_N_PER_MM,
                ..b
            })
        };
        let axis = |r: AxisRange| AxisRange {
            at_least: round(r.at_least),
            at_most: round(r.at_most),
        };
        StiffnessBounds {
            x: axis(self.x),
            y: axis(self.y),
            z: axis(self.z),
            ..*self
        }
    }
}

/// Why no stiffness satisfies the inequalities, or the evidence is unusable.
#[derive(Debug, Clone, PartialEq)]
pub enum ComplianceError {
    /// Lower bound above upper bound on one axis.
    EmptyRange {
        axis: Axis,
        lower: Bound,
        upper: Bound,
    },
    /// An evidence number outside its domain (b ≤ 0, f_max ≤ 0, …).
    InvalidEvidence {
        field: &'static str,
        value: f64,
        requirement: &'static str,
    },
}

impl ComplianceError {
    /// How far the range is empty, N/mm (lower − upper).
    pub fn conflict_n_per_mm(&self) -> Option<f64> {
        match self {
            ComplianceError::EmptyRange { lower, upper, .. } => {
                Some(lower.stiffness_n_per_mm - upper.stiffness_n_per_mm)
            }
            ComplianceError::InvalidEvidence { .. } => None,
        }
    }
}

impl fmt::Display for ComplianceError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            ComplianceError::EmptyRange { axis, lower, upper } => write!(
                f,
                "no stiffness k_{axis} satisfies both k_{axis} >= {:.3} N/mm (eq. {}) and k_{axis} <= {:.3} N/mm (eq. {}): \
                 the range is empty by {:.3} N/mm",
                lower.stiffness_n_per_mm,
                lower.equation,
                upper.stiffness_n_per_mm,
                upper.equation,
                lower.stiffness_n_per_mm - upper.stiffness_n_per_mm
            ),
            ComplianceError::InvalidEvidence { field, value, requirement } => {
                write!(f, "evidence {field} = {value} is unusable: it must be {requirement}")
            }
        }
    }
}

impl std::error::Error for ComplianceError {}

fn positive(field: &'static str, value: f64) -> Result<f64, ComplianceError> {
    if value.is_finite() && value > 0.0 {
        Ok(value)
    } else {
        Err(ComplianceError::InvalidEvidence {
            field,
            value,
            requirement: "a finite number > 0",
        })
    }
}

fn non_negative(field: &'static str, value: f64) -> Result<f64, ComplianceError> {
    if value.is_finite() && value >= 0.0 {
        Ok(value)
    } else {
        Err(ComplianceError::InvalidEvidence {
            field,
            value,
            requirement: "a finite number >= 0",
        })
    }
}

/// An upper bound `f_max ... / (φ d)`: no bound at all when nothing is
/// misaligned (φ = 0 cannot raise the force).
fn upper(value: f64, equation: &'static str) -> Option<Bound> {
    value.is_finite().then_some(Bound {
        stiffness_n_per_mm: value,
        equation,
    })
}

fn check_range(axis: Axis, range: AxisRange) -> Result<AxisRange, ComplianceError> {
    if let (Some(lower), Some(upper)) = (range.at_least, range.at_most) {
        if lower.stiffness_n_per_mm > upper.stiffness_n_per_mm * (1.0 + 1e-12) {
            return Err(ComplianceError::EmptyRange { axis, lower, upper });
        }
    }
    Ok(range)
}

/// Re-derives the stiffness bounds and nominal force from the evidence.
pub fn derive_bounds(evidence: &ComplianceEvidence) -> Result<StiffnessBounds, ComplianceError> {
    match *evidence {
        ComplianceEvidence::OneSurface {
            misalignment_deg,
            buffer_mm,
            d_start_mm,
            d_mm,
            f_max_n,
            mu,
        } => {
            let phi = non_negative("misalignment", misalignment_deg)?.to_radians();
            let b = positive("buffer", buffer_mm)?;
            non_negative("d_start", d_start_mm)?;
            let d = positive("d", d_mm)?;
            let f_max = positive("f_max", f_max_n)?;
            let mu = non_negative("mu", mu)?;
            // eq. 3.26: k_xz >= f_max (φ_max + μ) / b, φ in radians (the
            // small-angle form of eq. 3.25).
            let k_xz_min = Bound {
                stiffness_n_per_mm: f_max * (phi + mu) / b,
                equation: "3.26",
            };
            // eq. 3.29: k_y <= f_max / (2 φ_max d), with d the largest
            // distance from the state's start (not d − d_start: the thesis's
            // 1.2 N/mm comes out with d = 189 mm; 174 mm would give 1.3).
            let k_y_max = upper(f_max / (2.0 * phi * d), "3.29");
            let xz = AxisRange {
                at_least: Some(k_xz_min),
                at_most: None,
            };
            Ok(StiffnessBounds {
                x: xz,
                y: AxisRange {
                    at_least: None,
                    at_most: k_y_max,
                },
                z: xz,
                nominal_force_n: f_max / 2.0, // §3.5.2.1: fⁿ = f_max / 2
                nominal_force_equation: "3.27-3.29",
                first_stage_mm: None,
            })
        }
        ComplianceEvidence::TwoSurfaces {
            misalignment_deg,
            buffer_angle_deg,
            d_mm,
            f_max_n,
        } => {
            let phi = non_negative("misalignment", misalignment_deg)?.to_radians();
            let theta_b = positive("buffer_angle", buffer_angle_deg)?.to_radians();
            if theta_b >= std::f64::consts::FRAC_PI_2 {
                return Err(ComplianceError::InvalidEvidence {
                    field: "buffer_angle",
                    value: buffer_angle_deg,
                    requirement: "below 90 deg",
                });
            }
            let d = positive("d", d_mm)?;
            let f_max = positive("f_max", f_max_n)?;
            let s = theta_b.sin();
            // eq. 3.33: k_yz <= f_max sin θ_b / (φ_max d (1 + sin θ_b))
            let k_yz_max = upper(f_max * s / (phi * d * (1.0 + s)), "3.33");
            let yz = AxisRange {
                at_least: None,
                at_most: k_yz_max,
            };
            Ok(StiffnessBounds {
                x: AxisRange::default(), // not restricted with two constraints
                y: yz,
                z: yz,
                nominal_force_n: f_max / (1.0 + s), // eq. 3.32
                nominal_force_equation: "3.32",
                first_stage_mm: None,
            })
        }
        ComplianceEvidence::Ambiguous {
            phi_x_deg,
            phi_y_deg,
            phi_z_deg,
            d_start_mm,
            d_mm,
            f_max_n,
        } => {
            let phi_x = non_negative("phi_x", phi_x_deg)?.to_radians();
            let phi_y = positive("phi_y", phi_y_deg)?.to_radians();
            let phi_z = non_negative("phi_z", phi_z_deg)?.to_radians();
            let d_start = positive("d_start", d_start_mm)?;
            positive("d", d_mm)?;
            let f_max = positive("f_max", f_max_n)?;
            // eq. 3.34 (one surface: z error below the wedge buffer φ_y d)
            // and eq. 3.35 (two surfaces: force direction within θ_b = φ_x)
            // meet at one value that falls with d; eq. 3.36 holds it at
            // d_start for the first stage of the motion.
            let k_z = phi_x * f_max / (phi_y * d_start);
            let lower = Bound {
                stiffness_n_per_mm: k_z,
                equation: "3.34/3.36",
            };
            let upper_z = Bound {
                stiffness_n_per_mm: k_z,
                equation: "3.35/3.36",
            };
            // k_y: with φ_z ≤ φ_y eq. 3.33 gives k_y = k_z; a larger φ_z
            // needs a lower k_y to keep the force under f_max (§3.5.2.3).
            let k_y = phi_x * f_max / (phi_y.max(phi_z) * d_start);
            let theta_b = phi_x;
            Ok(StiffnessBounds {
                x: AxisRange::default(), // errors along a straight line do not matter
                y: check_range(
                    Axis::Y,
                    AxisRange {
                        at_least: None,
                        at_most: upper(k_y, "3.33/3.36"),
                    },
                )?,
                z: check_range(
                    Axis::Z,
                    AxisRange {
                        at_least: Some(lower),
                        at_most: Some(upper_z),
                    },
                )?,
                nominal_force_n: f_max / (1.0 + theta_b.sin()), // eq. 3.32 with θ_b = φ_x,max
                nominal_force_equation: "3.32",
                first_stage_mm: Some(d_start),
            })
        }
    }
}

/// Intersects two bound sets (e.g. the one- and two-surface readings of an
/// ambiguous state, or a target's wrist limits): the tighter side wins, and
/// an empty intersection names both inequalities.
pub fn intersect(
    a: &StiffnessBounds,
    b: &StiffnessBounds,
) -> Result<[AxisRange; 3], ComplianceError> {
    let tighter_lower = |p: Option<Bound>, q: Option<Bound>| match (p, q) {
        (Some(p), Some(q)) => Some(if p.stiffness_n_per_mm >= q.stiffness_n_per_mm {
            p
        } else {
            q
        }),
        (p, q) => p.or(q),
    };
    let tighter_upper = |p: Option<Bound>, q: Option<Bound>| match (p, q) {
        (Some(p), Some(q)) => Some(if p.stiffness_n_per_mm <= q.stiffness_n_per_mm {
            p
        } else {
            q
        }),
        (p, q) => p.or(q),
    };
    let mut out = [AxisRange::default(); 3];
    for (i, axis) in [Axis::X, Axis::Y, Axis::Z].into_iter().enumerate() {
        let (ra, rb) = (a.axis(axis), b.axis(axis));
        out[i] = check_range(
            axis,
            AxisRange {
                at_least: tighter_lower(ra.at_least, rb.at_least),
                at_most: tighter_upper(ra.at_most, rb.at_most),
            },
        )?;
    }
    Ok(out)
}
