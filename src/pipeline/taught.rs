//! A recording of the Drake teacher against the teacher's own truth: the
//! analysis's subtask boundaries in the recorded demonstrations (`phd
//! record` → `phd analyze --json`) beside the human model's contact-state
//! changes (its `.truth.json` labels), both on the arm's clock through
//! `teach.json` and each recording's `start_utime` (thesis §4.4's
//! criterion: a boundary within 50 ms of the true change).

use anyhow::{anyhow, bail, Context, Result};
use phd_demo::GroundTruth;
use std::path::Path;

use super::analyze::AnalysisSummary;
use super::teach::{TaughtDemo, TeachLog};

/// One demonstration's boundaries, s from the recording's first sample.
#[derive(Debug, Clone, PartialEq)]
pub struct Boundaries {
    pub name: String,
    /// Where the human's contact state changed.
    pub truth_s: Vec<f64>,
    /// Where the analysis starts each subtask but the first.
    pub found_s: Vec<f64>,
}

impl Boundaries {
    /// |found − truth| per boundary, when both have as many.
    pub fn errors_s(&self) -> Option<Vec<f64>> {
        (self.truth_s.len() == self.found_s.len()).then(|| {
            self.truth_s
                .iter()
                .zip(&self.found_s)
                .map(|(t, f)| (f - t).abs())
                .collect()
        })
    }
}

/// The times where the truth's label changes, on the arm's clock, µs.
pub fn truth_changes_utime(truth: &GroundTruth, taught: &TaughtDemo) -> Vec<i64> {
    truth
        .labels
        .windows(2)
        .enumerate()
        .filter(|(_, w)| w[0] != w[1])
        .map(|(k, _)| taught.sample_utime(k + 1))
        .collect()
}

/// Every recorded demonstration's boundaries: `recorded` is `phd record`'s
/// folder, `summary` `phd analyze --json`'s output on it, `truth` the
/// folder `phd demonstrate --engine drake` wrote.
pub fn boundaries(
    recorded: &Path,
    summary: &AnalysisSummary,
    truth: &Path,
) -> Result<Vec<Boundaries>> {
    let log: TeachLog = read_json(&truth.join("teach.json"))?;
    summary
        .demonstrations
        .iter()
        .enumerate()
        .map(|(i, name)| {
            let csv = recorded.join(format!("{name}.csv"));
            let text = std::fs::read_to_string(&csv)
                .with_context(|| format!("reading {}", csv.display()))?;
            let file = phd_demo::read_csv(&text, &csv.display().to_string())?;
            let start: i64 = file
                .metadata
                .get("start_utime")
                .and_then(|v| v.parse().ok())
                .ok_or_else(|| anyhow!("{}: no start_utime", csv.display()))?;
            let demo = phd_analysis::rate::to_analysis_rate(file.demonstration);
            let found_s = summary
                .subtasks
                .iter()
                .skip(1)
                .map(|s| demo.samples[s.ranges[i][0]].t_s)
                .collect();
            let taught = log
                .demos
                .iter()
                .find(|d| &d.name == name)
                .ok_or_else(|| anyhow!("teach.json has no {name}"))?;
            let t: GroundTruth = GroundTruth::from_json(
                &std::fs::read_to_string(truth.join(format!("{name}.truth.json")))?,
                name,
            )?;
            let truth_s = truth_changes_utime(&t, taught)
                .iter()
                .map(|u| (u - start) as f64 * 1e-6)
                .collect();
            Ok(Boundaries {
                name: name.clone(),
                truth_s,
                found_s,
            })
        })
        .collect()
}

/// The same for a `phd demonstrate` folder of phd-sim's (truth and CSV on
/// one clock: the label change's own sample).
pub fn sim_boundaries(dir: &Path, summary: &AnalysisSummary) -> Result<Vec<Boundaries>> {
    summary
        .demonstrations
        .iter()
        .enumerate()
        .map(|(i, name)| {
            let csv = dir.join(format!("{name}.csv"));
            let text = std::fs::read_to_string(&csv)
                .with_context(|| format!("reading {}", csv.display()))?;
            let file = phd_demo::read_csv(&text, &csv.display().to_string())?;
            let samples = &file.demonstration.samples;
            let t: GroundTruth = GroundTruth::from_json(
                &std::fs::read_to_string(dir.join(format!("{name}.truth.json")))?,
                name,
            )?;
            let truth_s = t
                .labels
                .windows(2)
                .enumerate()
                .filter(|(_, w)| w[0] != w[1])
                .map(|(k, _)| samples[k + 1].t_s)
                .collect();
            let found_s = summary
                .subtasks
                .iter()
                .skip(1)
                .map(|s| samples[s.ranges[i][0]].t_s)
                .collect();
            Ok(Boundaries {
                name: name.clone(),
                truth_s,
                found_s,
            })
        })
        .collect()
}

/// (within `tolerance_s`, total) over all boundaries; a demonstration
/// segmented into another number of subtasks counts all its truth
/// boundaries as missed.
pub fn share_within(all: &[Boundaries], tolerance_s: f64) -> (usize, usize) {
    let mut within = 0;
    let mut total = 0;
    for b in all {
        total += b.truth_s.len();
        if let Some(e) = b.errors_s() {
            within += e.iter().filter(|&&e| e <= tolerance_s).count();
        }
    }
    (within, total)
}

fn read_json<T: serde::de::DeserializeOwned>(path: &Path) -> Result<T> {
    let text =
        std::fs::read_to_string(path).with_context(|| format!("reading {}", path.display()))?;
    serde_json::from_str(&text).with_context(|| format!("parsing {}", path.display()))
}

/// `phd analyze --json`'s summary, read.
pub fn read_summary(path: &Path) -> Result<AnalysisSummary> {
    let summary: AnalysisSummary = read_json(path)?;
    if summary.subtasks.is_empty() {
        bail!("{}: no subtasks", path.display());
    }
    Ok(summary)
}
