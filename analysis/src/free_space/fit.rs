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

/// Running sums of one segment, relative to its first point `x_beg`, so that
/// adding a sample costs O(D²) (the "stored summations" of App. II step 4).
#[derive(Clone, Copy)]
struct SegmentSums<const D: usize> {
    beg: [f64; D],
    /// `s[j][k] = Σ (x_j − beg_j)(x_k − beg_k)`
    s: [[f64; D]; D],
    n: usize,
}

impl<const D: usize> SegmentSums<D> {
    fn new(beg: [f64; D]) -> Self {
        SegmentSums {
            beg,
            s: [[0.0; D]; D],
            n: 0,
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
    }

    /// The coordinate with the largest variation: the independent parameter.
    fn independent(&self) -> usize {
        (0..D)
            .max_by(|&a, &b| self.s[a][a].total_cmp(&self.s[b][b]))
            .unwrap_or(0)
    }

    /// eq. AII.4 summed over the dependent coordinates (AII.5).
    fn error_mm2(&self) -> f64 {
        let c = self.independent();
        if self.s[c][c] <= 0.0 {
            return 0.0;
        }
        (0..D)
            .filter(|&j| j != c)
            .map(|j| (self.s[j][j] - self.s[c][j] * self.s[c][j] / self.s[c][c]).max(0.0))
            .sum()
    }

    /// The point of the fitted line at the independent coordinate of `p`
    /// (eq. AII.3 slopes): the end of the segment.
    fn end_point(&self, p: &[f64; D]) -> [f64; D] {
        let c = self.independent();
        if self.s[c][c] <= 0.0 {
            return self.beg;
        }
        let dc = p[c] - self.beg[c];
        std::array::from_fn(|j| {
            if j == c {
                p[c]
            } else {
                self.beg[j] + dc * self.s[c][j] / self.s[c][c]
            }
        })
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
    let mut vertices = vec![*first];
    let mut seg = SegmentSums::new(*first);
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
            vertices.push(*p);
            seg = SegmentSums::new(*p);
            accepted = seg;
            i += 1;
            continue;
        }
        seg.add(p);
        // Step 2: a line through x_beg and fewer than three points is
        // accepted without test.
        let ok = seg.n < 3 || seg.error_mm2() <= acceptance_threshold_mm2(noise, seg.n, dependent);
        if ok {
            accepted = seg;
            i += 1;
        } else {
            // Step 5: the previous point ends the segment, on the fitted line.
            let end = accepted.end_point(&points[i - 1]);
            vertices.push(end);
            seg = SegmentSums::new(end);
            accepted = seg;
            // Point i is re-tested as the first point of the new segment.
        }
    }
    if accepted.n > 0 {
        if let Some(last) = points.last() {
            vertices.push(accepted.end_point(last));
        }
    }
    vertices.dedup();
    vertices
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
