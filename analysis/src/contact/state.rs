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
    constraint_force_max, friction_coefficient_max, preprocess, ContactSample, ForceOptions,
    GravityLoad,
};
use super::misalignment::{self as mis, SurfaceFrame};
use super::views::{one_surface_view, two_surface_view, OneSurfaceView, TwoSurfaceView};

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
