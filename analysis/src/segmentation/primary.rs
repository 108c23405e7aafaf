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
    /// Total force of the loaded samples at rest.
    at_rest: Vec<Vector3<f64>>,
}

impl ForceAccumulator {
    pub fn push(&mut self, s: &ContactSample, min_force_n: f64) {
        if s.force_n.norm() < min_force_n {
            return;
        }
        if s.moving {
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
        force.push(s, th.min_constraint_force_n);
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
        force.push(&samples[k], th.min_constraint_force_n);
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
