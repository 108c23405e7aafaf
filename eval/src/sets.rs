//! Evaluation across demonstration sets (`phd eval`): for each of N fresh
//! sets, whether it analysed and checked, and if so the success of its
//! script and of its replay baseline; pooled over the sets with a 95 %
//! Wilson interval, the worst set, and every set that failed, with why.
//!
//! A report is a function of its sets alone (no timing), so sets can run
//! as shards on different machines: [`SetsReport::merge`] of the shards'
//! reports is byte for byte the report of one run over all of them.

use serde::{Deserialize, Serialize};

use crate::shard::{complete_shards, MergeError, Shard};
use crate::statistics::{wilson_interval, Summary, Z_95};

/// How one set went.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case", tag = "status")]
pub enum SetOutcome {
    /// Analysed, checked and evaluated.
    Evaluated {
        task: Summary,
        /// None when no demonstration could be the baseline.
        replay: Option<Summary>,
        /// Why there is no replay, if there is none.
        #[serde(default, skip_serializing_if = "Option::is_none")]
        no_replay: Option<String>,
    },
    /// Analysed and checked; no trials were asked for (`--trials 0`).
    Checked,
    /// `phd analyze` refused the set.
    NotAnalysed { why: String },
    /// The script did not parse, was not canonical, or failed `phd check`.
    NotChecked { diagnostics: Vec<String> },
}

/// One demonstration set.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SetResult {
    /// Index of the set in the whole run (0-based).
    pub index: usize,
    /// Seed of its demonstrations.
    pub seed: u64,
    /// Seed of its first trial.
    pub trial_seed: u64,
    pub outcome: SetOutcome,
}

impl SetResult {
    /// Whether the set analysed and its script checked.
    fn checked(&self) -> bool {
        matches!(
            self.outcome,
            SetOutcome::Evaluated { .. } | SetOutcome::Checked
        )
    }

    fn task(&self) -> Option<&Summary> {
        match &self.outcome {
            SetOutcome::Evaluated { task, .. } => Some(task),
            _ => None,
        }
    }

    fn replay(&self) -> Option<&Summary> {
        match &self.outcome {
            SetOutcome::Evaluated { replay, .. } => replay.as_ref(),
            _ => None,
        }
    }
}

/// Successes over trials, pooled, with the 95 % Wilson interval.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Pooled {
    pub successes: usize,
    pub trials: usize,
    pub success_ci95: [f64; 2],
}

impl Pooled {
    fn of<'a>(summaries: impl Iterator<Item = &'a Summary>) -> Option<Pooled> {
        let (successes, trials) =
            summaries.fold((0, 0), |(s, t), m| (s + m.successes, t + m.trials));
        let (lo, hi) = wilson_interval(successes, trials, Z_95)?;
        Some(Pooled {
            successes,
            trials,
            success_ci95: [lo, hi],
        })
    }

    pub fn rate(&self) -> f64 {
        self.successes as f64 / self.trials.max(1) as f64
    }
}

/// What the sets give together; derived from `sets` alone.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Totals {
    /// Sets that analysed and checked.
    pub evaluated: usize,
    pub task: Option<Pooled>,
    pub replay: Option<Pooled>,
    /// The set with the lowest task success rate (the first such).
    pub worst_set: Option<usize>,
    pub worst_rate: Option<f64>,
    /// Sets whose task succeeded in at least 95 % of their trials.
    pub sets_at_least_95_percent: usize,
    /// Indices of the sets that did not analyse or check.
    pub failed_sets: Vec<usize>,
}

impl Totals {
    fn of(sets: &[SetResult]) -> Totals {
        let rate = |s: &Summary| s.successes as f64 / s.trials.max(1) as f64;
        let worst = sets
            .iter()
            .filter_map(|s| s.task().map(|t| (s.index, rate(t))))
            .fold(None, |w: Option<(usize, f64)>, (i, r)| match w {
                Some((_, wr)) if wr <= r => w,
                _ => Some((i, r)),
            });
        Totals {
            evaluated: sets.iter().filter(|s| s.checked()).count(),
            task: Pooled::of(sets.iter().filter_map(SetResult::task)),
            replay: Pooled::of(sets.iter().filter_map(SetResult::replay)),
            worst_set: worst.map(|w| w.0),
            worst_rate: worst.map(|w| w.1),
            sets_at_least_95_percent: sets
                .iter()
                .filter_map(SetResult::task)
                .filter(|t| rate(t) >= 0.95)
                .count(),
            failed_sets: sets
                .iter()
                .filter(|s| !s.checked())
                .map(|s| s.index)
                .collect(),
        }
    }
}

/// What the run was asked to do: shards of one run agree on all of it.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct SetsRun {
    pub world: String,
    /// Demonstrations per set.
    pub demonstrations: usize,
    /// Trials per set and method.
    pub trials: usize,
    /// Seed of set 0; set i uses `seed + i`.
    pub seed: u64,
    /// Sets in the whole run (a shard holds some of them).
    pub sets: usize,
    /// Whether trials drew from the world's full range (else the
    /// demonstrated one).
    pub world_range: bool,
}

/// The report of `phd eval`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SetsReport {
    pub run: SetsRun,
    /// The part of the run this report holds; None for a whole run.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub shard: Option<Shard>,
    /// In index order.
    pub sets: Vec<SetResult>,
    pub totals: Totals,
}

impl SetsReport {
    /// The report of `sets` (any order) of `run`, or of its `shard`.
    pub fn new(run: SetsRun, shard: Option<Shard>, mut sets: Vec<SetResult>) -> SetsReport {
        sets.sort_by_key(|s| s.index);
        let totals = Totals::of(&sets);
        SetsReport {
            run,
            shard,
            sets,
            totals,
        }
    }

    /// One report of all the shards of a run: byte for byte the run's own.
    /// Refuses shards of different runs, a shard given twice or missing,
    /// and a set in two shards.
    pub fn merge(reports: Vec<SetsReport>) -> Result<SetsReport, MergeError> {
        let run = reports.first().ok_or(MergeError::NoReports)?.run.clone();
        let shards = complete_shards(&reports.iter().map(|r| r.shard).collect::<Vec<_>>())?;
        let mut sets: Vec<SetResult> = Vec::new();
        for r in reports {
            if r.run != run {
                return Err(MergeError::DifferentRuns {
                    detail: format!("{run:?} and {:?}", r.run),
                });
            }
            sets.extend(r.sets);
        }
        sets.sort_by_key(|s| s.index);
        if let Some(w) = sets.windows(2).find(|w| w[0].index == w[1].index) {
            return Err(MergeError::Duplicate { index: w[0].index });
        }
        if sets.len() != run.sets {
            return Err(MergeError::Missing {
                found: sets.len(),
                expected: run.sets,
                shards,
            });
        }
        Ok(SetsReport::new(run, None, sets))
    }

    pub fn to_json(&self) -> String {
        serde_json::to_string_pretty(self).unwrap_or_default() + "\n"
    }

    /// The table `phd eval` prints.
    pub fn table(&self) -> String {
        let r = &self.run;
        let part = self
            .shard
            .map_or_else(String::new, |s| format!(" (shard {s} of {} sets)", r.sets));
        let mut out = format!(
            "phd eval: world `{}`, {} sets{part} of {} demonstrations (seeds {}..{}), {} trials per set and method\n",
            r.world,
            self.sets.len(),
            r.demonstrations,
            r.seed,
            r.seed + r.sets.saturating_sub(1) as u64,
            r.trials
        );
        let t = &self.totals;
        out.push_str(&format!(
            "analysed and checked: {}/{}\n",
            t.evaluated,
            self.sets.len()
        ));
        for (name, pooled) in [("task", &t.task), ("replay", &t.replay)] {
            if let Some(p) = pooled {
                out.push_str(&format!(
                    "{name:<7} {}/{} trials succeeded ({:.1} %, 95 % CI {:.1}-{:.1} %)\n",
                    p.successes,
                    p.trials,
                    100.0 * p.rate(),
                    100.0 * p.success_ci95[0],
                    100.0 * p.success_ci95[1]
                ));
            }
        }
        if let (Some(i), Some(rate)) = (t.worst_set, t.worst_rate) {
            out.push_str(&format!(
                "worst set: {i} (seed {}) at {:.1} %; {} of {} sets at >= 95 %\n",
                r.seed + i as u64,
                100.0 * rate,
                t.sets_at_least_95_percent,
                t.evaluated
            ));
        }
        for s in &self.sets {
            match &s.outcome {
                SetOutcome::NotAnalysed { why } => {
                    out.push_str(&format!(
                        "set {} (seed {}): not analysed: {why}\n",
                        s.index, s.seed
                    ));
                }
                SetOutcome::NotChecked { diagnostics } => out.push_str(&format!(
                    "set {} (seed {}): does not check: {}\n",
                    s.index,
                    s.seed,
                    diagnostics.join("; ")
                )),
                SetOutcome::Evaluated { .. } | SetOutcome::Checked => {}
            }
        }
        out
    }
}
