//! A whole evaluation: the task's trials and, when a baseline was chosen,
//! the replay's on the same misaligned workpieces, into one [`SimReport`].

use std::convert::Infallible;
use std::time::Instant;

use phd_demo::Misalignment;

use phd_compiler::plan::Plan;

use crate::cell::Cell;
use crate::replay::{replay_trial, Choice, ReplayConfig};
use crate::report::{Method, MethodReport, ReplayInfo, ReportInputs, SimReport};
use crate::shard::Shard;
use crate::trial::{f_max_evidence_n, task_trial, Criteria, TrialConfig};
use crate::trial::{try_run_trials_at, TrialRecord};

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
        let per_s = trials as f64 / self.task_wall_s.max(1e-9);
        let rate = if per_s >= 1.0 {
            format!("{per_s:.1} trials/s")
        } else {
            format!("{:.1} s per trial", 1.0 / per_s)
        };
        format!(
            "wall time {:.1} s on {} threads (task: {rate})\n",
            self.wall_s, self.threads
        )
    }
}

/// One trial of a method, on any engine: trial `index` on a workpiece with
/// the misalignment; an error voids the run (not the trial).
pub type TrialFn<'a, E> = dyn Fn(usize, Misalignment) -> Result<TrialRecord, E> + Sync + 'a;

/// Runs the evaluation on phd-sim; `progress` is called once per finished
/// trial with the method it belongs to.
pub fn evaluate(e: &Evaluation<'_>, progress: &(dyn Fn(Method) + Sync)) -> (SimReport, Timing) {
    let criteria = Criteria::of(e.plan, e.cell);
    let task = |i, m| Ok(task_trial(e.plan, e.cell, &criteria, &e.config, i, m));
    let replay = e.baseline.map(|(choice, replay_config)| {
        move |i, m| {
            Ok(replay_trial(
                &choice.replay,
                &replay_config,
                &e.plan.supervision,
                e.cell,
                &criteria,
                &e.config,
                i,
                m,
            ))
        }
    });
    let replay = replay.as_ref().map(|f| f as &TrialFn<'_, Infallible>);
    match evaluate_with(e, &task, replay, progress) {
        Ok(done) => done,
        Err(never) => match never {},
    }
}

/// Runs the evaluation with these trial functions (the task's, and the
/// baseline's when `e` has one), on whatever engine they run.
pub fn evaluate_with<E: Send>(
    e: &Evaluation<'_>,
    task: &TrialFn<'_, E>,
    replay: Option<&TrialFn<'_, E>>,
    progress: &(dyn Fn(Method) + Sync),
) -> Result<(SimReport, Timing), E> {
    let criteria = Criteria::of(e.plan, e.cell);
    let started = Instant::now();
    let indices = Shard::indices(e.shard, e.trials);
    let task = try_run_trials_at(e.cell, &indices, e.config.seed, e.threads, task, &|| {
        progress(Method::Task)
    })?;
    let task_wall_s = started.elapsed().as_secs_f64();
    let mut methods = vec![MethodReport::new(Method::Task, task)];
    if let (Some((choice, replay_config)), Some(replay)) = (&e.baseline, replay) {
        let replays =
            try_run_trials_at(e.cell, &indices, e.config.seed, e.threads, replay, &|| {
                progress(Method::Replay)
            })?;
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
    Ok((SimReport::new(&inputs, methods), timing))
}
