//! The analysis of one contact state over all demonstrations (thesis Ch. 3):
//! pre-processing, configuration, nominal surface, misalignment, regions of
//! acceptable motion / force, and the compliance that results.

use std::fmt;

use nalgebra::Vector3;
use phd_demo::Sample;

use super::compliance::{derive_bounds, ComplianceError, ComplianceEvidence, StiffnessBounds};
use super::configuration::{
    classify, test_demo, Configuration, ConfigurationError, ConfigurationOptions,
    DemoConfigurationTest,
};
use super::forces::{
    constraint_force_max, friction_coefficient_max, preprocess, surface_normal, ContactSample,
    ForceOptions, GravityLoad,
};
use super::misalignment::{self as mis, DemoMisalignment, SurfaceFrame};

/// The samples of one demonstration that belong to the contact state.
#[derive(Debug, Clone, Copy)]
pub struct StateSamples<'a> {
    pub demo: &'a str,
    pub samples: &'a [Sample],
}

/// Options of the contact analysis; the defaults are the thesis's (§3.6, §4.4).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ContactOptions {
    pub gravity: GravityLoad,
    pub forces: ForceOptions,
    pub configuration: ConfigurationOptions,
    /// b, buffer kept from the boundary of X_A, mm (the free-space planner
    /// may lower it when the region is narrower, §3.5.2.1).
    pub buffer_mm: f64,
    /// d_start, mean spread of the task's start positions, mm (§3.5.2.1).
    pub d_start_mm: f64,
    /// Quantile of each demonstration's per-sample μ taken as its μ (0.5:
    /// the median); μ_max is the largest over demonstrations.
    pub mu_quantile: f64,
    /// Task-wide f_max and μ_max (§3.6 uses one value for every state);
    /// `None` takes this state's own.
    pub task_f_max_n: Option<f64>,
    pub task_mu: Option<f64>,
    /// Distance bins of the force-direction band F_A.
    pub force_band_bins: usize,
}

impl Default for ContactOptions {
    fn default() -> Self {
        ContactOptions {
            gravity: GravityLoad::NONE,
            forces: ForceOptions::default(),
            configuration: ConfigurationOptions::default(),
            buffer_mm: 10.0,
            d_start_mm: 15.0,
            mu_quantile: 0.5,
            task_f_max_n: None,
            task_mu: None,
            force_band_bins: 10,
        }
    }
}

/// One demonstration's path on the detected surface (eq. 3.15), for X_A.
#[derive(Debug, Clone, PartialEq)]
pub struct SurfacePath {
    pub demo: String,
    /// (x', z') of every sample, mm, starting at the origin.
    pub points_mm: Vec<[f64; 2]>,
    /// RMS of y' about its mean (distance off the detected surface), mm:
    /// position noise only when the detected surface is right.
    pub off_surface_rms_mm: f64,
}

/// The state read as one constraint surface (§3.4.4).
#[derive(Debug, Clone, PartialEq)]
pub struct OneSurfaceView {
    pub frame: SurfaceFrame,
    /// f̂_cⁿ (eq. 3.9), world frame.
    pub nominal_normal: Vector3<f64>,
    pub misalignments: Vec<DemoMisalignment>,
    pub phi_max_rad: f64,
    /// d: largest distance from the state's start on the surface, mm.
    pub d_mm: f64,
    pub paths: Vec<SurfacePath>,
}

/// F_A: the band of demonstrated force directions θ(s) (eq. 3.21).
#[derive(Debug, Clone, PartialEq)]
pub struct ForceBand {
    /// Bin centres, distance along the motion, mm.
    pub s_mm: Vec<f64>,
    pub theta_min_rad: Vec<f64>,
    pub theta_max_rad: Vec<f64>,
    /// θⁿ in the middle of the directions every bin admits.
    pub nominal_theta_rad: f64,
    /// θ_b: from θⁿ to the nearest band edge (negative: no constant θ fits).
    pub buffer_angle_rad: f64,
}

/// The state read as two constraint surfaces (§3.4.5).
#[derive(Debug, Clone, PartialEq)]
pub struct TwoSurfaceView {
    pub frame: SurfaceFrame,
    /// v̂ⁿ (eq. 3.10), world frame.
    pub nominal_direction: Vector3<f64>,
    pub misalignments: Vec<DemoMisalignment>,
    pub phi_max_rad: f64,
    /// d: longest distance along the motion, mm.
    pub d_mm: f64,
    pub force_band: ForceBand,
    /// Nominal force direction θⁿ in the world frame.
    pub nominal_force_direction: Vector3<f64>,
}

/// The compliance for the state and the evidence it is derived from.
#[derive(Debug, Clone, PartialEq)]
pub struct ComplianceResult {
    /// The stiffness frame: x, y, z of eq. 3.24.
    pub frame: SurfaceFrame,
    pub evidence: ComplianceEvidence,
    pub bounds: StiffnessBounds,
    /// Direction of the nominal force, world frame (f̂_cⁿ, or θⁿ of F_A).
    pub nominal_force_direction: Vector3<f64>,
}

/// Everything Chapter 3 says about one contact state.
#[derive(Debug, Clone, PartialEq)]
pub struct ContactAnalysis {
    pub configuration: Configuration,
    /// The §3.4.2 tests of each demonstration.
    pub tests: Vec<(String, DemoConfigurationTest)>,
    /// μ_max (eq. 3.7), or `None` when nothing slid under a load.
    pub mu: Option<f64>,
    /// f_max, N.
    pub f_max_n: f64,
    /// Present for one surface and for an ambiguous state.
    pub one_surface: Option<OneSurfaceView>,
    /// Present for two surfaces and for an ambiguous state.
    pub two_surfaces: Option<TwoSurfaceView>,
    /// Absent in free motion.
    pub compliance: Option<ComplianceResult>,
}

/// Why a contact state could not be analysed.
#[derive(Debug, Clone, PartialEq)]
pub enum ContactError {
    /// A demonstration has too few samples to fit anything.
    TooFewSamples {
        demo: String,
        samples: usize,
    },
    Configuration(ConfigurationError),
    Compliance(ComplianceError),
}

impl fmt::Display for ContactError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            ContactError::TooFewSamples { demo, samples } => {
                write!(f, "demonstration {demo}: {samples} samples in this contact state, need at least 3")
            }
            ContactError::Configuration(e) => e.fmt(f),
            ContactError::Compliance(e) => e.fmt(f),
        }
    }
}

impl std::error::Error for ContactError {}

/// Analyses one contact state from the samples of every demonstration.
pub fn analyze_contact_state(
    states: &[StateSamples<'_>],
    opts: &ContactOptions,
) -> Result<ContactAnalysis, ContactError> {
    if let Some(s) = states.iter().find(|s| s.samples.len() < 3) {
        return Err(ContactError::TooFewSamples {
            demo: s.demo.to_string(),
            samples: s.samples.len(),
        });
    }
    let pre: Vec<Vec<ContactSample>> = states
        .iter()
        .map(|s| preprocess(s.samples, &opts.gravity, &opts.forces))
        .collect();
    let tests: Vec<(String, DemoConfigurationTest)> = states
        .iter()
        .zip(&pre)
        .map(|(s, p)| (s.demo.to_string(), test_demo(p, &opts.configuration)))
        .collect();
    let configuration =
        classify(&tests, &opts.configuration).map_err(ContactError::Configuration)?;
    let slices: Vec<&[ContactSample]> = pre.iter().map(Vec::as_slice).collect();
    let mu = opts.task_mu.or_else(|| {
        friction_coefficient_max(
            &slices,
            opts.mu_quantile,
            opts.forces.min_constraint_force_n,
        )
    });
    let f_max_n = opts
        .task_f_max_n
        .unwrap_or_else(|| constraint_force_max(&slices));
    let mut out = ContactAnalysis {
        configuration,
        tests,
        mu,
        f_max_n,
        one_surface: None,
        two_surfaces: None,
        compliance: None,
    };
    if configuration == Configuration::Free {
        return Ok(out);
    }
    let normals: Vec<Vector3<f64>> = out
        .tests
        .iter()
        .filter_map(|(_, t)| t.mean_force_direction)
        .collect();
    let directions: Vec<Vector3<f64>> = out.tests.iter().map(|(_, t)| t.line_direction).collect();
    let nominal_force = mis::nominal_direction(&normals).unwrap_or_else(Vector3::y);
    let nominal_motion = mis::nominal_direction(&directions).unwrap_or_else(Vector3::x);
    if matches!(
        configuration,
        Configuration::OneSurface | Configuration::Ambiguous
    ) {
        out.one_surface = Some(one_surface_view(
            states,
            &pre,
            &out.tests,
            nominal_force,
            opts,
        ));
    }
    if matches!(
        configuration,
        Configuration::TwoSurfaces | Configuration::Ambiguous
    ) {
        out.two_surfaces = Some(two_surface_view(
            states,
            &pre,
            &out.tests,
            nominal_motion,
            nominal_force,
            opts,
        ));
    }
    let mu_value = mu.unwrap_or(0.0);
    let (frame, evidence, direction) = match configuration {
        Configuration::OneSurface => {
            let v = out.one_surface.as_ref().ok_or(ContactError::Configuration(
                ConfigurationError::NoDemonstrations,
            ))?;
            let evidence = ComplianceEvidence::OneSurface {
                misalignment_deg: v.phi_max_rad.to_degrees(),
                buffer_mm: opts.buffer_mm,
                d_start_mm: opts.d_start_mm,
                d_mm: v.d_mm,
                f_max_n,
                mu: mu_value,
            };
            (v.frame, evidence, v.nominal_normal)
        }
        Configuration::TwoSurfaces => {
            let v = out
                .two_surfaces
                .as_ref()
                .ok_or(ContactError::Configuration(
                    ConfigurationError::NoDemonstrations,
                ))?;
            let evidence = ComplianceEvidence::TwoSurfaces {
                misalignment_deg: v.phi_max_rad.to_degrees(),
                buffer_angle_deg: v.force_band.buffer_angle_rad.to_degrees(),
                d_mm: v.d_mm,
                f_max_n,
            };
            (v.frame, evidence, v.nominal_force_direction)
        }
        _ => {
            // §3.5.2.3: the frame x = v̂ⁿ, y = f̂_cⁿ and the rotations about
            // each of its axes.
            let frame = SurfaceFrame::with_direction(nominal_motion, nominal_force);
            let mut max = [0.0f64; 3];
            for (_, t) in &out.tests {
                if let Some(n) = t.mean_force_direction {
                    let a = mis::axis_angles(&frame, n, t.line_direction);
                    for (m, v) in max.iter_mut().zip([a.phi_x_rad, a.phi_y_rad, a.phi_z_rad]) {
                        *m = m.max(v.abs());
                    }
                }
            }
            let d_mm = out.two_surfaces.as_ref().map_or(0.0, |v| v.d_mm);
            let evidence = ComplianceEvidence::Ambiguous {
                phi_x_deg: max[0].to_degrees(),
                phi_y_deg: max[1].to_degrees(),
                phi_z_deg: max[2].to_degrees(),
                d_start_mm: opts.d_start_mm,
                d_mm,
                f_max_n,
            };
            (frame, evidence, frame.y)
        }
    };
    let bounds = derive_bounds(&evidence).map_err(ContactError::Compliance)?;
    out.compliance = Some(ComplianceResult {
        frame,
        evidence,
        bounds,
        nominal_force_direction: direction,
    });
    Ok(out)
}

fn one_surface_view(
    states: &[StateSamples<'_>],
    pre: &[Vec<ContactSample>],
    tests: &[(String, DemoConfigurationTest)],
    first_guess: Vector3<f64>,
    opts: &ContactOptions,
) -> OneSurfaceView {
    let normals: Vec<Vector3<f64>> = pre
        .iter()
        .zip(tests)
        .map(|(p, (_, t))| {
            let n = surface_normal(p, opts.forces.min_constraint_force_n)
                .or(t.mean_force_direction)
                .unwrap_or(first_guess);
            // The motion lies in the surface. Noise tilts each local v̂ out
            // of it by ε, which tilts f̂_c by ε along v̂ (eq. 3.5–3.6); the
            // principal axis of the whole path is known to σ√(12/K)/L
            // (~0.07° over 170 mm), so the normal is made perpendicular to
            // it: the force keeps what only it knows, the tilt across.
            let u = t.line_direction;
            (n - n.dot(&u) * u).try_normalize(1e-9).unwrap_or(n)
        })
        .collect();
    let nominal_normal = mis::nominal_direction(&normals).unwrap_or(first_guess); // eq. 3.9
                                                                                  // x along the mean displacement over the state (§3.5.1.1: towards the
                                                                                  // point of evaluation).
    let displacement: Vector3<f64> = pre
        .iter()
        .filter_map(|p| Some(p.last()?.position_mm - p.first()?.position_mm))
        .sum();
    let frame = SurfaceFrame::with_normal(nominal_normal, displacement);
    let mut misalignments = Vec::new();
    let mut paths = Vec::new();
    let mut d_mm = 0.0f64;
    for ((state, p), normal) in states.iter().zip(pre).zip(&normals) {
        let m = mis::one_surface(&frame, state.demo, *normal);
        let positions: Vec<Vector3<f64>> = p.iter().map(|s| s.position_mm).collect();
        let local = mis::into_detected_frame(&frame, &m, &positions);
        let points_mm: Vec<[f64; 2]> = local.iter().map(|q| [q.x, q.z]).collect();
        d_mm = points_mm
            .iter()
            .map(|q| q[0].hypot(q[1]))
            .fold(d_mm, f64::max);
        // About the mean: the first sample's own noise offsets every y'.
        let count = local.len().max(1) as f64;
        let mean_y = local.iter().map(|q| q.y).sum::<f64>() / count;
        let rms = (local.iter().map(|q| (q.y - mean_y).powi(2)).sum::<f64>() / count).sqrt();
        paths.push(SurfacePath {
            demo: state.demo.to_string(),
            points_mm,
            off_surface_rms_mm: rms,
        });
        misalignments.push(m);
    }
    let phi_max_rad = misalignments
        .iter()
        .map(|m| m.angle_rad)
        .fold(0.0, f64::max);
    OneSurfaceView {
        frame,
        nominal_normal,
        misalignments,
        phi_max_rad,
        d_mm,
        paths,
    }
}

fn two_surface_view(
    states: &[StateSamples<'_>],
    pre: &[Vec<ContactSample>],
    tests: &[(String, DemoConfigurationTest)],
    nominal_direction: Vector3<f64>,
    nominal_force: Vector3<f64>,
    opts: &ContactOptions,
) -> TwoSurfaceView {
    let frame = SurfaceFrame::with_direction(nominal_direction, nominal_force);
    let min_force = opts.forces.min_constraint_force_n;
    let mut misalignments = Vec::new();
    // Per demonstration: (s along the motion, θ) of every loaded sample.
    let mut angles: Vec<Vec<(f64, f64)>> = Vec::new();
    let mut d_mm = 0.0f64;
    for ((state, p), (_, t)) in states.iter().zip(pre).zip(tests) {
        let m = mis::two_surfaces(&frame, state.demo, t.line_direction);
        let positions: Vec<Vector3<f64>> = p.iter().map(|s| s.position_mm).collect();
        let local = mis::into_detected_frame(&frame, &m, &positions);
        d_mm = local.iter().map(|q| q.x).fold(d_mm, f64::max);
        angles.push(
            p.iter()
                .zip(&local)
                .filter(|(s, _)| s.constraint_n.norm() >= min_force)
                .map(|(s, q)| (q.x, mis::force_angle(&frame, &m, s.constraint_n)))
                .collect(),
        );
        misalignments.push(m);
    }
    let phi_max_rad = misalignments
        .iter()
        .map(|m| m.angle_rad)
        .fold(0.0, f64::max);
    let force_band = force_band(&angles, opts.force_band_bins.max(1));
    let th = force_band.nominal_theta_rad;
    let nominal_force_direction = th.cos() * frame.y + th.sin() * frame.z;
    TwoSurfaceView {
        frame,
        nominal_direction,
        misalignments,
        phi_max_rad,
        d_mm,
        force_band,
        nominal_force_direction,
    }
}

/// F_A over the distance every demonstration covers: per bin, the least and
/// greatest of the demonstrations' mean θ (the mean over a bin averages the
/// sensor noise, which is not human inconsistency).
fn force_band(angles: &[Vec<(f64, f64)>], bins: usize) -> ForceBand {
    let reach = angles
        .iter()
        .map(|a| a.iter().map(|(s, _)| *s).fold(0.0, f64::max))
        .fold(f64::INFINITY, f64::min);
    let reach = if reach.is_finite() && reach > 0.0 {
        reach
    } else {
        1.0
    };
    let width = reach / bins as f64;
    let (mut s_mm, mut lo, mut hi) = (Vec::new(), Vec::new(), Vec::new());
    for b in 0..bins {
        let (a, z) = (b as f64 * width, (b + 1) as f64 * width);
        let means: Vec<f64> = angles
            .iter()
            .filter_map(|demo| {
                let in_bin: Vec<f64> = demo
                    .iter()
                    .filter(|(s, _)| *s >= a && *s < z)
                    .map(|(_, t)| *t)
                    .collect();
                (!in_bin.is_empty()).then(|| in_bin.iter().sum::<f64>() / in_bin.len() as f64)
            })
            .collect();
        if means.is_empty() {
            continue;
        }
        s_mm.push(0.5 * (a + z));
        lo.push(means.iter().copied().fold(f64::INFINITY, f64::min));
        hi.push(means.iter().copied().fold(f64::NEG_INFINITY, f64::max));
    }
    let lower = lo.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    let upper = hi.iter().copied().fold(f64::INFINITY, f64::min);
    let (nominal, buffer) = if lower.is_finite() && upper.is_finite() {
        (0.5 * (lower + upper), 0.5 * (upper - lower))
    } else {
        (0.0, 0.0)
    };
    ForceBand {
        s_mm,
        theta_min_rad: lo,
        theta_max_rad: hi,
        nominal_theta_rad: nominal,
        buffer_angle_rad: buffer,
    }
}
