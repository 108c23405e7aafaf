//! The human arm model of §5.3 (eq. 5.2–5.3, AV.1–AV.3) with one stiffness
//! (K = k I), fitted with the noise where it is: in the force *and* in the
//! position.
//!
//! AV.9 takes the position as known and fits the force by least squares.
//! The teaching gripper's position is not known that well (σ_n = 1 mm,
//! §4.4), and in `f = c t + d − k x` its noise, times k, is as large as the
//! force noise or larger (a 1 N/mm arm: 1 N against a few tenths). Plain
//! least squares then shrinks k towards zero (errors in variables): over
//! the simulated corner task it fitted 0.1–0.4 N/mm to arms of 1 N/mm
//! across a touch, and a residual threshold built on that k ended the
//! termination region one sample after the touch, before the press into the
//! new contact that the region is there to hold. Here each residual is
//! weighted by its variance, `σ_f² + k² σ_x²` per axis, and k minimises the
//! weighted sum (χ²): the maximum-likelihood fit of the same model with
//! both measurements noisy (Deming regression; closed form below). k is
//! kept ≥ 0: K is positive definite (App. V).
//!
//! The acceptance test is App. II's (eq. AII.15) in units of σ: the model
//! holds while `χ² ≤ N + 2√(2N)`, N the degrees of freedom (three
//! equations a sample less the seven unknowns c, d, k).

use nalgebra::{Matrix2, Matrix3, Vector2, Vector3};

use super::causality::ComplianceModel;

/// Unknowns of the model: c (3), d (3), k.
pub const UNKNOWNS: usize = 7;

/// The noise-weighted fit over a growing run of samples, kept as sums so
/// that one more sample costs one update.
#[derive(Debug, Clone, Default)]
pub struct ArmFit {
    n: f64,
    st: f64,
    stt: f64,
    sf: Vector3<f64>,
    stf: Vector3<f64>,
    sx: Vector3<f64>,
    stx: Vector3<f64>,
    /// Σ over samples and axes of f², x², f·x.
    sff: f64,
    sxx: f64,
    sfx: f64,
    /// Time, position and force of the first sample: the sums are relative
    /// to them (d absorbs the constants), which keeps them well conditioned.
    origin: Option<(f64, Vector3<f64>, Vector3<f64>)>,
}

/// What the fit weighs residuals by, and the arms it considers.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ArmNoise {
    /// σ of the force sensor, per axis, N.
    pub force_n: f64,
    /// σ of the position measurement, per axis, mm.
    pub position_mm: f64,
    /// The range of arm stiffness searched, N/mm. Without bounds the fit
    /// can explain a change of action away: k → 0 (the force alone follows
    /// a line in time, the positions are ignored) or k → ∞ (the positions
    /// alone follow a line, the force is ignored).
    pub stiffness_n_per_mm: [f64; 2],
}

/// The best k of a run and what it leaves.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ArmSolution {
    /// Arm stiffness, N/mm.
    pub stiffness_n_per_mm: f64,
    /// Weighted sum of squared residuals (dimensionless).
    pub chi_squared: f64,
    /// Unweighted sum of squared force residuals, N².
    pub residual_n2: f64,
}

impl ArmFit {
    pub fn new() -> ArmFit {
        ArmFit::default()
    }

    /// Adds one sample: time (s), position (mm), force with gravity removed (N).
    pub fn push(&mut self, t_s: f64, position_mm: Vector3<f64>, force_n: Vector3<f64>) {
        let (t0, x0, f0) = *self.origin.get_or_insert((t_s, position_mm, force_n));
        let (t, x, f) = (t_s - t0, position_mm - x0, force_n - f0);
        self.n += 1.0;
        self.st += t;
        self.stt += t * t;
        self.sf += f;
        self.stf += f * t;
        self.sx += x;
        self.stx += x * t;
        self.sff += f.norm_squared();
        self.sxx += x.norm_squared();
        self.sfx += f.dot(&x);
    }

    pub fn samples(&self) -> usize {
        self.n as usize
    }

    /// Degrees of freedom of the residual.
    pub fn dof(&self) -> usize {
        (3 * self.samples()).saturating_sub(UNKNOWNS)
    }

    /// The Gram matrix of the columns (1, t), inverted; `None` before two
    /// distinct times.
    fn gram_inverse(&self) -> Option<Matrix2<f64>> {
        let g = Matrix2::new(self.n, self.st, self.st, self.stt);
        if g.determinant() <= 1e-12 * self.n * self.n.max(self.stt) {
            return None;
        }
        g.try_inverse()
    }

    /// `RSS(k) = a + 2 b k + c k²`: the sum of squared residuals of
    /// `f + k x` against the best line in t, per axis, summed.
    fn quadratic(&self, g_inv: &Matrix2<f64>) -> (f64, f64, f64) {
        let mut a = self.sff;
        let mut b = self.sfx;
        let mut c = self.sxx;
        for axis in 0..3 {
            let gf = Vector2::new(self.sf[axis], self.stf[axis]);
            let gx = Vector2::new(self.sx[axis], self.stx[axis]);
            a -= gf.dot(&(g_inv * gf));
            b -= gf.dot(&(g_inv * gx));
            c -= gx.dot(&(g_inv * gx));
        }
        (a.max(0.0), b, c.max(0.0))
    }

    /// The k in `noise.stiffness_n_per_mm` that minimises
    /// `χ²(k) = RSS(k) / (σ_f² + k² σ_x²)`. `dχ²/dk = 0` is the quadratic
    /// `−b σ_x² k² + (c σ_f² − a σ_x²) k + b σ_f² = 0`; the minimum is at
    /// one of its roots or at an end of the range.
    pub fn solve(&self, noise: &ArmNoise) -> Option<ArmSolution> {
        let (force_noise_n, position_noise_mm) = (noise.force_n, noise.position_mm);
        let [k_lo, k_hi] = noise.stiffness_n_per_mm;
        let g_inv = self.gram_inverse()?;
        let (a, b, c) = self.quadratic(&g_inv);
        let (vf, vx) = (force_noise_n.powi(2), position_noise_mm.powi(2));
        let rss = |k: f64| (a + 2.0 * b * k + c * k * k).max(0.0);
        let chi = |k: f64| rss(k) / (vf + k * k * vx);
        let mut ks = vec![k_lo, k_hi];
        let (qa, qb, qc) = (-b * vx, c * vf - a * vx, b * vf);
        if qa.abs() > 1e-300 {
            let disc = qb * qb - 4.0 * qa * qc;
            if disc >= 0.0 {
                let r = disc.sqrt();
                ks.push((-qb + r) / (2.0 * qa));
                ks.push((-qb - r) / (2.0 * qa));
            }
        } else if qb.abs() > 1e-300 {
            ks.push(-qc / qb);
        }
        let k = ks
            .into_iter()
            .filter(|k| k.is_finite() && (k_lo..=k_hi).contains(k))
            .min_by(|p, q| chi(*p).total_cmp(&chi(*q)))?;
        Some(ArmSolution {
            stiffness_n_per_mm: k,
            chi_squared: chi(k),
            residual_n2: rss(k),
        })
    }

    /// The model holds over the run (App. II's test in units of σ).
    pub fn holds(&self, noise: &ArmNoise) -> bool {
        if self.dof() == 0 {
            return true;
        }
        let dof = self.dof() as f64;
        self.solve(noise)
            .is_some_and(|s| s.chi_squared <= dof + 2.0 * (2.0 * dof).sqrt())
    }

    /// The fitted model in world coordinates and absolute time.
    pub fn model(&self, noise: &ArmNoise) -> Option<ComplianceModel> {
        let s = self.solve(noise)?;
        let g_inv = self.gram_inverse()?;
        let (t0, x0, f0) = self.origin?;
        let k = s.stiffness_n_per_mm;
        // Per axis, f + k x = d' + c t (relative coordinates).
        let mut c = Vector3::zeros();
        let mut d_rel = Vector3::zeros();
        for axis in 0..3 {
            let g = Vector2::new(
                self.sf[axis] + k * self.sx[axis],
                self.stf[axis] + k * self.stx[axis],
            );
            let y = g_inv * g;
            d_rel[axis] = y[0];
            c[axis] = y[1];
        }
        // f − f0 = c (t − t0) + d' − k (x − x0) ⇒ f = c t + (d' + f0 − c t0 + k x0) − k x.
        let d = d_rel + f0 - c * t0 + x0 * k;
        Some(ComplianceModel {
            stiffness_n_per_mm: Matrix3::identity() * k,
            c_n_per_s: c,
            d_n: d,
            residual_n2: s.residual_n2,
            samples: self.samples(),
        })
    }
}
