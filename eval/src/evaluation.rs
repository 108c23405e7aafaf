//! A whole evaluation: the task's trials and, when a baseline was chosen,
//! the replay's on the same misaligned workpieces, into one [`SimReport`].

use std::time::Instant;

use phd_compiler::plan::Plan;

use crate::cell::Cell;
use crate::replay::{replay_trial, Choice, ReplayConfig};
use crate::report::{Method, MethodReport, ReplayInfo, ReportInputs, SimReport};
use crate::shard::Shard;
use crate::trial::{f_max_evidence_n, run_trials_at, task_trial, Criteria, TrialConfig};

/// What to evaluate, and how.
#[derive(Debug, Clone)]
pub struct Evaluation<'a> {
    /// The script as the user named it (for the report).
    pub script: &'a str,
    pub plan: &'a Plan,
    pub cell: &'a Cell,
    pub trials: usize,
    pub config: TrialConfig,
    pub threads: usize,
    /// The replay baseline: the chosen demonstration and how to play it.
    pub baseline: Option<(&'a Choice, ReplayConfig)>,
    /// Run only this shard's trials (the report says which).
    pub shard: Option<Shard>,
}

/// How long it took (not part of the report: the report is the same on any
/// machine).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Timing {
    pub task_wall_s: f64,
    pub wall_s: f64,
    pub threads: usize,
}

impl Timing {
    /// The line `phd sim` prints under its table.
    pub fn line(&self, trials: usize) -> String {
        format!(
            "wall time {:.1} s on {} threads (task: {:.1} trials/s)\n",
            self.wall_s,
            self.threads,
            trials as f64 / self.task_wall_s.max(1e-9)
        )
    }
}

/// Runs the evaluation; `progress` is called once per finished trial with
/// the method it belongs to.
pub fn evaluate(e: &Evaluation<'_>, progress: &(dyn Fn(Method) + Sync)) -> (SimReport, Timing) {
    let criteria = Criteria::of(e.plan, e.cell);
    let started = Instant::now();
    let indices = Shard::indices(e.shard, e.trials);
    let task = run_trials_at(
        e.cell,
        &indices,
        e.config.seed,
        e.threads,
        &|i, m| task_trial(e.plan, e.cell, &criteria, &e.config, i, m),
        &|| progress(Method::Task),
    );
    let task_wall_s = started.elapsed().as_secs_f64();
    let mut methods = vec![MethodReport::new(Method::Task, task)];
    if let Some((choice, replay_config)) = &e.baseline {
        let replays = run_trials_at(
            e.cell,
            &indices,
            e.config.seed,
            e.threads,
            &|i, m| {
                replay_trial(
                    &choice.replay,
                    replay_config,
                    &e.plan.supervision,
                    e.cell,
                    &criteria,
                    &e.config,
                    i,
                    m,
                )
            },
            &|| progress(Method::Replay),
        );
        let mut method = MethodReport::new(Method::Replay, replays);
        method.demonstration = Some(ReplayInfo::of(choice, replay_config));
        methods.push(method);
    }
    let inputs = ReportInputs {
        script: e.script,
        task: &e.plan.task,
        cell: e.cell,
        criteria,
        f_max_from_evidence: f_max_evidence_n(e.plan).is_some(),
        config: e.config,
        trials: e.trials,
        shard: e.shard,
    };
    let timing = Timing {
        task_wall_s,
        wall_s: started.elapsed().as_secs_f64(),
        threads: e.threads,
    };
    (SimReport::new(&inputs, methods), timing)
}
