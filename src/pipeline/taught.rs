//! A recording of the Drake teacher against the teacher's own truth: the
//! analysis's subtask boundaries in the recorded demonstrations (`phd
//! record` → `phd analyze --json`) beside the human model's contact-state
//! changes (its `.truth.json` labels), both on the arm's clock through
//! `teach.json` and each recording's `start_utime` (thesis §4.4's
//! criterion: a boundary within 50 ms of the true change). The true change
//! is physical: where the contact the label change is about began or
//! ended (the truth's per-sample contact count, Drake's contacts as the
//! hand felt them). A label changes at a touch but only two samples after
//! a release (the human notices the release then: phd-sim's `release`
//! ending), so the labels themselves are kept beside it.

use anyhow::{anyhow, bail, Context, Result};
use phd_demo::GroundTruth;
use std::path::Path;

use super::analyze::AnalysisSummary;
use super::teach::TeachLog;

/// One demonstration's boundaries, s from the recording's first sample.
#[derive(Debug, Clone, PartialEq)]
pub struct Boundaries {
    pub name: String,
    /// Where the contact of each change of the human's state began or ended.
    pub truth_s: Vec<f64>,
    /// Where the human's labels changed.
    pub label_s: Vec<f64>,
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

/// The samples where the truth's label changes.
pub fn label_changes(truth: &GroundTruth) -> Vec<usize> {
    truth
        .labels
        .windows(2)
        .enumerate()
        .filter(|(_, w)| w[0] != w[1])
        .map(|(k, _)| k + 1)
        .collect()
}

/// For a label change at `at`: where its contact physically changed. A
/// change into a state with contact is the touch itself (the label changes
/// there, contact to contact too); one into free motion is where the
/// contact ended, which the label follows by the samples the human takes
/// to notice.
pub fn physical_change(truth: &GroundTruth, at: usize) -> usize {
    let c = &truth.contact_count;
    if c.len() <= at || c[at] > 0 {
        return at;
    }
    let mut k = at;
    while k > 0 && c[k - 1] == 0 {
        k -= 1;
    }
    k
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
            let at = |k: usize| (taught.sample_utime(k) - start) as f64 * 1e-6;
            let labels = label_changes(&t);
            Ok(Boundaries {
                name: name.clone(),
                truth_s: labels.iter().map(|&k| at(physical_change(&t, k))).collect(),
                label_s: labels.iter().map(|&k| at(k)).collect(),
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
            let labels = label_changes(&t);
            let truth_s = labels
                .iter()
                .map(|&k| samples[physical_change(&t, k)].t_s)
                .collect();
            let label_s = labels.iter().map(|&k| samples[k].t_s).collect();
            let found_s = summary
                .subtasks
                .iter()
                .skip(1)
                .map(|s| samples[s.ranges[i][0]].t_s)
                .collect();
            Ok(Boundaries {
                name: name.clone(),
                truth_s,
                label_s,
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

/// The same against the label changes.
pub fn share_within_labels(all: &[Boundaries], tolerance_s: f64) -> (usize, usize) {
    let relabelled: Vec<Boundaries> = all
        .iter()
        .map(|b| Boundaries {
            truth_s: b.label_s.clone(),
            ..b.clone()
        })
        .collect();
    share_within(&relabelled, tolerance_s)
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

#[cfg(test)]
mod tests {
    use super::*;

    fn truth(labels: &[u8], contacts: &[u8]) -> GroundTruth {
        GroundTruth {
            world: "w".into(),
            seed: 0,
            index: 0,
            sample_rate_hz: 37.0,
            tool_mass_kg: 0.0,
            gravity_m_per_s2: [0.0, 0.0, -9.81],
            sphere_radius_mm: 10.0,
            misalignment: Default::default(),
            contact_states: vec![],
            labels: labels.to_vec(),
            contact_count: contacts.to_vec(),
            true_position_mm: vec![],
        }
    }

    #[test]
    fn a_touch_is_its_label_change_and_a_release_the_last_contact_before_it() {
        // Touch at 2 (label and contact together); contact ends at 5, the
        // label two samples later (the human notices then).
        let t = truth(&[0, 0, 1, 1, 1, 1, 1, 2, 2], &[0, 0, 1, 1, 1, 0, 0, 0, 0]);
        let changes = label_changes(&t);
        assert_eq!(changes, vec![2, 7]);
        assert_eq!(physical_change(&t, 2), 2);
        assert_eq!(physical_change(&t, 7), 5);
        // From one contact to another: the label change is the touch.
        let t = truth(&[1, 1, 2, 2], &[1, 1, 2, 2]);
        assert_eq!(physical_change(&t, 2), 2);
    }

    #[test]
    fn another_number_of_subtasks_misses_every_boundary() {
        let b = |truth: Vec<f64>, found: Vec<f64>| Boundaries {
            name: "d".into(),
            label_s: truth.clone(),
            truth_s: truth,
            found_s: found,
        };
        let all = [
            b(vec![1.0, 2.0], vec![1.04, 2.06]),
            b(vec![1.0, 2.0], vec![1.0]),
        ];
        assert_eq!(share_within(&all, 0.05), (1, 4));
    }
}
