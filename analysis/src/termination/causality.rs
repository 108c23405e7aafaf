//! Proper causality (thesis §5.3, Appendix V): the termination region of a
//! subtask. It starts where the part is δd_tr short of the segment end and
//! ends where the demonstrator changes action, found as the end of the run
//! in which the human compliance model with a constant reference velocity
//! still explains force and position.
//!
//! Model (eq. AV.1–AV.2): `f = K (x_ref(t) − x)` with
//! `x_ref(t) = v_ref t + x_ref,0`, so `f = c t + d − K x` where `c = K v_ref`
//! and `d = K x_ref,0` (eq. AV.6, AV.7). The printed eq. AV.3 carries the
//! opposite sign on `K x` and `K x_ref,0`; the columns of the design matrix
//! AV.9 (`−x_j` under the stiffness unknowns) agree with AV.1, which is what
//! is fitted here. K is symmetric (six unknowns), as the thesis requires.
//!
//! Over a straight approach at constant speed, x is linear in t, so the
//! column of K along the motion and c are interchangeable: a free symmetric
//! K absorbs a change of the reference speed along the motion (the hand
//! stopping, or ramping up the next push) and the fit never stops holding.
//! [`StiffnessModel::Isotropic`] (K = k I, seven unknowns) keeps the model
//! of AV.1–AV.3 but removes that freedom; the termination analysis uses it,
//! fitted with the noise of the position weighed as well as that of the
//! force ([`super::arm_fit`]): least squares with the position among the
//! knowns shrinks k to a fraction of the arm's and ends the region at the
//! touch. On the corner task (30 sets) the symmetric least-squares region
//! gave states 1–5 type 1 in 30, 30, 27, 9, 14 sets, the weighted one in
//! 30, 30, 30, 0, 29 (the thesis: 1–3 type 1, 4 type 2).
//!
//! Growing the fit from δd_tr before the end, a failure before the segment
//! ends means the demonstrator changed action within δd_tr (a turn, a
//! resumed motion): the region restarts there, as App. II starts a new
//! segment where its fit fails.

use nalgebra::{Matrix3, SMatrix, SVector, Vector3};

use super::arm_fit::{ArmFit, ArmNoise};

/// Columns of the design matrix: c (3), d (3), k_xx, k_xy, k_xz, k_yy,
/// k_yz, k_zz (eq. AV.9; the isotropic model uses k_xx for k and leaves the
/// other five columns zero).
const UNKNOWNS: usize = 12;

/// Which stiffness matrix the human model has.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum StiffnessModel {
    /// Symmetric K, six unknowns: eq. AV.9 as the thesis writes it.
    #[default]
    Symmetric,
    /// K = k I, one unknown.
    Isotropic,
}

impl StiffnessModel {
    /// Number of unknowns of the fit.
    pub fn unknowns(self) -> usize {
        match self {
            StiffnessModel::Symmetric => UNKNOWNS,
            StiffnessModel::Isotropic => 7,
        }
    }
}

/// Rows of the design matrix for one sample: `f = A y`.
fn design_rows(model: StiffnessModel, t_s: f64, x: &Vector3<f64>) -> SMatrix<f64, 3, UNKNOWNS> {
    let mut a = SMatrix::<f64, 3, UNKNOWNS>::zeros();
    for axis in 0..3 {
        a[(axis, axis)] = t_s;
        a[(axis, 3 + axis)] = 1.0;
    }
    if model == StiffnessModel::Isotropic {
        for axis in 0..3 {
            a[(axis, 6)] = -x[axis];
        }
        return a;
    }
    // f_x = … − k_xx x − k_xy y − k_xz z
    a[(0, 6)] = -x.x;
    a[(0, 7)] = -x.y;
    a[(0, 8)] = -x.z;
    // f_y = … − k_xy x − k_yy y − k_yz z
    a[(1, 7)] = -x.x;
    a[(1, 9)] = -x.y;
    a[(1, 10)] = -x.z;
    // f_z = … − k_xz x − k_yz y − k_zz z
    a[(2, 8)] = -x.x;
    a[(2, 10)] = -x.y;
    a[(2, 11)] = -x.z;
    a
}

/// The least-squares fit of the human compliance model over a run of
/// samples, kept as the incremental sums of App. II (`AᵀA`, `Aᵀb`, `bᵀb`),
/// so that growing the run by one sample costs one update.
#[derive(Debug, Clone)]
pub struct HumanComplianceFit {
    normal: SMatrix<f64, UNKNOWNS, UNKNOWNS>,
    rhs: SVector<f64, UNKNOWNS>,
    b_squared: f64,
    samples: usize,
    model: StiffnessModel,
    /// Time and position of the first sample: the fit runs in coordinates
    /// relative to them, which keeps `AᵀA` well conditioned.
    origin: Option<(f64, Vector3<f64>)>,
}

/// The fitted model in world coordinates.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ComplianceModel {
    /// Human arm stiffness K, N/mm (symmetric).
    pub stiffness_n_per_mm: Matrix3<f64>,
    /// `c = K v_ref`, N/s.
    pub c_n_per_s: Vector3<f64>,
    /// `d = K x_ref,0` in world coordinates at `t = 0`, N.
    pub d_n: Vector3<f64>,
    /// Sum of squared force residuals, N².
    pub residual_n2: f64,
    /// Number of samples fitted.
    pub samples: usize,
}

impl ComplianceModel {
    /// v_ref = K⁻¹ c (mm/s), when K is invertible.
    pub fn reference_velocity_mm_per_s(&self) -> Option<Vector3<f64>> {
        self.stiffness_n_per_mm
            .try_inverse()
            .map(|k_inv| k_inv * self.c_n_per_s)
    }

    /// x_ref,0 = K⁻¹ d (mm, world frame, the reference at `t = 0`).
    pub fn reference_start_mm(&self) -> Option<Vector3<f64>> {
        self.stiffness_n_per_mm
            .try_inverse()
            .map(|k_inv| k_inv * self.d_n)
    }
}

impl Default for HumanComplianceFit {
    /// The fit of eq. AV.9 (symmetric K).
    fn default() -> Self {
        HumanComplianceFit::new(StiffnessModel::Symmetric)
    }
}

impl HumanComplianceFit {
    pub fn new(model: StiffnessModel) -> HumanComplianceFit {
        HumanComplianceFit {
            normal: SMatrix::zeros(),
            rhs: SVector::zeros(),
            b_squared: 0.0,
            samples: 0,
            model,
            origin: None,
        }
    }

    /// Adds one sample: time (s), position (mm), force with gravity removed (N).
    pub fn push(&mut self, t_s: f64, position_mm: Vector3<f64>, force_n: Vector3<f64>) {
        let (t0, x0) = *self.origin.get_or_insert((t_s, position_mm));
        let a = design_rows(self.model, t_s - t0, &(position_mm - x0));
        self.normal += a.transpose() * a;
        self.rhs += a.transpose() * force_n;
        self.b_squared += force_n.norm_squared();
        self.samples += 1;
    }

    pub fn samples(&self) -> usize {
        self.samples
    }

    /// The least-squares solution `y = (AᵀA)⁺ Aᵀb` (pseudo-inverse: in free
    /// motion x is linear in t and the columns of AV.9 are dependent; the
    /// thesis notes only the error, not the compliance, is needed then).
    fn solve(&self) -> Option<SVector<f64, UNKNOWNS>> {
        let svd = self.normal.svd(true, true);
        let largest = svd.singular_values.max();
        if largest <= 0.0 {
            return Some(SVector::zeros());
        }
        svd.solve(&self.rhs, largest * 1e-12).ok()
    }

    /// Sum of squared residuals of the best fit, N² (`bᵀb − yᵀAᵀb`).
    pub fn residual_n2(&self) -> f64 {
        match self.solve() {
            Some(y) => (self.b_squared - y.dot(&self.rhs)).max(0.0),
            None => f64::INFINITY,
        }
    }

    /// The fitted model, in world coordinates and absolute time.
    pub fn model(&self) -> Option<ComplianceModel> {
        let y = self.solve()?;
        let (t0, x0) = self.origin?;
        let k = match self.model {
            StiffnessModel::Symmetric => {
                Matrix3::new(y[6], y[7], y[8], y[7], y[9], y[10], y[8], y[10], y[11])
            }
            StiffnessModel::Isotropic => Matrix3::identity() * y[6],
        };
        let c = Vector3::new(y[0], y[1], y[2]);
        // f = c (t − t0) + d' − K (x − x0) = c t + (d' − c t0 + K x0) − K x.
        let d = Vector3::new(y[3], y[4], y[5]) - c * t0 + k * x0;
        Some(ComplianceModel {
            stiffness_n_per_mm: k,
            c_n_per_s: c,
            d_n: d,
            residual_n2: (self.b_squared - y.dot(&self.rhs)).max(0.0),
            samples: self.samples,
        })
    }
}

/// The acceptance threshold of the fit, as App. II (eq. AII.15) sets it for
/// the straight-line fit: `σ² [N + 2√(2N)]`, with N the degrees of freedom
/// of the residual (3 equations per sample less the unknowns) and σ² the
/// variance of one force equation.
pub fn residual_threshold_n2(samples: usize, unknowns: usize, sigma_n: f64) -> f64 {
    let dof = (3 * samples).saturating_sub(unknowns) as f64;
    sigma_n * sigma_n * (dof + 2.0 * (2.0 * dof).sqrt())
}

/// Where the termination region of one demonstration lies, as sample
/// indices into the demonstration (`start..end`).
#[derive(Debug, Clone, PartialEq)]
pub struct TerminationRegion {
    pub start: usize,
    pub end: usize,
    /// The model fitted over the region.
    pub model: Option<ComplianceModel>,
    /// The region stopped because the model stopped holding (rather than
    /// at the end of the data or of the search).
    pub model_broke: bool,
}

/// How the region is searched.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RegionOptions {
    /// δd_tr: the region starts where the part is this far (straight line)
    /// from its position at the segment end, mm.
    pub lead_in_mm: f64,
    /// Noise (σ) of the force sensor, N.
    pub force_noise_n: f64,
    /// Noise (σ) of the position measurement, mm. It enters a force
    /// equation through the fitted stiffness: σ² = σ_f² + ‖K‖_F² σ_x² / 3.
    /// (In free motion the fit finds K ≈ 0 and only the force noise is
    /// left, so a fixed guess of K would hide the first touch.)
    pub position_noise_mm: f64,
    /// The region never extends more than this past the segment end, s.
    pub max_after_end_s: f64,
    /// The region reaches at least this long past the segment end, s: the
    /// shortest response time of the demonstrator (§5.2: "the demonstrator
    /// cannot respond to a termination condition instantaneously").
    pub min_after_end_s: f64,
    pub stiffness: StiffnessModel,
    /// The range of human arm stiffness the isotropic fit considers, N/mm.
    pub arm_stiffness_n_per_mm: [f64; 2],
}

impl RegionOptions {
    fn arm_noise(&self) -> ArmNoise {
        ArmNoise {
            force_n: self.force_noise_n,
            position_mm: self.position_noise_mm,
            stiffness_n_per_mm: self.arm_stiffness_n_per_mm,
        }
    }
}

/// The termination region of the subtask `range` of one demonstration
/// (§5.3): from δd_tr before the segment end to the last sample at which
/// the AV.9 fit, grown one sample at a time from the region's start, still
/// holds. The region always reaches the first sample of the next subtask
/// (`range.end`): the segmentation puts the new contact there, and the
/// human cannot respond to a completion before it happens.
pub fn termination_region(
    positions_mm: &[Vector3<f64>],
    forces_n: &[Vector3<f64>],
    times_s: &[f64],
    range: std::ops::Range<usize>,
    opts: &RegionOptions,
) -> TerminationRegion {
    let n = positions_mm.len().min(forces_n.len()).min(times_s.len());
    let last = range.end.min(n).saturating_sub(1).max(range.start);
    let lead_in = lead_in_start(positions_mm, range.start, last, opts.lead_in_mm);
    let mut start = lead_in;
    // At least through the first sample of the next subtask, and 4 samples
    // (12 unknowns, 3 equations each) so the fit is determined.
    let t_last = times_s.get(last).copied().unwrap_or(0.0);
    let reaction_end = last
        + 1
        + times_s[(last + 1).min(n)..n]
            .partition_point(|&t| t <= t_last + opts.min_after_end_s + 1e-9);
    let min_end_from = |start: usize| (last + 2).max(reaction_end).max(start + 4).min(n);
    let mut min_end = min_end_from(start);
    let limit_t = t_last + opts.max_after_end_s;
    let mut fit = RegionFit::new(opts);
    let mut end = start;
    let mut model_broke = false;
    for k in lead_in..n {
        if k >= min_end && times_s[k] > limit_t {
            break;
        }
        let mut grown = fit.clone();
        grown.push(times_s[k], positions_mm[k], forces_n[k]);
        if k <= last && !grown.holds(opts) {
            // The demonstrator changed action within δd_tr of the end (a
            // pause, a turn): the constant action that meets the contact
            // starts here, as App. II starts a new segment where the fit
            // fails.
            start = k;
            min_end = min_end_from(start);
            grown = RegionFit::new(opts);
            grown.push(times_s[k], positions_mm[k], forces_n[k]);
        } else if k >= min_end && !grown.holds(opts) {
            model_broke = true;
            break;
        }
        fit = grown;
        end = k + 1;
    }
    TerminationRegion {
        start,
        end,
        model: fit.model(opts),
        model_broke,
    }
}

/// The fit a region grows: AV.9 by least squares (symmetric K), or the
/// noise-weighted fit of one stiffness ([`ArmFit`]).
#[derive(Debug, Clone)]
enum RegionFit {
    Av9(Box<HumanComplianceFit>),
    Weighted(ArmFit),
}

impl RegionFit {
    fn new(opts: &RegionOptions) -> RegionFit {
        match opts.stiffness {
            StiffnessModel::Symmetric => {
                RegionFit::Av9(Box::new(HumanComplianceFit::new(opts.stiffness)))
            }
            StiffnessModel::Isotropic => RegionFit::Weighted(ArmFit::new()),
        }
    }

    fn push(&mut self, t_s: f64, x: Vector3<f64>, f: Vector3<f64>) {
        match self {
            RegionFit::Av9(fit) => fit.push(t_s, x, f),
            RegionFit::Weighted(fit) => fit.push(t_s, x, f),
        }
    }

    fn holds(&self, opts: &RegionOptions) -> bool {
        match self {
            RegionFit::Av9(fit) => fit.model().is_some_and(|m| {
                let sigma = (opts.force_noise_n.powi(2)
                    + m.stiffness_n_per_mm.norm_squared() / 3.0 * opts.position_noise_mm.powi(2))
                .sqrt();
                m.residual_n2 <= residual_threshold_n2(fit.samples(), UNKNOWNS, sigma)
            }),
            RegionFit::Weighted(fit) => fit.holds(&opts.arm_noise()),
        }
    }

    fn model(&self, opts: &RegionOptions) -> Option<ComplianceModel> {
        match self {
            RegionFit::Av9(fit) => fit.model(),
            RegionFit::Weighted(fit) => fit.model(&opts.arm_noise()),
        }
    }
}

/// The first sample of the region: walking back from the segment's last
/// sample, the last one still closer than `lead_in_mm` to it.
fn lead_in_start(positions: &[Vector3<f64>], first: usize, last: usize, lead_in_mm: f64) -> usize {
    let Some(end) = positions.get(last) else {
        return first;
    };
    (first..=last)
        .rev()
        .find(|&k| (positions[k] - end).norm() >= lead_in_mm)
        .map_or(first, |k| k + 1)
}
