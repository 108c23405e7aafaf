//! Piecewise-linear approximation of a demonstrated trajectory (thesis
//! App. II): a least-squares line through the segment's first point, grown
//! one sample at a time while a hypothesis test says the deviation is sensor
//! noise, restarted exactly at every gripper event. Also the
//! re-parameterisation of a trajectory by distance travelled `s` (§2.2.1,
//! assumption 2).
//!
//! The fit is what turns tens of thousands of noisy samples into a polyline
//! whose length means something: the length of the raw samples is dominated
//! by the noise (each sample adds a few millimetres of zig-zag).

/// Distribution of the position sensor noise, per coordinate.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum NoiseModel {
    /// Zero-mean Gaussian with standard deviation `sigma_mm` (eq. AII.13).
    Gaussian { sigma_mm: f64 },
    /// Zero-mean uniform on `[-half_width_mm, +half_width_mm]` (eq. AII.14),
    /// the thesis's "±2 mm" sensor.
    Uniform { half_width_mm: f64 },
}

impl NoiseModel {
    /// The distance a sample strays from the true position: the uniform
    /// half-width, or 2σ.
    pub fn bound_mm(&self) -> f64 {
        match *self {
            NoiseModel::Gaussian { sigma_mm } => 2.0 * sigma_mm,
            NoiseModel::Uniform { half_width_mm } => half_width_mm,
        }
    }
}

/// Largest accepted squared error (mm²) of a straight-line fit of
/// `n_points` samples with `dependent_coordinates` coordinates fitted
/// against the independent one (1 in the plane, 2 in space), at 95 %.
pub fn acceptance_threshold_mm2(
    noise: NoiseModel,
    n_points: usize,
    dependent_coordinates: usize,
) -> f64 {
    // eq. AII.17: in 3D the error sums 2N noise terms, so N becomes 2N.
    let m = (n_points * dependent_coordinates) as f64;
    match noise {
        // eq. AII.15: e_threshold = σ²[N + 2√(2N)]
        NoiseModel::Gaussian { sigma_mm } => sigma_mm * sigma_mm * (m + 2.0 * (2.0 * m).sqrt()),
        // eq. AII.16: e_threshold = a²/3 [N + 2√(4N/5)]
        NoiseModel::Uniform { half_width_mm } => {
            half_width_mm * half_width_mm / 3.0 * (m + 2.0 * (4.0 * m / 5.0).sqrt())
        }
    }
}

impl NoiseModel {
    /// Standard deviation of the noise per coordinate, mm.
    pub fn sigma_mm(self) -> f64 {
        match self {
            NoiseModel::Gaussian { sigma_mm } => sigma_mm,
            // σ² = a²/3 for the uniform distribution (before eq. AII.16).
            NoiseModel::Uniform { half_width_mm } => half_width_mm / 3f64.sqrt(),
        }
    }
}

/// Running sums of one segment, relative to its first point `x_beg`, so that
/// adding a sample costs O(D²) (the "stored summations" of App. II step 4).
#[derive(Clone, Copy)]
struct SegmentSums<const D: usize> {
    beg: [f64; D],
    /// `s[j][k] = Σ (x_j − beg_j)(x_k − beg_k)`
    s: [[f64; D]; D],
    n: usize,
    /// Largest squared distance of a point from `beg`.
    reach2: f64,
}

/// Largest eigenvalue and its unit eigenvector of a symmetric D×D matrix
/// (closed form for 2×2, power iteration otherwise).
fn principal<const D: usize>(s: &[[f64; D]; D]) -> (f64, [f64; D]) {
    let mut u = [0.0; D];
    if D == 2 {
        let (a, b, c) = (s[0][0], s[0][1], s[1][1]);
        let l = (a + c) / 2.0 + (((a - c) / 2.0).powi(2) + b * b).sqrt();
        let v = if b.abs() > 1e-300 {
            [l - c, b]
        } else if a >= c {
            [1.0, 0.0]
        } else {
            [0.0, 1.0]
        };
        let n = v[0].hypot(v[1]);
        u[0] = v[0] / n;
        u[1] = v[1] / n;
        return (l, u);
    }
    // Start from the axis of largest variation; the matrix is positive
    // semi-definite, so iterating converges on the largest eigenvalue.
    let k0 = (0..D)
        .max_by(|&a, &b| s[a][a].total_cmp(&s[b][b]))
        .unwrap_or(0);
    u[k0] = 1.0;
    let mut lambda = s[k0][k0];
    for _ in 0..60 {
        let mut w = [0.0; D];
        for j in 0..D {
            w[j] = (0..D).map(|k| s[j][k] * u[k]).sum();
        }
        let n = w.iter().map(|x| x * x).sum::<f64>().sqrt();
        if n <= 1e-300 {
            break;
        }
        let next: [f64; D] = std::array::from_fn(|j| w[j] / n);
        let moved: f64 = (0..D).map(|j| (next[j] - u[j]).abs()).sum();
        u = next;
        lambda = n;
        if moved < 1e-13 {
            break;
        }
    }
    (lambda, u)
}

impl<const D: usize> SegmentSums<D> {
    fn new(beg: [f64; D]) -> Self {
        SegmentSums {
            beg,
            s: [[0.0; D]; D],
            n: 0,
            reach2: 0.0,
        }
    }

    fn add(&mut self, p: &[f64; D]) {
        let d: [f64; D] = std::array::from_fn(|k| p[k] - self.beg[k]);
        for j in 0..D {
            for k in 0..D {
                self.s[j][k] += d[j] * d[k];
            }
        }
        self.n += 1;
        self.reach2 = self.reach2.max(d.iter().map(|x| x * x).sum());
    }

    /// Squared error of the best line through `x_beg`, measured across the
    /// line: the trace of the scatter minus its largest eigenvalue. This is
    /// eq. AII.4–AII.5 with the residual taken perpendicular to the line
    /// rather than along the dependent coordinates, so that noise in the
    /// independent coordinate of a sloped line does not count as deviation.
    fn error_mm2(&self) -> f64 {
        let trace: f64 = (0..D).map(|k| self.s[k][k]).sum();
        (trace - principal(&self.s).0).max(0.0)
    }

    /// The foot on the fitted line of the last accepted point `p`: the end
    /// of the segment (App. II step 5).
    fn end_point(&self, p: &[f64; D]) -> [f64; D] {
        let (_, u) = principal(&self.s);
        let t: f64 = (0..D).map(|k| (p[k] - self.beg[k]) * u[k]).sum();
        std::array::from_fn(|k| self.beg[k] + t * u[k])
    }
}

/// App. II: the vertices of the piecewise-linear approximation of `points`
/// (samples in time order). `gripper_events` are sample indices where the
/// gripper opened or closed; a segment ends exactly at each of them (step 3,
/// the thesis's `fixed_edge_exact`).
pub fn piecewise_linear_fit<const D: usize>(
    points: &[[f64; D]],
    gripper_events: &[usize],
    noise: NoiseModel,
) -> Vec<[f64; D]> {
    let Some(first) = points.first() else {
        return Vec::new();
    };
    let dependent = D.saturating_sub(1).max(1);
    let sigma = noise.sigma_mm();
    // The first x_beg is a sample and carries its noise, which the line
    // forced through it would add to every residual: average the samples
    // that lie within the noise of the first one instead.
    let near: Vec<&[f64; D]> = points
        .iter()
        .take(50)
        .take_while(|p| {
            (0..D).map(|k| (p[k] - first[k]).powi(2)).sum::<f64>() <= 9.0 * sigma * sigma
        })
        .collect();
    let beg0: [f64; D] =
        std::array::from_fn(|k| near.iter().map(|p| p[k]).sum::<f64>() / near.len().max(1) as f64);
    // Vertices with the sample index they end at and whether a gripper
    // event fixes them.
    let mut vertices: Vec<([f64; D], usize, bool)> = vec![(beg0, 0, true)];
    let mut seg = SegmentSums::new(beg0);
    let mut accepted = seg;
    let mut events = gripper_events.iter().copied().peekable();
    let mut i = 1;
    while i < points.len() {
        while events.peek().is_some_and(|&e| e < i) {
            events.next();
        }
        let p = &points[i];
        if events.peek() == Some(&i) {
            // Step 3: a gripper event is a necessary point of the task.
            vertices.push((*p, i, true));
            seg = SegmentSums::new(*p);
            accepted = seg;
            i += 1;
            continue;
        }
        seg.add(p);
        // Step 2: a line through x_beg and fewer than three points is
        // accepted without test; so is one that has not yet left the noise
        // round x_beg (its direction is still undetermined, and ending it
        // would leave a short segment pointing anywhere).
        let ok = seg.n < 3
            || seg.reach2 <= 16.0 * sigma * sigma
            || seg.error_mm2() <= acceptance_threshold_mm2(noise, seg.n, dependent);
        if ok {
            accepted = seg;
            i += 1;
        } else {
            // Step 5: the previous point ends the segment, on the fitted line.
            let end = accepted.end_point(&points[i - 1]);
            vertices.push((end, i - 1, false));
            seg = SegmentSums::new(end);
            accepted = seg;
            // Point i is re-tested as the first point of the new segment.
        }
    }
    if accepted.n > 0 {
        vertices.push((
            accepted.end_point(&points[points.len() - 1]),
            points.len() - 1,
            true,
        ));
    }
    let mut out = merge_segments(points, &vertices, noise, dependent);
    out.dedup();
    out
}

/// Second pass: a hypothesis test evaluated at every N rejects a long
/// straight run somewhere by chance (a random walk crosses any 2σ band
/// eventually), leaving spurious vertices. Consecutive segments are joined
/// while one line through the kept vertex passes the same test on all
/// their samples; gripper vertices always stay.
fn merge_segments<const D: usize>(
    points: &[[f64; D]],
    vertices: &[([f64; D], usize, bool)],
    noise: NoiseModel,
    dependent: usize,
) -> Vec<[f64; D]> {
    // Prefix sums of x and x xᵀ for O(1) scatter about any point.
    let mut sx = vec![[0.0; D]; points.len() + 1];
    let mut sxx = vec![[[0.0; D]; D]; points.len() + 1];
    for (k, p) in points.iter().enumerate() {
        for a in 0..D {
            sx[k + 1][a] = sx[k][a] + p[a];
            for b in 0..D {
                sxx[k + 1][a][b] = sxx[k][a][b] + p[a] * p[b];
            }
        }
    }
    // The App. II fit of samples (lo, hi] by a line through `a`: its error
    // and the foot of sample `hi` on it.
    let fit = |a: &[f64; D], lo: usize, hi: usize| {
        let n = (hi - lo) as f64;
        let mut sc = [[0.0; D]; D];
        for j in 0..D {
            let xj = sx[hi + 1][j] - sx[lo + 1][j];
            for k in 0..D {
                let xk = sx[hi + 1][k] - sx[lo + 1][k];
                let xx = sxx[hi + 1][j][k] - sxx[lo + 1][j][k];
                // Σ (x − a)_j (x − a)_k
                sc[j][k] = xx - a[j] * xk - a[k] * xj + n * a[j] * a[k];
            }
        }
        let (lambda, u) = principal(&sc);
        let trace: f64 = (0..D).map(|k| sc[k][k]).sum();
        let t: f64 = (0..D).map(|k| (points[hi][k] - a[k]) * u[k]).sum();
        let foot: [f64; D] = std::array::from_fn(|k| a[k] + t * u[k]);
        ((trace - lambda).max(0.0), hi - lo, foot)
    };
    let mut out = vec![vertices[0].0];
    let mut kept = (vertices[0].0, vertices[0].1);
    let mut k = 1;
    while k < vertices.len() {
        let mut end = k;
        let mut end_point = vertices[k].0;
        while end + 1 < vertices.len() && !vertices[end].2 {
            let (e, n, foot) = fit(&kept.0, kept.1, vertices[end + 1].1);
            if e > acceptance_threshold_mm2(noise, n, dependent) {
                break;
            }
            end += 1;
            end_point = if vertices[end].2 {
                vertices[end].0
            } else {
                foot
            };
        }
        out.push(end_point);
        kept = (end_point, vertices[end].1);
        k = end + 1;
    }
    out
}

/// Cumulative distance travelled at each vertex: the parameter `s` of
/// §2.2.1 assumption 2.
pub fn arc_lengths<const D: usize>(points: &[[f64; D]]) -> Vec<f64> {
    let mut s = Vec::with_capacity(points.len());
    let mut acc = 0.0;
    for (k, p) in points.iter().enumerate() {
        if k > 0 {
            let q = &points[k - 1];
            acc += (0..D).map(|j| (p[j] - q[j]).powi(2)).sum::<f64>().sqrt();
        }
        s.push(acc);
    }
    s
}

/// The trajectory re-parameterised by distance: points every `step_mm` of
/// distance travelled along the linear interpolation, plus the last point.
pub fn resample_by_distance<const D: usize>(points: &[[f64; D]], step_mm: f64) -> Vec<[f64; D]> {
    let s = arc_lengths(points);
    let (Some(&total), Some(first)) = (s.last(), points.first()) else {
        return Vec::new();
    };
    if step_mm <= 0.0 || total <= 0.0 {
        return vec![*first];
    }
    let mut out = Vec::new();
    let mut k = 0;
    let mut target = 0.0;
    while target < total {
        while k + 2 < s.len() && s[k + 1] < target {
            k += 1;
        }
        let span = s[k + 1] - s[k];
        let t = if span > 0.0 {
            (target - s[k]) / span
        } else {
            0.0
        };
        out.push(std::array::from_fn(|j| {
            points[k][j] + t * (points[k + 1][j] - points[k][j])
        }));
        target += step_mm;
    }
    if let Some(last) = points.last() {
        out.push(*last);
    }
    out
}
