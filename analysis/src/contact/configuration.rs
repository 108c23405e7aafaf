//! Which constraint a contact state is (thesis §3.4.2): one surface when the
//! constraint-force direction f̂_c stays constant (mean-angle test, eq. 3.8),
//! two surfaces when the motion is a straight line (line fit against the
//! position noise, App. I/II), ambiguous when both hold in every
//! demonstration (analysed both ways, §3.5.2.3).

use std::fmt;

use nalgebra::{Matrix3, SymmetricEigen, Vector3};

use super::forces::ContactSample;

/// Thresholds of the configuration tests.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ConfigurationOptions {
    /// Mean β below which f̂_c counts as constant (eq. 3.8); the thesis
    /// measured it over a known single surface and used 5° (§4.4).
    pub mean_angle_threshold_rad: f64,
    /// Standard deviation of the position noise σ_n, mm (§4.4: 1.0 mm).
    pub position_noise_sigma_mm: f64,
    /// Constraint force below which a sample is not in contact, N.
    pub min_constraint_force_n: f64,
    /// Fraction of samples in contact above which a demonstration is in
    /// contact (and below `1 − this`, free).
    pub contact_fraction: f64,
}

impl Default for ConfigurationOptions {
    fn default() -> Self {
        ConfigurationOptions {
            mean_angle_threshold_rad: 5f64.to_radians(),
            position_noise_sigma_mm: 1.0,
            min_constraint_force_n: 1.0,
            contact_fraction: 0.5,
        }
    }
}

/// The constraint configuration of a contact state.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Configuration {
    /// No constraint force: free motion.
    Free,
    /// One constraint surface: f̂_c constant, v̂ varies.
    OneSurface,
    /// Two constraint surfaces (an edge): v̂ constant, f̂_c varies.
    TwoSurfaces,
    /// Both constant in every demonstration: either could hold.
    Ambiguous,
}

/// The tests of §3.4.2 on one demonstration.
#[derive(Debug, Clone, PartialEq)]
pub struct DemoConfigurationTest {
    /// Share of samples with a constraint force above the minimum.
    pub contact_fraction: f64,
    /// f̄_c,i: normalised mean constraint-force direction.
    pub mean_force_direction: Option<Vector3<f64>>,
    /// Mean of β_k (eq. 3.8), radians.
    pub mean_beta_rad: Option<f64>,
    /// Samples the mean β is taken over.
    pub force_samples: usize,
    /// This demonstration alone passes the mean-angle test.
    pub force_constant: bool,
    /// v̄_i: direction of the least-squares line through the samples within
    /// 3σ_n of the first fit, oriented start → end.
    pub line_direction: Vector3<f64>,
    /// Sum of squared distances of the samples to that line, mm².
    pub line_error_mm2: f64,
    /// σ_n² [n + 2√(2n)] with n = 2K (two residual components per sample).
    pub line_threshold_mm2: f64,
    /// Samples in the line fit (K).
    pub line_samples: usize,
    /// This demonstration alone passes the line test.
    pub motion_straight: bool,
}

/// Runs the mean-angle test and the line test on one demonstration.
pub fn test_demo(samples: &[ContactSample], opts: &ConfigurationOptions) -> DemoConfigurationTest {
    let in_contact: Vec<&ContactSample> = samples
        .iter()
        .filter(|s| s.constraint_n.norm() >= opts.min_constraint_force_n)
        .collect();
    let contact_fraction = in_contact.len() as f64 / samples.len().max(1) as f64;
    // At rest f_c still holds static friction (eq. 3.6 needs |v| > 0):
    // prefer the moving samples for the direction of the constraint force.
    let moving: Vec<&ContactSample> = in_contact.iter().copied().filter(|s| s.moving).collect();
    let used = if moving.is_empty() {
        &in_contact
    } else {
        &moving
    };
    let units: Vec<Vector3<f64>> = used
        .iter()
        .filter_map(|s| s.constraint_n.try_normalize(1e-12))
        .collect();
    let mean_force_direction = units.iter().sum::<Vector3<f64>>().try_normalize(1e-12);
    let mean_beta_rad = mean_force_direction.map(|mean| {
        // eq. 3.8: β_k = arccos(f̂_c,k · f̄_c)
        units
            .iter()
            .map(|u| u.dot(&mean).clamp(-1.0, 1.0).acos())
            .sum::<f64>()
            / units.len() as f64
    });
    let force_constant = mean_beta_rad.is_some_and(|b| b < opts.mean_angle_threshold_rad);

    // The line through the samples in contact: a bounce at the first
    // contact lifts off the constraint and would tilt a short line. So
    // would a roll over the edge where the contact ends: there the force
    // turns with the contact normal, so samples whose force points well
    // away from the state's usual direction are left out of the line.
    let steady = steady_force(&in_contact);
    let points: Vec<Vector3<f64>> = if steady.len() >= 3 {
        steady.iter().map(|s| s.position_mm).collect()
    } else if in_contact.len() >= 3 {
        in_contact.iter().map(|s| s.position_mm).collect()
    } else {
        samples.iter().map(|s| s.position_mm).collect()
    };
    let line = fit_line(&points);
    // The direction from the samples near the line: the part settling into
    // an edge at the start of the state moves across it, not along it.
    let sigma = opts.position_noise_sigma_mm.max(1e-9);
    let near: Vec<Vector3<f64>> = points
        .iter()
        .copied()
        .filter(|p| {
            let d = p - line.centroid_mm;
            (d - d.dot(&line.direction) * line.direction).norm() <= 3.0 * sigma
        })
        .collect();
    let n = 2.0 * points.len() as f64;
    let line_threshold_mm2 = opts.position_noise_sigma_mm.powi(2) * (n + 2.0 * (2.0 * n).sqrt());
    // Only for a straight motion: on a curved path the points near the
    // line are a few clusters, and the whole path fixes its plane better.
    let straight = line.error_mm2 <= line_threshold_mm2;
    let direction = if straight && near.len() >= points.len() / 2 && near.len() >= 3 {
        fit_line(&near).direction
    } else {
        line.direction
    };
    DemoConfigurationTest {
        contact_fraction,
        mean_force_direction,
        mean_beta_rad,
        force_samples: units.len(),
        force_constant,
        line_direction: direction,
        line_error_mm2: line.error_mm2,
        line_threshold_mm2,
        line_samples: points.len(),
        motion_straight: straight,
    }
}

/// The samples whose measured force points near the state's usual
/// direction: within three median deviations of the direction of the
/// summed force, and never closer than [`STEADY_FORCE_MIN_DEG`]. Where the
/// demonstrator sweeps the push (an edge, Fig. 3.13) or friction turns with
/// a curved path, the median deviation is large and so is the limit: only
/// a contact normal turning through tens of degrees is cut.
fn steady_force<'a>(samples: &[&'a ContactSample]) -> Vec<&'a ContactSample> {
    let Some(mean) = samples
        .iter()
        .map(|s| s.force_n)
        .sum::<Vector3<f64>>()
        .try_normalize(1e-12)
    else {
        return samples.to_vec();
    };
    let angle = |s: &ContactSample| {
        s.force_n
            .try_normalize(1e-12)
            .map_or(std::f64::consts::PI, |u| {
                u.dot(&mean).clamp(-1.0, 1.0).acos()
            })
    };
    let mut angles: Vec<f64> = samples.iter().map(|s| angle(s)).collect();
    angles.sort_by(f64::total_cmp);
    let median = angles[angles.len() / 2];
    let limit = (3.0 * median).max(STEADY_FORCE_MIN_DEG.to_radians());
    samples
        .iter()
        .copied()
        .filter(|s| angle(s) <= limit)
        .collect()
}

/// The smallest angle [`steady_force`] cuts at: a few times the direction
/// noise of a loaded sample (0.15 N on 5 N is 1.7°).
const STEADY_FORCE_MIN_DEG: f64 = 5.0;

/// A least-squares straight line through a set of points.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LineFit {
    pub centroid_mm: Vector3<f64>,
    /// Unit direction, oriented from the first point towards the last.
    pub direction: Vector3<f64>,
    /// Sum of squared perpendicular distances, mm².
    pub error_mm2: f64,
}

/// Total least squares: the line along the principal axis of the scatter.
pub fn fit_line(points: &[Vector3<f64>]) -> LineFit {
    let k = points.len().max(1) as f64;
    let centroid = points.iter().sum::<Vector3<f64>>() / k;
    let scatter: Matrix3<f64> = points
        .iter()
        .map(|p| (p - centroid) * (p - centroid).transpose())
        .sum();
    let eig = SymmetricEigen::new(scatter);
    let (imax, _) = eig.eigenvalues.argmax();
    let mut direction: Vector3<f64> = eig.eigenvectors.column(imax).into_owned();
    if let (Some(first), Some(last)) = (points.first(), points.last()) {
        if direction.dot(&(last - first)) < 0.0 {
            direction = -direction;
        }
    }
    // The perpendicular error is the scatter not along the line.
    let error_mm2 = (eig.eigenvalues.sum() - eig.eigenvalues[imax]).max(0.0);
    LineFit {
        centroid_mm: centroid,
        direction,
        error_mm2,
    }
}

/// Why the demonstrations of a contact state have no configuration.
#[derive(Debug, Clone, PartialEq)]
pub enum ConfigurationError {
    /// Some demonstrations are in contact and others are not: the samples
    /// handed in do not belong to one contact state.
    MixedContact {
        free: Vec<String>,
        in_contact: Vec<String>,
    },
    /// Neither f̂_c nor v̂ is constant in every demonstration: the state holds
    /// a contact transition (segmentation, Ch. 4) or the thresholds are low.
    NeitherConstant {
        varying_force: Vec<(String, f64)>,
        curved_motion: Vec<(String, f64)>,
    },
    /// No demonstration was handed in.
    NoDemonstrations,
}

impl fmt::Display for ConfigurationError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            ConfigurationError::MixedContact { free, in_contact } => write!(
                f,
                "demonstrations {} are in free motion but {} are in contact: not one contact state",
                free.join(", "),
                in_contact.join(", ")
            ),
            ConfigurationError::NeitherConstant {
                varying_force,
                curved_motion,
            } => {
                let force: Vec<String> = varying_force
                    .iter()
                    .map(|(d, b)| format!("{d} (mean β {:.1}°)", b.to_degrees()))
                    .collect();
                let line: Vec<String> = curved_motion
                    .iter()
                    .map(|(d, r)| format!("{d} (line error {r:.1}× threshold)"))
                    .collect();
                write!(
                    f,
                    "neither the constraint-force direction nor the direction of motion is constant (§3.4.2): \
                     force varies in {}; motion curves in {}",
                    force.join(", "),
                    line.join(", ")
                )
            }
            ConfigurationError::NoDemonstrations => {
                write!(f, "no demonstration samples for this contact state")
            }
        }
    }
}

impl std::error::Error for ConfigurationError {}

/// §3.4.2: combines the per-demonstration tests into the configuration.
pub fn classify(
    tests: &[(String, DemoConfigurationTest)],
    opts: &ConfigurationOptions,
) -> Result<Configuration, ConfigurationError> {
    if tests.is_empty() {
        return Err(ConfigurationError::NoDemonstrations);
    }
    let (free, in_contact): (Vec<_>, Vec<_>) = tests
        .iter()
        .partition(|(_, t)| t.contact_fraction < opts.contact_fraction);
    if in_contact.is_empty() {
        return Ok(Configuration::Free);
    }
    if !free.is_empty() {
        return Err(ConfigurationError::MixedContact {
            free: free.iter().map(|(n, _)| n.clone()).collect(),
            in_contact: in_contact.iter().map(|(n, _)| n.clone()).collect(),
        });
    }
    // The thesis asks each demonstration to pass (§3.4.2). Each test is at
    // two standard deviations, so ten straight demonstrations would fail
    // one of them about 1 − 0.977¹⁰ ≈ 21 % of the time. The state is decided
    // on the pooled statistics instead: the sample-weighted mean β against
    // the same threshold, and the summed line error against σ²[n + 2√(2n)]
    // with n = Σ 2K_i. The per-demonstration verdicts stay in the tests.
    let force_samples: usize = tests.iter().map(|(_, t)| t.force_samples).sum();
    let pooled_beta = tests
        .iter()
        .map(|(_, t)| t.mean_beta_rad.unwrap_or(f64::INFINITY) * t.force_samples as f64)
        .sum::<f64>()
        / force_samples.max(1) as f64;
    let force_constant = force_samples > 0 && pooled_beta < opts.mean_angle_threshold_rad;
    let n = tests
        .iter()
        .map(|(_, t)| 2.0 * t.line_samples as f64)
        .sum::<f64>();
    let pooled_error: f64 = tests.iter().map(|(_, t)| t.line_error_mm2).sum();
    let straight =
        pooled_error <= opts.position_noise_sigma_mm.powi(2) * (n + 2.0 * (2.0 * n).sqrt());
    match (force_constant, straight) {
        (true, false) => Ok(Configuration::OneSurface),
        (false, true) => Ok(Configuration::TwoSurfaces),
        (true, true) => Ok(Configuration::Ambiguous),
        (false, false) => Err(ConfigurationError::NeitherConstant {
            varying_force: tests
                .iter()
                .filter(|(_, t)| !t.force_constant)
                .map(|(n, t)| (n.clone(), t.mean_beta_rad.unwrap_or(f64::NAN)))
                .collect(),
            curved_motion: tests
                .iter()
                .filter(|(_, t)| !t.motion_straight)
                .map(|(n, t)| (n.clone(), t.line_error_mm2 / t.line_threshold_mm2))
                .collect(),
        }),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A slide up a face (x = −10, 1 mm/sample at 37 Hz) pressed with
    /// (−5, 0, 2) N — normal plus friction — then a roll over the top edge
    /// (a quarter circle of radius 10 about (0, 0, 60)) where the force turns
    /// with the contact normal to straight down.
    fn slide_then_roll() -> Vec<ContactSample> {
        let sample = |k: usize, p: Vector3<f64>, f: Vector3<f64>| ContactSample {
            position_mm: p,
            ..ContactSample::with_force(k as f64 / 37.0, f, false)
        };
        let mut out: Vec<ContactSample> = (0..60)
            .map(|k| {
                sample(
                    k,
                    Vector3::new(-10.0, 0.0, k as f64),
                    Vector3::new(-5.0, 0.0, 2.0),
                )
            })
            .collect();
        for j in 1..=7 {
            let a = j as f64 / 7.0 * std::f64::consts::FRAC_PI_2;
            let p = Vector3::new(-10.0 * a.cos(), 0.0, 60.0 + 10.0 * a.sin());
            let f = -5.0 * Vector3::new(a.cos(), 0.0, a.sin());
            out.push(sample(60 + j, p, f));
        }
        out
    }

    #[test]
    fn a_roll_over_the_edge_where_the_contact_ends_does_not_turn_the_line() {
        let samples = slide_then_roll();
        let opts = ConfigurationOptions {
            position_noise_sigma_mm: 0.8,
            ..ConfigurationOptions::default()
        };
        let t = test_demo(&samples, &opts);
        let tilt_deg = t.line_direction.angle(&Vector3::z()).to_degrees();
        assert!(tilt_deg < 0.01, "line turned {tilt_deg} deg by the roll");
        // The independent check that the roll matters: a line through every
        // sample turns by far more.
        let all: Vec<Vector3<f64>> = samples.iter().map(|s| s.position_mm).collect();
        assert!(fit_line(&all).direction.angle(&Vector3::z()).to_degrees() > 0.5);
    }
}
