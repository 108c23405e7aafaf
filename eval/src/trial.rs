//! One trial of a task: the plan through the executor against the
//! simulated robot, judged by the success criteria; and many trials on
//! several threads.

use nalgebra::Vector3;
use phd_compiler::plan::{Plan, Step};
use phd_demo::Misalignment;
use phd_runtime::executor::{Executor, ExecutorConfig, Outcome};
use phd_runtime::messages::{channels, Message, RobotState};
use serde::{Deserialize, Serialize};

use crate::cell::{Cell, End};
use crate::measures::{ForcePeaks, Release, StateForces};
use phd_runtime::robot::Robot;

/// The success criteria of one evaluation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Criteria {
    pub goal_tolerance_mm: f64,
    /// Peak contact force allowed, N (None: unbounded).
    pub f_max_n: Option<f64>,
}

impl Criteria {
    /// The criteria of a plan in a cell: the world's goal tolerance and
    /// [`f_max_n`] of the plan.
    pub fn of(plan: &Plan, cell: &Cell) -> Criteria {
        Criteria {
            goal_tolerance_mm: cell.world.spec.task.goal_tolerance_mm,
            f_max_n: f_max_n(plan),
        }
    }
}

/// The largest `f_max` evidence of the plan's subtasks, else its
/// `supervise` force limit.
pub fn f_max_n(plan: &Plan) -> Option<f64> {
    f_max_evidence_n(plan).or(plan.supervision.max_force_n)
}

/// The largest `f_max` evidence of the plan's subtasks.
pub fn f_max_evidence_n(plan: &Plan) -> Option<f64> {
    plan.steps
        .iter()
        .filter_map(|s| match s {
            Step::Subtask(s) => s.evidence.get("f_max").copied(),
            Step::Grip { .. } => None,
        })
        .fold(None, |m: Option<f64>, f| Some(m.map_or(f, |m| m.max(f))))
}

/// One trial of one method.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TrialRecord {
    pub index: usize,
    pub seed: u64,
    /// The workpiece's misalignment, per axis.
    pub misalignment: Misalignment,
    /// |translation| of the misalignment, mm.
    pub translation_norm_mm: f64,
    /// Angle of the misalignment rotation (Rz·Ry·Rx), degrees.
    pub rotation_angle_deg: f64,
    pub success: bool,
    /// How the run ended (`done`, `safe stop: …`, `failed: …`).
    pub outcome: String,
    /// Distance of the final sphere centre from the goal, mm.
    pub goal_error_mm: f64,
    /// The final sphere centre in the goal's frame, mm.
    pub end_mm: [f64; 3],
    /// Peak magnitude of the contact force, N.
    pub peak_force_n: f64,
    /// Peak constraint force (eq. 3.6) as the analysis measures f_max
    /// ([`StateForces`]), N: the success criterion.
    pub peak_constraint_force_n: f64,
    /// Peak magnitude of the constraint part over every cycle, all of f
    /// counted when not moving (< 1 mm/s), N: reported, not judged.
    pub peak_cycle_constraint_force_n: f64,
    /// The subtask running when the constraint force peaked (empty for
    /// the replay).
    pub peak_during: String,
    /// Simulated time of the run, s.
    pub time_s: f64,
    pub cycles: u64,
    /// The recovery, when a subtask failed and its `on failure` ran.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub recovery: Option<RecoveryRecord>,
    /// What the engine measured itself, on an engine other than phd-sim.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub engine: Option<EngineRecord>,
}

/// A trial's figures by the engine that simulated it (the Drake peer:
/// ContactResults on the tool at every 1 ms step, its plant's final
/// state), reported beside the judged ones, not judged: per-step contact
/// peaks hold the impacts of an arm with inertia, which the sensor-rate
/// estimate the analysis measured f_max with averages out.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct EngineRecord {
    /// Peak magnitude of the contact force on the tool, N.
    pub peak_contact_force_n: f64,
    /// Peak of its constraint part (eq. 3.6, all of it at rest), N.
    pub peak_constraint_force_n: f64,
    /// The tool's final distance from the goal by the engine's state, mm.
    pub goal_error_mm: f64,
    pub steps: u64,
}

/// What failed in a trial and what its recovery did.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RecoveryRecord {
    /// `over-force`, `over-speed`, `guard timeout`, `stale state`, `lost contact`,
    /// `distance limit`.
    pub failure: String,
    pub subtask: String,
    /// The actions that completed.
    pub did: Vec<String>,
    /// Whether it ran to its end (else a failure during it was a safe stop).
    pub finished: bool,
    /// The largest measured force magnitude from the failure to its end, N.
    pub peak_force_n: f64,
}

impl RecoveryRecord {
    pub fn of(r: &phd_runtime::executor::recovery::RecoveryReport) -> RecoveryRecord {
        RecoveryRecord {
            failure: r.failure.kind.name().to_string(),
            subtask: r.failure.subtask.clone(),
            did: r.done.clone(),
            finished: r.finished,
            peak_force_n: r.peak_force_n,
        }
    }
}

impl TrialRecord {
    /// A record with the magnitudes of `misalignment` and the success
    /// decided by `criteria`.
    #[allow(clippy::too_many_arguments)]
    pub(crate) fn judged(
        index: usize,
        seed: u64,
        misalignment: Misalignment,
        ended_normally: bool,
        outcome: String,
        goal_error_mm: f64,
        peaks: &ForcePeaks,
        constraint_force_n: f64,
        cycles: u64,
        rate_hz: f64,
        criteria: &Criteria,
    ) -> TrialRecord {
        let success = ended_normally
            && goal_error_mm <= criteria.goal_tolerance_mm
            && criteria.f_max_n.is_none_or(|f| constraint_force_n <= f);
        let r = phd_sim::geometry::rotation_xyz_deg(misalignment.rotation_deg);
        let cos = ((r.trace() - 1.0) / 2.0).clamp(-1.0, 1.0);
        TrialRecord {
            index,
            seed,
            misalignment,
            translation_norm_mm: Vector3::from(misalignment.translation_mm).norm(),
            rotation_angle_deg: cos.acos().to_degrees(),
            success,
            outcome,
            goal_error_mm,
            end_mm: [0.0; 3],
            peak_force_n: peaks.force_n,
            peak_constraint_force_n: constraint_force_n,
            peak_cycle_constraint_force_n: peaks.constraint_force_n,
            peak_during: String::new(),
            time_s: cycles as f64 / rate_hz,
            cycles,
            recovery: None,
            engine: None,
        }
    }
}

/// The default simulated control rate of `phd sim`: the real loop's 1 kHz.
/// The contact physics costs the same per cycle at any rate, so 250 Hz is
/// 4× faster, and it agreed with 1 kHz on corner (10 of 10 trials: same
/// outcome, peak forces within 0.04 N) but not on lid_on_box (1 of 10: its
/// velocity-terminated `up_side` ends elsewhere and `over_top` then hits
/// the box), so a coarser rate is an option (`--rate-hz`), stated in the
/// output, not the default.
pub const EVALUATION_RATE_HZ: f64 = 1000.0;

/// How trials are run.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TrialConfig {
    /// The simulated control rate (executor and robot), Hz; default
    /// [`EVALUATION_RATE_HZ`].
    pub rate_hz: f64,
    /// Seed of trial 0; trial i uses `seed + i`.
    pub seed: u64,
}

impl Default for TrialConfig {
    fn default() -> Self {
        TrialConfig {
            rate_hz: EVALUATION_RATE_HZ,
            seed: 0,
        }
    }
}

/// The executor of a trial at `rate_hz` and the cycles it may run.
pub(crate) fn trial_executor(plan: &Plan, rate_hz: f64) -> (Executor, u64) {
    let executor_config = ExecutorConfig {
        rate_hz,
        ..ExecutorConfig::default()
    };
    // A backstop only: every subtask fails by itself at its timeout.
    let max_s = executor_config.startup_cycles as f64 / rate_hz
        + (plan.steps.len() as f64 + 1.0)
            * (executor_config.subtask_timeout_s + executor_config.grip_timeout_s);
    let max_cycles = (max_s * rate_hz).ceil() as u64;
    (Executor::new(plan.clone(), executor_config), max_cycles)
}

/// What a run measures from the states its robot reports.
#[derive(Debug, Clone)]
pub(crate) struct Measures {
    pub peaks: ForcePeaks,
    pub states: StateForces,
    pub release: Release,
}

impl Measures {
    pub fn new(cell: &Cell) -> Measures {
        Measures {
            peaks: ForcePeaks::default(),
            states: StateForces::new(cell.world.spec.sample_rate_hz),
            release: Release::default(),
        }
    }

    /// A state at `t_s` in contact state `state_index`.
    pub fn observe(&mut self, state_index: usize, t_s: f64, state: &RobotState, dt_s: f64) {
        self.release.observe(state);
        self.peaks.observe(state, dt_s);
        self.states.observe(state_index, t_s, state);
    }
}

/// How a task run went, for its record.
pub(crate) struct TaskRun<'a> {
    pub executor: &'a Executor,
    pub measures: &'a Measures,
    pub end: End,
    pub cycles: u64,
    pub max_cycles: u64,
}

/// The judged record of a task run.
pub(crate) fn task_record(
    plan: &Plan,
    criteria: &Criteria,
    config: &TrialConfig,
    index: usize,
    misalignment: Misalignment,
    run: &TaskRun<'_>,
) -> TrialRecord {
    let outcome = run.executor.outcome().cloned();
    let mut subtasks = plan.steps.iter().filter_map(|s| match s {
        Step::Subtask(s) => Some(s.name.clone()),
        Step::Grip { .. } => None,
    });
    let (constraint_force_n, peak_state) = run.measures.states.peak();
    let peak_during = peak_state.and_then(|i| subtasks.nth(i)).unwrap_or_default();
    let mut record = TrialRecord::judged(
        index,
        config.seed.wrapping_add(index as u64),
        misalignment,
        outcome == Some(Outcome::Done),
        outcome.map_or_else(
            || format!("no end within {} cycles", run.max_cycles),
            |o| o.to_string(),
        ),
        run.end.goal_error_mm,
        &run.measures.peaks,
        constraint_force_n,
        run.cycles,
        config.rate_hz,
        criteria,
    );
    record.peak_during = peak_during;
    record.end_mm = run.end.in_goal_frame_mm;
    record.recovery = run.executor.recovery().map(RecoveryRecord::of);
    record
}

/// Runs the plan once in the cell on a workpiece with `misalignment`.
pub fn task_trial(
    plan: &Plan,
    cell: &Cell,
    criteria: &Criteria,
    config: &TrialConfig,
    index: usize,
    misalignment: Misalignment,
) -> TrialRecord {
    let (mut executor, max_cycles) = trial_executor(plan, config.rate_hz);
    let mut robot = cell.robot(misalignment);
    let dt_s = 1.0 / config.rate_hz;
    let mut measures = Measures::new(cell);
    let mut cycles = 0;
    let mut wire = Vec::new();
    while cycles < max_cycles {
        cycles += 1;
        let time_us = (cycles as f64 * dt_s * 1e6).round() as i64;
        let state = robot.step(time_us, dt_s);
        // The subtask running: one contact state each.
        measures.observe(executor.ended.len(), cycles as f64 * dt_s, &state, dt_s);
        state.encode_into(&mut wire);
        executor.receive(channels::ROBOT_STATE, &wire);
        let out = executor.cycle(time_us);
        if let Some(command) = &out.command {
            command.encode_into(&mut wire);
            robot.receive(channels::COMPLIANCE_COMMAND, &wire);
        }
        if out.outcome.is_some() {
            break;
        }
    }
    let run = TaskRun {
        executor: &executor,
        measures: &measures,
        end: cell.end(&robot, &measures.release, &misalignment),
        cycles,
        max_cycles,
    };
    task_record(plan, criteria, config, index, misalignment, &run)
}

/// Runs `trial(index, misalignment)` for trials `0..trials` (trial i on the
/// misalignment of seed `seed + i`) on `threads` threads; `progress` is
/// called once per finished trial. Records come back in trial order.
pub fn run_trials(
    cell: &Cell,
    trials: usize,
    seed: u64,
    threads: usize,
    trial: &(dyn Fn(usize, Misalignment) -> TrialRecord + Sync),
    progress: &(dyn Fn() + Sync),
) -> Vec<TrialRecord> {
    let all: Vec<usize> = (0..trials).collect();
    run_trials_at(cell, &all, seed, threads, trial, progress)
}

/// [`run_trials`] for the trials `indices` only (a shard's): trial i is
/// the same whichever others run beside it.
pub fn run_trials_at(
    cell: &Cell,
    indices: &[usize],
    seed: u64,
    threads: usize,
    trial: &(dyn Fn(usize, Misalignment) -> TrialRecord + Sync),
    progress: &(dyn Fn() + Sync),
) -> Vec<TrialRecord> {
    let infallible = |i, m| Ok::<_, std::convert::Infallible>(trial(i, m));
    match try_run_trials_at(cell, indices, seed, threads, &infallible, progress) {
        Ok(records) => records,
        Err(never) => match never {},
    }
}

/// [`run_trials_at`] with trials that can fail: the first error stops the
/// workers (after the trials they are running) and is returned.
pub fn try_run_trials_at<E: Send>(
    cell: &Cell,
    indices: &[usize],
    seed: u64,
    threads: usize,
    trial: &(dyn Fn(usize, Misalignment) -> Result<TrialRecord, E> + Sync),
    progress: &(dyn Fn() + Sync),
) -> Result<Vec<TrialRecord>, E> {
    let threads = threads.clamp(1, indices.len().max(1));
    let next = std::sync::atomic::AtomicUsize::new(0);
    let failed = std::sync::atomic::AtomicBool::new(false);
    let results: Vec<Result<Vec<TrialRecord>, E>> = std::thread::scope(|scope| {
        let workers: Vec<_> = (0..threads)
            .map(|_| {
                scope.spawn(|| {
                    let mut mine = Vec::new();
                    while !failed.load(std::sync::atomic::Ordering::Relaxed) {
                        let n = next.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
                        let Some(&i) = indices.get(n) else {
                            break;
                        };
                        let m = cell.misalignment(seed.wrapping_add(i as u64));
                        match trial(i, m) {
                            Ok(record) => mine.push(record),
                            Err(e) => {
                                failed.store(true, std::sync::atomic::Ordering::Relaxed);
                                return Err(e);
                            }
                        }
                        progress();
                    }
                    Ok(mine)
                })
            })
            .collect();
        workers
            .into_iter()
            .map(|w| w.join().unwrap_or_else(|e| std::panic::resume_unwind(e)))
            .collect()
    });
    let mut records = Vec::new();
    for r in results {
        records.extend(r?);
    }
    records.sort_by_key(|r| r.index);
    Ok(records)
}
