//! The result of an evaluation (`phd sim`) as one serde type: `phd sim
//! --json` writes it, `phd demo` and `phd report` read it back. It holds
//! only what the trials determine (no wall time, no thread count), so the
//! same script, world, seeds and range give the same bytes on any machine.

use serde::{Deserialize, Serialize};

use crate::replay::{Choice, ReplayConfig};
use crate::shard::{complete_shards, MergeError, Shard};
use crate::statistics::Summary;
use crate::trial::{Criteria, TrialConfig, TrialRecord};
use crate::{Cell, MisalignmentRange};
use phd_demo::Placement;

/// Which method a set of trials ran.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Method {
    /// The task script through the executor.
    Task,
    /// The best demonstration replayed by position.
    Replay,
}

impl Method {
    pub fn name(self) -> &'static str {
        match self {
            Method::Task => "task",
            Method::Replay => "replay",
        }
    }
}

/// Where the trials' misalignments were drawn from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum RangeSource {
    /// The per-axis intervals the demonstrations span.
    Demonstrated,
    /// ± the world's misalignment ranges.
    World,
}

/// The per-axis intervals the trials drew from.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct RangeReport {
    pub from: RangeSource,
    /// (low, high) per axis, mm.
    pub translation_mm: [[f64; 2]; 3],
    /// (low, high) per axis, degrees.
    pub rotation_deg: [[f64; 2]; 3],
}

impl RangeReport {
    fn of(cell: &Cell) -> RangeReport {
        let (from, r) = match &cell.range {
            Some(r) => (RangeSource::Demonstrated, *r),
            None => (
                RangeSource::World,
                MisalignmentRange::symmetric(&cell.world.spec.workpiece.misalignment),
            ),
        };
        RangeReport {
            from,
            translation_mm: std::array::from_fn(|i| {
                [r.low.translation_mm[i], r.high.translation_mm[i]]
            }),
            rotation_deg: std::array::from_fn(|i| [r.low.rotation_deg[i], r.high.rotation_deg[i]]),
        }
    }

    fn text(&self) -> String {
        let list = |v: [[f64; 2]; 3], digits: usize| {
            v.iter()
                .map(|[lo, hi]| format!("{lo:.digits$}..{hi:.digits$}"))
                .collect::<Vec<_>>()
                .join(", ")
        };
        format!(
            "translation [{}] mm, rotation [{}] deg",
            list(self.translation_mm, 1),
            list(self.rotation_deg, 2)
        )
    }
}

/// The demonstration the replay baseline played back, and how it was chosen.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ReplayInfo {
    pub name: String,
    pub path_length_mm: f64,
    pub duration_s: f64,
    /// Demonstrations that ended within the goal tolerance.
    pub successful_demonstrations: usize,
    pub demonstrations: usize,
    pub stiffness_n_per_mm: f64,
    pub smoothing_samples: usize,
}

impl ReplayInfo {
    pub fn of(choice: &Choice, config: &ReplayConfig) -> ReplayInfo {
        ReplayInfo {
            name: choice.replay.name.clone(),
            path_length_mm: choice.replay.path_length_mm,
            duration_s: choice.replay.duration_s,
            successful_demonstrations: choice.successful,
            demonstrations: choice.candidates,
            stiffness_n_per_mm: config.stiffness_n_per_mm,
            smoothing_samples: config.smoothing_samples,
        }
    }
}

/// One method's trials and their summary.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct MethodReport {
    pub method: Method,
    /// None only for no trials.
    pub summary: Option<Summary>,
    /// The replayed demonstration (the replay method only).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub demonstration: Option<ReplayInfo>,
    pub trials: Vec<TrialRecord>,
}

impl MethodReport {
    pub fn new(method: Method, trials: Vec<TrialRecord>) -> MethodReport {
        MethodReport {
            method,
            summary: Summary::of(&trials),
            demonstration: None,
            trials,
        }
    }
}

/// What `phd sim` found.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SimReport {
    /// The script as the user named it.
    pub script: String,
    pub task: String,
    pub world: String,
    pub placement: Placement,
    /// Trials of the whole run (a shard's report holds only its own).
    pub trials: usize,
    /// Seed of trial 0; trial i uses `seed + i`.
    pub seed: u64,
    /// The part of the run this report holds; None for a whole run.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub shard: Option<Shard>,
    pub rate_hz: f64,
    pub success_definition: String,
    pub goal_tolerance_mm: f64,
    /// The force bound of the success criterion, N (None: unbounded).
    pub f_max_n: Option<f64>,
    /// Whether `f_max_n` is the largest f_max evidence (else the
    /// `supervise` limit).
    pub f_max_from_evidence: bool,
    pub misalignment_range: RangeReport,
    /// The physics the trials ran on, when not phd-sim (`phd sim --engine
    /// drake`: the Drake peer and the runtime's arm driver).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub engine: Option<String>,
    /// The task first, then the baseline if one ran.
    pub methods: Vec<MethodReport>,
}

/// What a report is made of, before it is one.
#[derive(Debug, Clone)]
pub struct ReportInputs<'a> {
    pub script: &'a str,
    pub task: &'a str,
    pub cell: &'a Cell,
    pub criteria: Criteria,
    pub f_max_from_evidence: bool,
    pub config: TrialConfig,
    /// Trials of the whole run.
    pub trials: usize,
    pub shard: Option<Shard>,
}

/// A `sim.json` that does not read as a [`SimReport`].
#[derive(Debug)]
pub struct ReportError {
    pub origin: String,
    pub error: serde_json::Error,
}

impl std::fmt::Display for ReportError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "{}:{}:{}: not a `phd sim --json` report: {}",
            self.origin,
            self.error.line(),
            self.error.column(),
            self.error
        )
    }
}

impl std::error::Error for ReportError {}

impl SimReport {
    pub fn new(inputs: &ReportInputs<'_>, methods: Vec<MethodReport>) -> SimReport {
        SimReport {
            script: inputs.script.to_string(),
            task: inputs.task.to_string(),
            world: inputs.cell.world.spec.name.clone(),
            placement: inputs.cell.placement,
            trials: inputs.trials,
            seed: inputs.config.seed,
            shard: inputs.shard,
            rate_hz: inputs.config.rate_hz,
            success_definition: success_definition(&inputs.criteria, inputs.f_max_from_evidence),
            goal_tolerance_mm: inputs.criteria.goal_tolerance_mm,
            f_max_n: inputs.criteria.f_max_n,
            f_max_from_evidence: inputs.f_max_from_evidence,
            misalignment_range: RangeReport::of(inputs.cell),
            engine: None,
            methods,
        }
    }

    /// The trials of `method`, if it ran.
    pub fn method(&self, method: Method) -> Option<&MethodReport> {
        self.methods.iter().find(|m| m.method == method)
    }

    pub fn to_json(&self) -> String {
        // A report of plain numbers and strings always serialises.
        let mut text = serde_json::to_string_pretty(self).unwrap_or_default();
        text.push('\n');
        text
    }

    pub fn from_json(text: &str, origin: &str) -> Result<SimReport, ReportError> {
        serde_json::from_str(text).map_err(|error| ReportError {
            origin: origin.to_string(),
            error,
        })
    }

    /// One report of all the shards of a run: their trials pooled and the
    /// summaries recomputed, so it is byte for byte the run's own report.
    /// Refuses shards of different runs, a shard given twice, a missing
    /// shard, and a trial in two shards.
    pub fn merge(reports: Vec<SimReport>) -> Result<SimReport, MergeError> {
        let first = reports.first().ok_or(MergeError::NoReports)?;
        let mut merged = SimReport {
            shard: None,
            methods: first
                .methods
                .iter()
                .map(|m| MethodReport {
                    trials: Vec::new(),
                    ..m.clone()
                })
                .collect(),
            ..first.clone()
        };
        let count = complete_shards(&reports.iter().map(|r| r.shard).collect::<Vec<_>>())?;
        for r in reports {
            let header = |r: &SimReport| SimReport {
                shard: None,
                methods: Vec::new(),
                ..r.clone()
            };
            let same_methods = r.methods.len() == merged.methods.len()
                && r.methods
                    .iter()
                    .zip(&merged.methods)
                    .all(|(a, b)| a.method == b.method && a.demonstration == b.demonstration);
            if header(&r) != header(&merged) || !same_methods {
                return Err(MergeError::DifferentRuns {
                    detail: format!(
                        "shard {} is not of the run of the first report",
                        r.shard.map_or_else(String::new, |s| s.to_string())
                    ),
                });
            }
            for (into, from) in merged.methods.iter_mut().zip(r.methods) {
                into.trials.extend(from.trials);
            }
        }
        for m in &mut merged.methods {
            m.trials.sort_by_key(|t| t.index);
            if let Some(w) = m.trials.windows(2).find(|w| w[0].index == w[1].index) {
                return Err(MergeError::Duplicate { index: w[0].index });
            }
            if m.trials.len() != merged.trials {
                return Err(MergeError::Missing {
                    found: m.trials.len(),
                    expected: merged.trials,
                    shards: count,
                });
            }
            m.summary = Summary::of(&m.trials);
        }
        Ok(merged)
    }

    /// The human-readable table `phd sim` prints.
    pub fn table(&self) -> String {
        let part = self.shard.map_or_else(String::new, |s| {
            let held = self.methods.first().map_or(0, |m| m.trials.len());
            format!(" (shard {s}: {held} of them)")
        });
        let mut out = format!(
            "phd sim: `{}` ({}) on world `{}`, {} trials{part} from seed {}, simulated control at {} Hz\n{}\n\n",
            self.task, self.script, self.world, self.trials, self.seed, self.rate_hz,
            self.success_definition
        );
        let from = match self.misalignment_range.from {
            RangeSource::Demonstrated => "demonstrated",
            RangeSource::World => "world",
        };
        out.push_str(&format!(
            "misalignment uniform in the {from} range: {}\n\n",
            self.misalignment_range.text()
        ));
        if let Some(engine) = &self.engine {
            out.push_str(&format!("engine: {engine}\n\n"));
        }
        out.push_str(&format!(
            "{:<20} {:>9} {:>16} {:>16} {:>16} {:>8}\n{:<20} {:>9} {:>16} {:>16} {:>16} {:>8}\n",
            "method",
            "success",
            "95% CI (Wilson)",
            "peak |f| N",
            "peak |f_c| N",
            "time s",
            "",
            "",
            "",
            "median / max",
            "median / max",
            "median"
        ));
        for m in &self.methods {
            out.push_str(&method_row(m));
        }
        out.push_str(&engine_peaks(self));
        out.push_str(&recoveries(self));
        if let Some(d) = self
            .method(Method::Replay)
            .and_then(|m| m.demonstration.as_ref())
        {
            out.push_str(&format!(
                "\nreplay: {} ({:.0} mm, {:.1} s; shortest of {} successful of {} demonstrations), stiffness {} N/mm\n",
                d.name, d.path_length_mm, d.duration_s, d.successful_demonstrations,
                d.demonstrations, d.stiffness_n_per_mm
            ));
        }
        out
    }
}

/// The engine's own contact peaks per method (every step, not the
/// sensor-rate estimate the success is judged by).
fn engine_peaks(report: &SimReport) -> String {
    let mut out = String::new();
    for m in &report.methods {
        let engine: Vec<_> = m.trials.iter().filter_map(|t| t.engine.as_ref()).collect();
        if engine.is_empty() {
            continue;
        }
        let stats = |f: &dyn Fn(&crate::trial::EngineRecord) -> f64| {
            let mut v: Vec<f64> = engine.iter().map(|e| f(e)).collect();
            v.sort_by(f64::total_cmp);
            (v[v.len() / 2], v[v.len() - 1])
        };
        let (f_med, f_max) = stats(&|e| e.peak_contact_force_n);
        let (c_med, c_max) = stats(&|e| e.peak_constraint_force_n);
        out.push_str(&format!(
            "{:<20} engine contact peaks per step: |f| {f_med:.2} / {f_max:.2} N, |f_c| {c_med:.2} / {c_max:.2} N (median / max)\n",
            m.method.name()
        ));
    }
    out
}

/// How many task trials recovered from a failure, and the largest force
/// any recovery met (a retract that pushed on something shows here).
fn recoveries(report: &SimReport) -> String {
    let Some(m) = report.method(Method::Task) else {
        return String::new();
    };
    let recovered: Vec<_> = m
        .trials
        .iter()
        .filter_map(|t| t.recovery.as_ref())
        .collect();
    if recovered.is_empty() {
        return String::new();
    }
    let finished = recovered.iter().filter(|r| r.finished).count();
    let peak = recovered.iter().map(|r| r.peak_force_n).fold(0.0, f64::max);
    let mut kinds: Vec<&str> = recovered.iter().map(|r| r.failure.as_str()).collect();
    kinds.sort_unstable();
    kinds.dedup();
    format!(
        "\nrecoveries: {} of {} task trials failed and ran `on failure` ({}), {finished} to their end; peak |f| during recovery {peak:.2} N\n",
        recovered.len(),
        m.trials.len(),
        kinds.join(", ")
    )
}

fn method_row(m: &MethodReport) -> String {
    let Some(s) = &m.summary else {
        return String::new();
    };
    let name = match &m.demonstration {
        Some(d) => format!("{} {}", m.method.name(), d.name),
        None => m.method.name().to_string(),
    };
    let [lo, hi] = s.success_ci95;
    format!(
        "{:<20} {:>9} {:>16} {:>16} {:>16} {:>8.2}\n",
        name,
        format!("{}/{}", s.successes, s.trials),
        format!("[{:.1}, {:.1}] %", 100.0 * lo, 100.0 * hi),
        format!("{:.2} / {:.2}", s.peak_force_median_n, s.peak_force_max_n),
        format!(
            "{:.2} / {:.2}",
            s.peak_constraint_force_median_n, s.peak_constraint_force_max_n
        ),
        s.time_median_s
    )
}

/// The success definition in words.
fn success_definition(criteria: &Criteria, from_evidence: bool) -> String {
    let force = match criteria.f_max_n {
        Some(f) if from_evidence => format!(
            "peak constraint force <= {f} N (largest f_max evidence; measured per contact state as the analysis measures f_max)"
        ),
        Some(f) => format!("peak constraint force <= {f} N (supervise limit, no f_max evidence)"),
        None => "no force bound".into(),
    };
    format!(
        "success = done without a safe stop, sphere within {} mm of the goal, {force}",
        criteria.goal_tolerance_mm
    )
}
