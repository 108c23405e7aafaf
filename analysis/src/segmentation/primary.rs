//! The preliminary segmentation of one contact run (thesis §4.2.1, Fig. 4.2):
//! from the start t_b of a subtask, the run grows while the direction of
//! motion v̂ stays constant (the positions fit a straight line, App. II) or
//! the constraint-force direction f̂_c stays constant while moving (mean
//! angle β, eq. 3.8) and every stop is a sticking condition (eq. 4.1–4.3);
//! where neither holds, a new subtask begins.

use nalgebra::{Matrix3, SymmetricEigen, Vector3};

use crate::contact::forces::ContactSample;

/// Thresholds of the loop (thesis §4.4 values by default, see
/// `SegmentationOptions`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LoopThresholds {
    /// Mean β below which f̂_c is constant, rad (§4.4: 5°).
    pub mean_angle_rad: f64,
    /// Position noise σ_n, mm (§4.4: 1.0 mm).
    pub position_noise_sigma_mm: f64,
    /// Largest friction coefficient of the demonstrations (eq. 4.3).
    pub mu_max: f64,
    /// Force below which a sample says nothing about f̂_c, N.
    pub min_constraint_force_n: f64,
    /// Samples past a failure the loop looks for the run to hold again:
    /// the line test compares a sum with a threshold that also grows, so a
    /// single noisy sample can fail it and the run still be the longest.
    pub lookahead_samples: usize,
}

/// Incremental least-squares line through positions (App. II keeps
/// running sums so that each new sample costs O(1)).
#[derive(Debug, Clone, Copy)]
pub struct LineAccumulator {
    count: usize,
    sum: Vector3<f64>,
    outer: Matrix3<f64>,
}

impl LineAccumulator {
    pub fn new() -> Self {
        LineAccumulator {
            count: 0,
            sum: Vector3::zeros(),
            outer: Matrix3::zeros(),
        }
    }

    pub fn push(&mut self, p: &Vector3<f64>) {
        self.count += 1;
        self.sum += p;
        self.outer += p * p.transpose();
    }

    /// Sum of squared perpendicular distances to the best line, mm², and
    /// its direction.
    pub fn fit(&self) -> (f64, Vector3<f64>) {
        let n = self.count.max(1) as f64;
        let c = self.sum / n;
        let scatter = self.outer - n * c * c.transpose();
        let eig = SymmetricEigen::new(scatter);
        let (imax, _) = eig.eigenvalues.argmax();
        let error = (eig.eigenvalues.sum() - eig.eigenvalues[imax]).max(0.0);
        (error, eig.eigenvectors.column(imax).into_owned())
    }

    /// The straight-line test: error ≤ σ²[n + 2√(2n)] with n = 2K residual
    /// components (App. II, Gaussian noise, 3D).
    pub fn straight(&self, sigma_mm: f64) -> bool {
        if self.count < 3 {
            return true;
        }
        let n = 2.0 * self.count as f64;
        self.fit().0 <= sigma_mm * sigma_mm * (n + 2.0 * (2.0 * n).sqrt())
    }
}

impl Default for LineAccumulator {
    fn default() -> Self {
        Self::new()
    }
}

/// The force half of the Fig. 4.2 condition, grown one sample at a time.
#[derive(Debug, Clone, Default)]
pub struct ForceAccumulator {
    /// f̂_c of the loaded moving samples.
    units: Vec<Vector3<f64>>,
    sum: Vector3<f64>,
    /// Total force of the loaded samples at rest, or turning.
    at_rest: Vec<Vector3<f64>>,
}

impl ForceAccumulator {
    /// Adds a sample. `steady` says its direction of motion is known: where
    /// the path turns sharply the velocity fit lags the turn, eq. 3.5 leaves
    /// friction in f_c, and the sample is tested like one at rest, against
    /// the friction cone (eq. 4.3), which holds for kinetic friction too.
    pub fn push(&mut self, s: &ContactSample, min_force_n: f64, steady: bool) {
        if s.force_n.norm() < min_force_n {
            return;
        }
        if s.moving && steady {
            if let Some(u) = s.constraint_n.try_normalize(1e-12) {
                self.units.push(u);
                self.sum += u;
            }
        } else {
            self.at_rest.push(s.force_n);
        }
    }

    /// f̂_c,prev: the mean direction of the moving samples so far.
    pub fn direction(&self) -> Option<Vector3<f64>> {
        self.sum.try_normalize(1e-12)
    }

    /// eq. 3.8: mean of β_k = arccos(f̂_c,k · f̄_c).
    pub fn mean_beta_rad(&self) -> Option<f64> {
        let mean = self.direction()?;
        let total: f64 = self
            .units
            .iter()
            .map(|u| u.dot(&mean).clamp(-1.0, 1.0).acos())
            .sum();
        Some(total / self.units.len() as f64)
    }

    /// f̂_c constant while moving and every stop sticking. Before the part
    /// has moved there is no f̂_c,prev to test a stop against, and the
    /// condition holds.
    pub fn holds(&self, mean_angle_rad: f64, mu_max: f64) -> bool {
        let Some(prev) = self.direction() else {
            return true;
        };
        self.mean_beta_rad().is_some_and(|b| b < mean_angle_rad)
            && self.at_rest.iter().all(|f| sticking(f, &prev, mu_max))
    }
}

/// Samples either side over which the direction of motion must hold.
const TURN_SPAN: usize = 4;
/// A turn of v̂ across ±TURN_SPAN samples above this makes f̂_c unreliable.
const TURN_RAD: f64 = 0.25;

/// The direction of motion at sample k agrees with that a few samples
/// before and after (a steady motion, not a sharp turn).
pub fn steady(samples: &[ContactSample], k: usize) -> bool {
    let (Some(a), Some(b)) = (
        k.checked_sub(TURN_SPAN).and_then(|i| samples.get(i)),
        samples.get(k + TURN_SPAN),
    ) else {
        return true;
    };
    match (a.direction(), b.direction()) {
        (Some(u), Some(v)) => u.dot(&v).clamp(-1.0, 1.0).acos() <= TURN_RAD,
        _ => true,
    }
}

/// eq. 4.1–4.3: at rest, the force is inside the friction cone about the
/// previous constraint direction.
pub fn sticking(force: &Vector3<f64>, prev: &Vector3<f64>, mu_max: f64) -> bool {
    // eq. 4.1: f_c,stick = (fᵀ f̂_c,prev) f̂_c,prev
    let along = force.dot(prev);
    if along <= 0.0 {
        // Pulling away from the surface: no constraint holds the part there.
        return false;
    }
    // eq. 4.2: f_f,stick = f − f_c,stick
    let friction = force - along * prev;
    // eq. 4.3
    friction.norm() / along <= mu_max
}

/// Exclusive end of the longest run from `start` (within `start..end`) in
/// which the Fig. 4.2 condition holds.
pub fn longest_run(
    samples: &[ContactSample],
    start: usize,
    end: usize,
    th: &LoopThresholds,
) -> usize {
    let mut line = LineAccumulator::new();
    let mut force = ForceAccumulator::default();
    let mut last_hold = start + 1;
    let mut misses = 0;
    for (k, s) in samples.iter().enumerate().take(end).skip(start) {
        line.push(&s.position_mm);
        force.push(s, th.min_constraint_force_n, steady(samples, k));
        let holds =
            line.straight(th.position_noise_sigma_mm) || force.holds(th.mean_angle_rad, th.mu_max);
        if holds {
            last_hold = k + 1;
            misses = 0;
        } else {
            misses += 1;
            if misses > th.lookahead_samples {
                break;
            }
        }
    }
    last_hold
}

/// The cuts of the preliminary segmentation of `start..end`: the loop of
/// Fig. 4.2 repeated until the run is covered.
pub fn preliminary_cuts(
    samples: &[ContactSample],
    start: usize,
    end: usize,
    th: &LoopThresholds,
) -> Vec<usize> {
    let mut cuts = Vec::new();
    let mut tb = start;
    while tb < end {
        let next = longest_run(samples, tb, end, th);
        if next < end {
            cuts.push(next);
        }
        tb = next;
    }
    cuts
}

/// Start of the longest run ending at `end` (searching back no further
/// than `start`) in which f̂_c is constant: step 3 of the secondary
/// segmentation (§4.3) searches a straight segment from its end.
pub fn longest_force_run_back(
    samples: &[ContactSample],
    start: usize,
    end: usize,
    th: &LoopThresholds,
) -> usize {
    let mut force = ForceAccumulator::default();
    let mut first = end;
    let mut misses = 0;
    for k in (start..end).rev() {
        force.push(&samples[k], th.min_constraint_force_n, steady(samples, k));
        if force.holds(th.mean_angle_rad, th.mu_max) {
            first = k;
            misses = 0;
        } else {
            misses += 1;
            if misses > th.lookahead_samples {
                break;
            }
        }
    }
    first
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sticking_holds_inside_the_friction_cone_only() {
        // A force at angle θ from the constraint direction has
        // |f_f,stick| / |f_c,stick| = tan θ (eq. 4.1–4.3): with μ_max = 0.5
        // the cone's half-angle is atan 0.5 = 26.57°.
        let n = Vector3::new(0.0, 0.0, -1.0);
        let at = |deg: f64| {
            let t = deg.to_radians();
            Vector3::new(t.sin(), 0.0, -t.cos()) * 6.0
        };
        assert!(sticking(&at(26.0), &n, 0.5));
        assert!(!sticking(&at(27.5), &n, 0.5));
        // Pulling off the surface is never sticking.
        assert!(!sticking(&(-at(0.0)), &n, 0.5));
    }

    #[test]
    fn the_line_test_accepts_a_line_and_rejects_a_corner() {
        // Points on a line in 3D: no perpendicular error at all; an L of
        // two 20 mm legs: far beyond σ²[n + 2√(2n)] at σ = 1 mm.
        let mut line = LineAccumulator::new();
        let mut corner = LineAccumulator::new();
        for k in 0..40 {
            let s = k as f64;
            line.push(&Vector3::new(1.0 + 0.5 * s, 2.0 - 0.3 * s, 0.2 * s));
            let p = if k < 20 {
                Vector3::new(s, 0.0, 0.0)
            } else {
                Vector3::new(20.0, s - 20.0, 0.0)
            };
            corner.push(&p);
        }
        let (error, direction) = line.fit();
        assert!(error < 1e-6, "{error}");
        let expected = Vector3::new(0.5, -0.3, 0.2).normalize();
        assert!(direction.dot(&expected).abs() > 1.0 - 1e-9);
        assert!(line.straight(1.0));
        assert!(!corner.straight(1.0));
    }

    fn sample(
        k: usize,
        position: Vector3<f64>,
        force: Vector3<f64>,
        moving: bool,
    ) -> ContactSample {
        ContactSample {
            t_s: k as f64 * 0.1,
            position_mm: position,
            force_n: force,
            velocity_mm_per_s: Vector3::zeros(),
            friction_n: Vector3::zeros(),
            constraint_n: force,
            moving,
        }
    }

    #[test]
    fn a_stop_against_a_new_surface_ends_the_run_a_pause_does_not() {
        // Fig. 4.1: sliding on a floor (f̂_c = −z) along a curve (so v̂ is not
        // constant), a pause with the push inside the cone, more sliding;
        // then a stop where the force tilts 45° (outside μ_max = 0.5).
        let th = LoopThresholds {
            mean_angle_rad: 5f64.to_radians(),
            position_noise_sigma_mm: 1.0,
            mu_max: 0.5,
            min_constraint_force_n: 1.0,
            lookahead_samples: 3,
        };
        let down = Vector3::new(0.0, 0.0, -5.0);
        let mut samples = Vec::new();
        let arc = |k: usize| {
            let a = k as f64 * 0.05;
            Vector3::new(60.0 * a.sin(), 60.0 * (1.0 - a.cos()), 0.0)
        };
        for k in 0..30 {
            samples.push(sample(k, arc(k), down, true));
        }
        for k in 30..36 {
            // The pause: 20° off the normal, inside the 26.6° cone.
            let f = Vector3::new(5.0 * 20f64.to_radians().tan(), 0.0, -5.0);
            samples.push(sample(k, arc(30), f, false));
        }
        for k in 36..60 {
            samples.push(sample(k, arc(k - 6), down, true));
        }
        for k in 60..70 {
            samples.push(sample(k, arc(54), Vector3::new(5.0, 0.0, -5.0), false));
        }
        assert_eq!(longest_run(&samples, 0, samples.len(), &th), 60);
    }
}
