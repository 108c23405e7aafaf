//! Pre-processing of one contact state (thesis §3.4.1): contact forces in
//! the world frame with the tool's weight removed, the direction of motion,
//! and the split of the contact force into its friction and constraint
//! parts (eq. 3.5–3.7).
//!
//! Sign convention: a force is the force the held part exerts on the world
//! (pushing down on a table is −z), as `phd_demo::GroundTruth` documents.

use nalgebra::Vector3;
use phd_demo::Sample;

/// What the force sensor reads because of gravity alone, so that it can be
/// removed from every sample.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GravityLoad {
    /// Mass of the tool below the force sensor, kilograms.
    pub tool_mass_kg: f64,
    /// Gravity, world frame, m/s².
    pub gravity_m_per_s2: [f64; 3],
}

impl GravityLoad {
    /// No tool weight in the recording (already compensated, or a sim that
    /// records the contact force itself).
    pub const NONE: GravityLoad = GravityLoad {
        tool_mass_kg: 0.0,
        gravity_m_per_s2: [0.0, 0.0, -9.81],
    };

    /// The force a part exerts on the world through contact, from the
    /// sensor reading. The sensor reads `f_contact − m g` (the weight hangs
    /// on it), so the contact force is `f + m g`.
    pub fn contact_force(&self, measured_n: [f64; 3]) -> Vector3<f64> {
        Vector3::from(measured_n) + self.tool_mass_kg * Vector3::from(self.gravity_m_per_s2)
    }
}

/// A sample for unit tests: at the origin, the whole force constraint force.
#[cfg(test)]
impl ContactSample {
    pub(crate) fn with_force(t_s: f64, force_n: Vector3<f64>, moving: bool) -> ContactSample {
        ContactSample {
            t_s,
            position_mm: Vector3::zeros(),
            force_n,
            velocity_mm_per_s: Vector3::zeros(),
            friction_n: Vector3::zeros(),
            constraint_n: force_n,
            moving,
        }
    }
}

/// Thresholds of the pre-processing.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ForceOptions {
    /// Width of the centred time window of the velocity fit, s.
    /// Differentiating positions magnifies their noise (§3.4.2); a tilt ε
    /// of v̂ out of the surface moves μN sin²ε of friction into f̂_c, so v̂
    /// must be good to a few degrees: at 1 mm noise, 20 mm/s and 37 Hz a
    /// 1 s window gives about 1.5°.
    pub velocity_window_s: f64,
    /// Below this speed the friction part cannot be told from the
    /// constraint part (eq. 3.5 needs |v| > 0); §4.4 uses 5 mm/s.
    pub min_speed_mm_per_s: f64,
    /// Below this constraint force the direction f̂_c is noise, and the
    /// sample counts as free motion.
    pub min_constraint_force_n: f64,
}

impl Default for ForceOptions {
    fn default() -> Self {
        ForceOptions {
            velocity_window_s: 1.0,
            min_speed_mm_per_s: 5.0,
            min_constraint_force_n: 1.0,
        }
    }
}

/// One sample after pre-processing.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ContactSample {
    pub t_s: f64,
    pub position_mm: Vector3<f64>,
    /// Contact force with gravity removed, world frame, N.
    pub force_n: Vector3<f64>,
    /// Velocity, local least-squares quadratic over the window, mm/s.
    pub velocity_mm_per_s: Vector3<f64>,
    /// Friction part f_f (eq. 3.5); zero when not moving.
    pub friction_n: Vector3<f64>,
    /// Constraint part f_c (eq. 3.6); the whole force when not moving.
    pub constraint_n: Vector3<f64>,
    /// Speed above `min_speed_mm_per_s`: f_f and f_c are separable.
    pub moving: bool,
}

impl ContactSample {
    /// Unit direction of motion v̂, if moving.
    pub fn direction(&self) -> Option<Vector3<f64>> {
        if self.moving {
            self.velocity_mm_per_s.try_normalize(1e-12)
        } else {
            None
        }
    }

    /// μ(t) = |f_f| / |f_c| (eq. 3.7), if moving with a constraint force.
    pub fn friction_coefficient(&self, min_constraint_force_n: f64) -> Option<f64> {
        let fc = self.constraint_n.norm();
        (self.moving && fc >= min_constraint_force_n).then(|| self.friction_n.norm() / fc)
    }
}

/// Fewer samples than this in a velocity window (near the ends of a
/// demonstration) leave v̂ too noisy to split the force.
const MIN_WINDOW_SAMPLES: usize = 5;

/// Pre-processes the samples of one demonstration in one contact state.
pub fn preprocess(
    samples: &[Sample],
    gravity: &GravityLoad,
    opts: &ForceOptions,
) -> Vec<ContactSample> {
    let n = samples.len();
    let (t_first, t_last) = match (samples.first(), samples.last()) {
        (Some(a), Some(b)) => (a.t_s, b.t_s),
        _ => return Vec::new(),
    };
    // A demonstration shorter than two windows still gets some velocities.
    let half = (0.5 * opts.velocity_window_s.max(0.0)).min(0.25 * (t_last - t_first));
    (0..n)
        .map(|k| {
            let t = samples[k].t_s;
            // Symmetric about the sample: a one-sided window on a curve
            // gives a chord, not the tangent, and turns friction into f̂_c.
            // Shorter windows near the ends are far noisier, and the mean of
            // f̂_c is a telescoping sum whose end terms they would dominate:
            // only full windows split the force.
            let h = half.min(t - t_first).min(t_last - t);
            let full = h >= half - 1e-9;
            let lo = samples[..k].partition_point(|s| s.t_s < t - h - 1e-9);
            let hi = k + samples[k..].partition_point(|s| s.t_s <= t + h + 1e-9);
            let window = &samples[lo..hi];
            let velocity = slope(window, t);
            let force = gravity.contact_force(samples[k].force_n);
            let moving = full
                && window.len() >= MIN_WINDOW_SAMPLES
                && velocity.norm() > opts.min_speed_mm_per_s;
            let (friction, constraint) = match velocity.try_normalize(1e-12) {
                Some(v_hat) if moving => split_friction(force, v_hat),
                _ => (Vector3::zeros(), force),
            };
            ContactSample {
                t_s: samples[k].t_s,
                position_mm: Vector3::from(samples[k].position_mm),
                force_n: force,
                velocity_mm_per_s: velocity,
                friction_n: friction,
                constraint_n: constraint,
                moving,
            }
        })
        .collect()
}

/// The velocity at time `t` from a least-squares quadratic through the
/// window (zero when it is degenerate). A straight-line fit on a curve
/// walked at a changing speed tilts the direction by about curvature ×
/// acceleration × window²; the quadratic removes that, and at the centre of
/// a symmetric window its slope is no noisier than the line's.
fn slope(window: &[Sample], t: f64) -> Vector3<f64> {
    let mut normal = nalgebra::Matrix3::zeros();
    let mut rhs = nalgebra::Matrix3::<f64>::zeros(); // columns: x, y, z
    for s in window {
        let tau = s.t_s - t;
        let basis = Vector3::new(1.0, tau, tau * tau);
        normal += basis * basis.transpose();
        rhs += basis * Vector3::from(s.position_mm).transpose();
    }
    match normal.try_inverse() {
        Some(inv) => (inv * rhs).row(1).transpose(),
        None => Vector3::zeros(),
    }
}

/// eq. 3.5: f_f = (fᵀ v̂) v̂ and eq. 3.6: f_c = f − f_f.
pub fn split_friction(force: Vector3<f64>, v_hat: Vector3<f64>) -> (Vector3<f64>, Vector3<f64>) {
    let friction = force.dot(&v_hat) * v_hat;
    (friction, force - friction)
}

/// The largest friction coefficient of the demonstrations (eq. 3.7): per
/// demonstration the `quantile` of its per-sample μ(t) (0.5, the median,
/// estimates that workpiece's μ; noise on f and v̂ only ever adds to |f_f|,
/// so high quantiles of single samples overstate it), then the largest over
/// demonstrations, since μ may change from workpiece to workpiece.
/// `None` when no sample is moving under a constraint force.
pub fn friction_coefficient_max(
    samples: &[&[ContactSample]],
    quantile: f64,
    min_constraint_force_n: f64,
) -> Option<f64> {
    samples
        .iter()
        .filter_map(|demo| {
            let mut mus: Vec<f64> = demo
                .iter()
                .filter_map(|s| s.friction_coefficient(min_constraint_force_n))
                .collect();
            if mus.is_empty() {
                return None;
            }
            mus.sort_by(f64::total_cmp);
            let idx = ((mus.len() - 1) as f64 * quantile.clamp(0.0, 1.0)).round() as usize;
            Some(mus[idx])
        })
        .reduce(f64::max)
}

/// Samples in the moving average of |f_c| before its maximum is taken: the
/// maximum of raw samples is the maximum of the sensor noise too.
const F_MAX_AVERAGE_SAMPLES: usize = 5;

/// Largest constraint force magnitude |f_c| (§3.6: f_max), over moving
/// samples (at rest f_c still holds the static friction, eq. 3.6 needs
/// |v| > 0) or over all samples when none moves, after a moving average
/// over a few samples.
pub fn constraint_force_max(samples: &[&[ContactSample]]) -> f64 {
    let any_moving = samples.iter().any(|demo| demo.iter().any(|s| s.moving));
    samples
        .iter()
        .map(|demo| {
            let magnitudes: Vec<f64> = demo
                .iter()
                .filter(|s| s.moving || !any_moving)
                .map(|s| s.constraint_n.norm())
                .collect();
            let w = F_MAX_AVERAGE_SAMPLES.min(magnitudes.len()).max(1);
            magnitudes
                .windows(w)
                .map(|m| m.iter().sum::<f64>() / w as f64)
                .fold(0.0, f64::max)
        })
        .fold(0.0, f64::max)
}

/// f̂_c,i of one demonstration on a single surface: the direction of the
/// summed constraint forces of the moving samples. Summing the vectors
/// (rather than averaging unit vectors, as eq. 3.8's f̄_c does) weights each
/// sample by its load: the sensor noise is fixed in newtons, so a sample
/// at 9 N knows the direction three times better than one at 3 N. Samples
/// more than 3 median deviations (at least 2°) off the first estimate are
/// left out.
pub fn surface_normal(
    samples: &[ContactSample],
    min_constraint_force_n: f64,
) -> Option<Vector3<f64>> {
    let loaded: Vec<Vector3<f64>> = samples
        .iter()
        .filter(|s| s.moving && s.constraint_n.norm() >= min_constraint_force_n)
        .map(|s| s.constraint_n)
        .collect();
    let first = loaded.iter().sum::<Vector3<f64>>().try_normalize(1e-12)?;
    // Trim the samples far from the first estimate: a state that the labels
    // end late (the sphere rolling over the edge of the surface) turns f̂_c
    // through tens of degrees in a few samples.
    let angle = |f: &Vector3<f64>| (f.dot(&first) / f.norm()).clamp(-1.0, 1.0).acos();
    let mut angles: Vec<f64> = loaded.iter().map(angle).collect();
    angles.sort_by(f64::total_cmp);
    let median = angles[angles.len() / 2];
    let limit = (3.0 * median).max(2f64.to_radians());
    loaded
        .iter()
        .filter(|f| angle(f) <= limit)
        .sum::<Vector3<f64>>()
        .try_normalize(1e-12)
        .or(Some(first))
}
