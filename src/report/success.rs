//! The success-versus-misalignment curve of `sim.json` (the Monte Carlo
//! result of `phd sim`, a [`SimReport`]): per method (task, replay
//! baseline), the success rate in bins of the misalignment's rotation
//! magnitude, with the number of trials in each bin.

use phd_eval::SimReport;
use phd_sim::plot::chart::{nice_ticks, Chart, Style};

/// One method's trials: (misalignment magnitude, success).
#[derive(Debug, Clone, PartialEq)]
pub struct Trials {
    pub method: String,
    pub trials: Vec<(f64, bool)>,
}

/// One bin of the curve.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Bin {
    pub lo: f64,
    pub hi: f64,
    pub trials: usize,
    pub successes: usize,
}

impl Bin {
    pub fn rate(&self) -> Option<f64> {
        (self.trials > 0).then(|| self.successes as f64 / self.trials as f64)
    }
}

/// Which magnitude of the misalignment the curve is drawn against.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Measure {
    /// The rotation angle, degrees (what compliance must absorb, §3.5).
    Rotation,
    /// |translation|, mm: for worlds misaligned by translation only.
    Translation,
}

impl Measure {
    pub fn axis_label(self) -> &'static str {
        match self {
            Measure::Rotation => "misalignment rotation magnitude (deg)",
            Measure::Translation => "misalignment translation magnitude (mm)",
        }
    }

    /// The bin table's column heading.
    pub fn column(self) -> &'static str {
        match self {
            Measure::Rotation => "rotation (deg)",
            Measure::Translation => "translation (mm)",
        }
    }
}

/// The rotation when any trial was rotated, else the translation.
pub fn measure(report: &SimReport) -> Measure {
    let rotated = report
        .methods
        .iter()
        .flat_map(|m| &m.trials)
        .any(|t| t.rotation_angle_deg > 0.0);
    if rotated {
        Measure::Rotation
    } else {
        Measure::Translation
    }
}

/// Every method's trials against `measure`, the task first.
pub fn trials(report: &SimReport, measure: Measure) -> Vec<Trials> {
    report
        .methods
        .iter()
        .map(|m| Trials {
            method: m.method.name().to_string(),
            trials: m
                .trials
                .iter()
                .map(|t| {
                    let x = match measure {
                        Measure::Rotation => t.rotation_angle_deg,
                        Measure::Translation => t.translation_norm_mm,
                    };
                    (x, t.success)
                })
                .collect(),
        })
        .collect()
}

/// Per method with a summary: trials, successes, rate with its 95 %
/// interval, peak force, time, as table cells.
pub fn summaries(report: &SimReport) -> Vec<[String; 6]> {
    report
        .methods
        .iter()
        .filter_map(|m| {
            let s = m.summary.as_ref()?;
            let [lo, hi] = s.success_ci95;
            Some([
                m.method.name().to_string(),
                format!("{}/{}", s.successes, s.trials),
                format!("{:.1}", 100.0 * s.success_rate()),
                format!("{:.1} – {:.1}", 100.0 * lo, 100.0 * hi),
                format!("{:.2}", s.peak_force_max_n),
                format!("{:.2}", s.time_median_s),
            ])
        })
        .collect()
}

/// Bin edges shared by all methods: round steps from 0 to past the largest
/// rotation, about `target` bins.
pub fn edges(all: &[Trials], target: usize) -> Vec<f64> {
    let max = all
        .iter()
        .flat_map(|t| t.trials.iter().map(|p| p.0))
        .fold(0.0, f64::max);
    if max <= 0.0 {
        return vec![0.0, 1.0];
    }
    let ticks = nice_ticks(0.0, max, target);
    let step = if ticks.len() >= 2 {
        ticks[1] - ticks[0]
    } else {
        max
    };
    let n = (max / step).floor() as usize + 1;
    (0..=n).map(|k| k as f64 * step).collect()
}

/// The bins of one method; a rotation on an edge goes to the upper bin.
pub fn bins(t: &Trials, edges: &[f64]) -> Vec<Bin> {
    let mut out: Vec<Bin> = edges
        .windows(2)
        .map(|w| Bin {
            lo: w[0],
            hi: w[1],
            trials: 0,
            successes: 0,
        })
        .collect();
    for &(r, ok) in &t.trials {
        if let Some(b) = out.iter_mut().find(|b| r >= b.lo && r < b.hi) {
            b.trials += 1;
            b.successes += usize::from(ok);
        }
    }
    out
}

const COLOURS: [&str; 4] = ["#1f5fd0", "#d62728", "#2ca02c", "#9467bd"];

/// The chart: success rate (%) against the bin centres.
pub fn chart(all: &[Trials], edges: &[f64], measure: Measure) -> Chart {
    let mut c = Chart::new(
        "success-vs-misalignment",
        "success rate against misalignment (sim.json)",
        measure.axis_label(),
        "success rate (%)",
    );
    c.height_px = 360.0;
    c.y_include = vec![0.0, 100.0];
    if let (Some(lo), Some(hi)) = (edges.first(), edges.last()) {
        c.x_include = vec![*lo, *hi];
    }
    for (k, t) in all.iter().enumerate() {
        let colour = COLOURS[k % COLOURS.len()];
        let total: usize = t.trials.len();
        let ok = t.trials.iter().filter(|p| p.1).count();
        // Methods side by side inside each bin, so equal rates stay apart.
        let dodge = 0.1 * (k as f64 - (all.len() as f64 - 1.0) / 2.0);
        let points: Vec<([f64; 2], String)> = bins(t, edges)
            .iter()
            .filter_map(|b| {
                let rate = b.rate()?;
                Some((
                    [(b.lo + b.hi) / 2.0 + dodge * (b.hi - b.lo), 100.0 * rate],
                    format!("{}/{}", b.successes, b.trials),
                ))
            })
            .collect();
        c.line(
            points.iter().map(|p| p.0).collect(),
            Style::new(colour).width(1.5).class("success-curve"),
        );
        // The legend on the markers: a single bin draws no line.
        c.markers(
            points,
            Style::new(colour)
                .class("success-bin")
                .label_below(k % 2 == 1)
                .legend(format!("{}: {ok}/{total} succeeded", t.method)),
        );
    }
    c
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bins_put_an_edge_in_the_upper_bin() {
        let t = Trials {
            method: "task".into(),
            trials: vec![(0.5, true), (1.5, true), (2.5, false), (2.0, true)],
        };
        let e = edges(std::slice::from_ref(&t), 5);
        assert_eq!(e, vec![0.0, 0.5, 1.0, 1.5, 2.0, 2.5, 3.0]);
        let b = bins(&t, &e);
        // 0.5 → [0.5, 1), 1.5 → [1.5, 2), 2.0 and 2.5 in their own bins.
        let counts: Vec<usize> = b.iter().map(|b| b.trials).collect();
        assert_eq!(counts, [0, 1, 0, 1, 1, 1]);
        assert_eq!(b[5].rate(), Some(0.0));
        assert_eq!(b[4].rate(), Some(1.0));
    }
}
