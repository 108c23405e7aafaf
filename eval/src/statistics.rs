//! What a Monte Carlo run reports over its trials: the success rate with
//! its 95 % Wilson score interval (it stays inside [0, 1] and is honest at
//! 0 or N successes, where the normal approximation collapses to a point),
//! and medians and maxima of peak force and time.

use serde::{Deserialize, Serialize};

use crate::trial::TrialRecord;

/// z of a two-sided 95 % normal interval.
pub const Z_95: f64 = 1.959_963_984_540_054;

/// The Wilson score interval for `successes` out of `trials` at `z`:
/// (p̂ + z²/2n ± z √(p̂(1−p̂)/n + z²/4n²)) / (1 + z²/n). None for no trials.
pub fn wilson_interval(successes: usize, trials: usize, z: f64) -> Option<(f64, f64)> {
    if trials == 0 || successes > trials {
        return None;
    }
    let n = trials as f64;
    let p = successes as f64 / n;
    let z2 = z * z;
    let denominator = 1.0 + z2 / n;
    let centre = (p + z2 / (2.0 * n)) / denominator;
    let half = z / denominator * (p * (1.0 - p) / n + z2 / (4.0 * n * n)).sqrt();
    Some(((centre - half).max(0.0), (centre + half).min(1.0)))
}

/// The median (mean of the two middle values for an even count); None
/// when empty. NaNs sort last.
pub fn median(values: &[f64]) -> Option<f64> {
    if values.is_empty() {
        return None;
    }
    let mut v = values.to_vec();
    v.sort_by(f64::total_cmp);
    let n = v.len();
    Some(if n % 2 == 1 {
        v[n / 2]
    } else {
        (v[n / 2 - 1] + v[n / 2]) / 2.0
    })
}

/// The summary of one method (task or baseline) over its trials.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Summary {
    pub trials: usize,
    pub successes: usize,
    /// 95 % Wilson interval of the success rate, (low, high).
    pub success_ci95: [f64; 2],
    pub peak_force_median_n: f64,
    pub peak_force_max_n: f64,
    pub peak_constraint_force_median_n: f64,
    pub peak_constraint_force_max_n: f64,
    pub time_median_s: f64,
}

impl Summary {
    /// Summarises records; None for no records.
    pub fn of(records: &[TrialRecord]) -> Option<Summary> {
        let successes = records.iter().filter(|r| r.success).count();
        let forces: Vec<f64> = records.iter().map(|r| r.peak_force_n).collect();
        let constraint: Vec<f64> = records.iter().map(|r| r.peak_constraint_force_n).collect();
        let times: Vec<f64> = records.iter().map(|r| r.time_s).collect();
        Some(Summary {
            trials: records.len(),
            successes,
            success_ci95: wilson_interval(successes, records.len(), Z_95)
                .map(|(lo, hi)| [lo, hi])?,
            peak_force_median_n: median(&forces)?,
            peak_force_max_n: forces.iter().copied().fold(f64::NEG_INFINITY, f64::max),
            peak_constraint_force_median_n: median(&constraint)?,
            peak_constraint_force_max_n: constraint
                .iter()
                .copied()
                .fold(f64::NEG_INFINITY, f64::max),
            time_median_s: median(&times)?,
        })
    }

    pub fn success_rate(&self) -> f64 {
        self.successes as f64 / self.trials as f64
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn median_of_odd_and_even_counts() {
        assert_eq!(median(&[3.0, 1.0, 2.0]), Some(2.0));
        assert_eq!(median(&[4.0, 1.0, 3.0, 2.0]), Some(2.5));
        assert_eq!(median(&[]), None);
    }
}
