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

/// Thresholds of the pre-processing.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ForceOptions {
    /// Samples each side of a sample used for its velocity (a central
    /// difference over `2 w` sample intervals: position noise is divided by
    /// the distance travelled, so a wider window is less noisy).
    pub velocity_half_window: usize,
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
            velocity_half_window: 3,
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
    /// Velocity by central difference, mm/s.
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

/// Pre-processes the samples of one demonstration in one contact state.
pub fn preprocess(
    samples: &[Sample],
    gravity: &GravityLoad,
    opts: &ForceOptions,
) -> Vec<ContactSample> {
    let n = samples.len();
    let w = opts.velocity_half_window.max(1);
    (0..n)
        .map(|k| {
            let lo = k.saturating_sub(w);
            let hi = (k + w).min(n - 1);
            let dt = samples[hi].t_s - samples[lo].t_s;
            let velocity = if hi > lo && dt > 0.0 {
                (Vector3::from(samples[hi].position_mm) - Vector3::from(samples[lo].position_mm))
                    / dt
            } else {
                Vector3::zeros()
            };
            let force = gravity.contact_force(samples[k].force_n);
            let moving = velocity.norm() > opts.min_speed_mm_per_s;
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

/// eq. 3.5: f_f = (fᵀ v̂) v̂ and eq. 3.6: f_c = f − f_f.
pub fn split_friction(force: Vector3<f64>, v_hat: Vector3<f64>) -> (Vector3<f64>, Vector3<f64>) {
    let friction = force.dot(&v_hat) * v_hat;
    (friction, force - friction)
}

/// The largest friction coefficient of a set of samples (eq. 3.7), taken as
/// the `quantile` of the per-sample μ (1.0 is the plain maximum, which a
/// single noisy sample at low force can dominate). `None` when no sample is
/// moving under a constraint force.
pub fn friction_coefficient_max(
    samples: &[&[ContactSample]],
    quantile: f64,
    min_constraint_force_n: f64,
) -> Option<f64> {
    let mut mus: Vec<f64> = samples
        .iter()
        .flat_map(|demo| demo.iter())
        .filter_map(|s| s.friction_coefficient(min_constraint_force_n))
        .collect();
    if mus.is_empty() {
        return None;
    }
    mus.sort_by(f64::total_cmp);
    let q = quantile.clamp(0.0, 1.0);
    let idx = ((mus.len() - 1) as f64 * q).round() as usize;
    Some(mus[idx])
}

/// Largest constraint force magnitude |f_c| (§3.6: f_max), over moving
/// samples (at rest f_c still holds the static friction, eq. 3.6 needs
/// |v| > 0); over all samples when none moves.
pub fn constraint_force_max(samples: &[&[ContactSample]]) -> f64 {
    let all = || samples.iter().flat_map(|demo| demo.iter());
    let moving = all()
        .filter(|s| s.moving)
        .map(|s| s.constraint_n.norm())
        .fold(0.0, f64::max);
    if all().any(|s| s.moving) {
        moving
    } else {
        all().map(|s| s.constraint_n.norm()).fold(0.0, f64::max)
    }
}
