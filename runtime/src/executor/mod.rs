//! The executor: runs a checked plan one control cycle at a time. Per
//! subtask a state machine — approach (free motion) or comply (a `comply`
//! block active), wait-for-termination (the motion has ended, a predicate
//! has not yet held), then done or failed — with the `until` predicates and
//! the `supervise` envelope evaluated every cycle on the latest robot state,
//! and a watchdog on that state. It does no I/O: `receive` takes the bytes
//! of a message, `cycle` returns the command and status to publish.

pub mod command;
pub mod motion;
pub mod recovery;
mod recovery_run;
mod status;
pub mod termination;
pub mod two_stage;

use nalgebra::{Rotation3, Vector3};
use phd_compiler::plan::{Motion, Plan, Step, Subtask};

use crate::messages::{
    channels, ComplianceCommand, DecodeError, Message, RobotState, TaskState, TaskStatus,
};
use crate::safety::{
    check_envelope, check_state, Bounds, Reach, StateLimits, StopReason, Watchdog, Workspace,
};
use command::Impedance;
use motion::Trajectory;
use recovery::{FailureKind, Recovering, RecoveryReport};
use termination::{Armed, Measured, VelocityEstimate};
use two_stage::TwoStage;

/// Tuning of the executor; the defaults suit a 1 kHz loop.
#[derive(Debug, Clone)]
pub struct ExecutorConfig {
    pub rate_hz: f64,
    /// A robot state older than this many cycles is a safe stop.
    pub watchdog_cycles: u64,
    /// Cycles the robot gets to send its first state.
    pub startup_cycles: u64,
    /// Stiffness of free motion (no `comply` block), N/mm.
    pub free_stiffness_n_per_mm: f64,
    /// Speed of a subtask without `speed`.
    pub default_speed_mm_s: f64,
    /// A subtask still running after this long has failed.
    pub subtask_timeout_s: f64,
    /// A motion without `until` ends when the tool is this close to its end.
    pub arrive_tolerance_mm: f64,
    pub grip_timeout_s: f64,
    pub velocity_time_constant_s: f64,
    /// Status is published on every change and every this many cycles.
    pub status_every_cycles: u64,
    /// Who this executor is to the robot (the control handshake): the
    /// robot obeys one executor id at a time.
    pub executor_id: i64,
    /// What a plausible robot state may do between two states.
    pub state_limits: StateLimits,
    /// The arm's reach (from its URDF), when known.
    pub reach: Option<Reach>,
    /// The workspace box declared for the run; default: derived from the
    /// plan and the start, grown by `workspace_margin_mm`.
    pub workspace_bounds: Option<Bounds>,
    pub workspace_margin_mm: f64,
    /// A pressing subtask whose force against its press, once at half its
    /// nominal force, falls below `contact_loss_fraction` of it and does
    /// not come back to `contact_regain_fraction` within `contact_loss_s`
    /// has lost its contact (a failure). The band between the two keeps
    /// sensor noise on a free tool from restarting the wait.
    pub contact_loss_fraction: f64,
    pub contact_regain_fraction: f64,
    pub contact_loss_s: f64,
    /// After a stale-state failure the recovery waits this long for a
    /// fresh state before it moves; none by then is a safe stop.
    pub recovery_state_wait_s: f64,
    /// A retract gets its length over its speed plus this long to arrive.
    pub recovery_settle_s: f64,
    /// How long the quantity that failed may stay over its limit (while
    /// not growing) at the start of the recovery.
    pub recovery_grace_s: f64,
}

impl Default for ExecutorConfig {
    fn default() -> Self {
        ExecutorConfig {
            rate_hz: 1000.0,
            watchdog_cycles: 20,
            startup_cycles: 2000,
            free_stiffness_n_per_mm: 2.0,
            default_speed_mm_s: 20.0,
            subtask_timeout_s: 60.0,
            arrive_tolerance_mm: 1.0,
            grip_timeout_s: 5.0,
            velocity_time_constant_s: 0.01,
            status_every_cycles: 10,
            executor_id: 1,
            state_limits: StateLimits::default(),
            reach: None,
            workspace_bounds: None,
            workspace_margin_mm: 50.0,
            contact_loss_fraction: 0.05,
            contact_regain_fraction: 0.2,
            contact_loss_s: 0.2,
            recovery_state_wait_s: 1.0,
            recovery_settle_s: 2.0,
            recovery_grace_s: 0.25,
        }
    }
}

/// How a run ended.
#[derive(Debug, Clone, PartialEq)]
pub enum Outcome {
    Done,
    /// A subtask could not finish (no termination in time, a grip that
    /// never closed).
    Failed(String),
    SafeStop(StopReason),
    /// A subtask failed and its recovery ran to its end: the task still
    /// failed, the arm is where the recovery left it.
    Recovered {
        failure: String,
        did: String,
    },
    /// The robot obeys another executor (`owner`): this one never
    /// commanded it.
    Refused {
        owner: i64,
    },
}

impl std::fmt::Display for Outcome {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Outcome::Done => write!(f, "done"),
            Outcome::Failed(why) => write!(f, "failed: {why}"),
            Outcome::SafeStop(why) => write!(f, "safe stop: {why}"),
            Outcome::Recovered { failure, did } => {
                write!(f, "recovered: {failure}; the recovery {did}")
            }
            Outcome::Refused { owner } => write!(
                f,
                "refused: the robot is controlled by executor {owner}; it was not commanded"
            ),
        }
    }
}

/// A subtask that ended, for the caller's record.
#[derive(Debug, Clone, PartialEq)]
pub struct Ended {
    pub step_index: usize,
    pub name: String,
    /// Which `until` predicate held (None: the motion ended).
    pub predicate: Option<usize>,
    pub cycle: u64,
    pub position_mm: Vector3<f64>,
    pub force_n: Vector3<f64>,
}

/// What to publish after one cycle.
#[derive(Debug, Clone)]
pub struct CycleOutput {
    /// None until the first robot state says where the robot is.
    pub command: Option<ComplianceCommand>,
    pub status: Option<TaskStatus>,
    /// Set on the cycle the run ends (and every cycle after).
    pub outcome: Option<Outcome>,
}

#[derive(Debug, Clone)]
enum Active {
    Subtask {
        trajectory: Trajectory,
        s_mm: f64,
        speed_mm_s: f64,
        two_stage: Option<TwoStage>,
    },
    Grip {
        close: bool,
    },
}

#[derive(Debug, Clone)]
struct Running {
    active: Active,
    start_cycle: u64,
    start_mm: Vector3<f64>,
    state: TaskState,
    reference_mm: Vector3<f64>,
    /// The `until` predicates that may fire, from the first measurement.
    armed: Option<Armed>,
    /// Where this step's references must stay (inside the workspace).
    bounds: Option<Bounds>,
    contact: ContactWatch,
}

/// Whether the pressed contact was felt, and since when it is not.
#[derive(Debug, Clone, Default)]
struct ContactWatch {
    felt: bool,
    low_since: Option<u64>,
}

/// The executor of one plan.
#[derive(Debug)]
pub struct Executor {
    plan: Plan,
    config: ExecutorConfig,
    watchdog: Watchdog,
    velocity: VelocityEstimate,
    latest: Option<RobotState>,
    step_index: usize,
    running: Option<Running>,
    cycle: u64,
    command_sequence: i64,
    status_sequence: i64,
    last_status_key: Option<(usize, TaskState)>,
    gripper_closed: bool,
    impedance: Impedance,
    ignored_malformed: i32,
    ignored_wrong_fingerprint: i32,
    last_ignored: Option<String>,
    stop_requested: bool,
    /// The envelope, fixed by the first valid state.
    workspace: Option<Workspace>,
    /// The first invalid state's fault: a safe stop at the next cycle.
    fault: Option<StopReason>,
    invalid_states: u64,
    /// Another executor the robot says it obeys.
    refused_by: Option<i64>,
    outcome: Option<Outcome>,
    /// The recovery after a failure: running, or how it ended.
    recovering: Option<Recovering>,
    /// Subtasks that ended, in order.
    pub ended: Vec<Ended>,
}

impl Executor {
    pub fn new(plan: Plan, config: ExecutorConfig) -> Self {
        Executor {
            watchdog: Watchdog::new(config.watchdog_cycles, config.startup_cycles),
            velocity: VelocityEstimate::new(config.velocity_time_constant_s),
            impedance: Impedance::free(config.free_stiffness_n_per_mm),
            plan,
            config,
            latest: None,
            step_index: 0,
            running: None,
            cycle: 0,
            command_sequence: 0,
            status_sequence: 0,
            last_status_key: None,
            gripper_closed: false,
            ignored_malformed: 0,
            ignored_wrong_fingerprint: 0,
            last_ignored: None,
            stop_requested: false,
            workspace: None,
            fault: None,
            invalid_states: 0,
            refused_by: None,
            outcome: None,
            recovering: None,
            ended: Vec::new(),
        }
    }

    pub fn plan(&self) -> &Plan {
        &self.plan
    }

    pub fn config(&self) -> &ExecutorConfig {
        &self.config
    }

    pub fn outcome(&self) -> Option<&Outcome> {
        self.outcome.as_ref()
    }

    /// What failed and what the recovery did, once a recovery has begun.
    pub fn recovery(&self) -> Option<&RecoveryReport> {
        self.recovering.as_ref().map(|r| &r.report)
    }

    /// The latest valid robot state.
    pub fn latest_state(&self) -> Option<&RobotState> {
        self.latest.as_ref()
    }

    /// (malformed, wrong fingerprint) messages ignored so far.
    pub fn ignored(&self) -> (i32, i32) {
        (self.ignored_malformed, self.ignored_wrong_fingerprint)
    }

    /// Robot states refused by validation so far.
    pub fn invalid_states(&self) -> u64 {
        self.invalid_states
    }

    /// The workspace envelope (after the first valid state).
    pub fn workspace(&self) -> Option<&Workspace> {
        self.workspace.as_ref()
    }

    /// Asks for a safe stop at the next cycle (Ctrl-C).
    pub fn request_stop(&mut self) {
        self.stop_requested = true;
    }

    /// Takes one received message. Robot states are decoded; a malformed
    /// one or one with the wrong fingerprint is ignored and counted. A
    /// fresh state is validated before use: an invalid one is a fault (a
    /// safe stop holding at the last valid state), never the latest state.
    /// Other channels are not the executor's.
    pub fn receive(&mut self, channel: &str, data: &[u8]) {
        if channel != channels::ROBOT_STATE {
            return;
        }
        match RobotState::decode(data) {
            Ok(state) if !self.watchdog.is_fresh(state.sequence) => {
                self.watchdog.observe(state.sequence);
            }
            Ok(_) if self.fault.is_some() => self.invalid_states += 1,
            Ok(state) => self.take_fresh(state),
            Err(e) => {
                match e {
                    DecodeError::WrongFingerprint { .. } => self.ignored_wrong_fingerprint += 1,
                    _ => self.ignored_malformed += 1,
                }
                self.last_ignored = Some(format!("ignored on {channel}: {e}"));
            }
        }
    }

    fn take_fresh(&mut self, state: RobotState) {
        let workspace = self.workspace.unwrap_or_else(|| Workspace {
            bounds: Some(Workspace::run_bounds(
                &self.plan,
                self.config.workspace_bounds,
                position(&state),
                self.config.workspace_margin_mm,
            )),
            reach: self.config.reach,
        });
        match check_state(
            &state,
            self.latest.as_ref(),
            &workspace,
            &self.config.state_limits,
        ) {
            Ok(()) => {
                self.workspace = Some(workspace);
                self.watchdog.observe(state.sequence);
                self.velocity.update(state.time_us, position(&state));
                self.latest = Some(state);
                if ![0, self.config.executor_id].contains(&state.controller_id) {
                    self.refused_by.get_or_insert(state.controller_id);
                }
            }
            Err(why) => {
                self.invalid_states += 1;
                self.fault = Some(StopReason::InvalidState(why));
            }
        }
    }

    /// One control cycle at `time_us` (the executor's clock).
    pub fn cycle(&mut self, time_us: i64) -> CycleOutput {
        self.cycle += 1;
        if self.outcome.is_none() {
            if let Some(owner) = self.refused_by {
                self.outcome = Some(Outcome::Refused { owner });
            } else if self.recovering.is_some() {
                self.recovery_cycle();
            } else if let Some(reason) = self.check_safety() {
                if !self.recover_from(&reason) {
                    self.outcome = Some(Outcome::SafeStop(reason));
                }
            } else if self.latest.is_some() {
                self.advance();
                self.check_reference();
            }
        }
        let obeyed = !matches!(self.outcome, Some(Outcome::Refused { .. }));
        let command = self.latest.filter(|_| obeyed).map(|state| {
            let recovering = self.recovering.as_ref().map(|r| r.reference_mm);
            let (reference, impedance) = match (&self.outcome, recovering, &self.running) {
                // Stopped: hold where the robot is, push on nothing.
                (Some(_), _, _) | (None, None, None) => {
                    (position(&state), self.impedance.relaxed())
                }
                // Recovering: free motion, no force.
                (None, Some(r), _) => (r, self.impedance.relaxed()),
                (None, None, Some(r)) => (r.reference_mm, self.impedance),
            };
            self.command_sequence += 1;
            let origin = match recovering {
                Some(_) => reference,
                None => self.running.as_ref().map_or(reference, |r| r.start_mm),
            };
            let mut command = command::command(
                time_us,
                self.command_sequence,
                reference,
                origin,
                &impedance,
                self.gripper_closed,
            );
            command.executor_id = self.config.executor_id;
            // The run is over: the robot may take another executor.
            command.release = self.outcome.is_some();
            command
        });
        CycleOutput {
            command,
            status: self.status(time_us),
            outcome: self.outcome.clone(),
        }
    }

    /// The reference of this cycle must stay inside the envelope.
    fn check_reference(&mut self) {
        let (Some(running), Some(workspace)) = (&self.running, &self.workspace) else {
            return;
        };
        let r = running.reference_mm;
        let envelope = if !workspace.admits(&r) {
            workspace.describe()
        } else if running.bounds.is_some_and(|b| !b.contains(&r)) {
            let subtask = Workspace {
                bounds: running.bounds,
                reach: None,
            };
            format!("step's {}", subtask.describe())
        } else {
            return;
        };
        if self.outcome.is_none() {
            self.outcome = Some(Outcome::SafeStop(StopReason::OutsideWorkspace {
                reference_mm: [r.x, r.y, r.z],
                envelope,
            }));
        }
    }

    /// Ends the run in a safe stop from outside the cycle (a panic caught
    /// by the loop): the next commands hold at the last valid state.
    pub fn force_safe_stop(&mut self, reason: StopReason) {
        if self.outcome.is_none() {
            self.outcome = Some(Outcome::SafeStop(reason));
        }
    }

    fn check_safety(&mut self) -> Option<StopReason> {
        if let Some(fault) = self.fault.clone() {
            return Some(fault);
        }
        if self.stop_requested {
            return Some(StopReason::Interrupted);
        }
        if let Some(reason) = self.watchdog.tick() {
            return Some(reason);
        }
        let state = self.latest?;
        let force = Vector3::from(state.wrench.force_n).norm();
        check_envelope(
            &self.plan.supervision,
            force,
            self.velocity.velocity_mm_s().norm(),
        )
    }

    /// Runs the current step for one cycle; starts the next when it ends
    /// (in the same cycle, so no cycle goes without a set-point).
    fn advance(&mut self) {
        let Some(state) = self.latest else { return };
        for _ in 0..=self.plan.steps.len() {
            if self.running.is_none() {
                let Some(step) = self.plan.steps.get(self.step_index) else {
                    self.outcome = Some(Outcome::Done);
                    return;
                };
                self.running = Some(self.start(step.clone(), &state));
            }
            match self.run_step(&state) {
                StepProgress::Running => return,
                StepProgress::Failed(kind, why) => {
                    let recovers = kind.is_some_and(|k| self.begin_recovery(k, why.clone(), None));
                    if !recovers {
                        self.outcome = Some(Outcome::Failed(why));
                    }
                    return;
                }
                StepProgress::Ended(predicate) => {
                    if let Some(Step::Subtask(s)) = self.plan.steps.get(self.step_index) {
                        self.ended.push(Ended {
                            step_index: self.step_index,
                            name: s.name.clone(),
                            predicate,
                            cycle: self.cycle,
                            position_mm: position(&state),
                            force_n: Vector3::from(state.wrench.force_n),
                        });
                    }
                    self.step_index += 1;
                    self.running = None;
                }
            }
        }
    }

    fn start(&mut self, step: Step, state: &RobotState) -> Running {
        let start_mm = position(state);
        let bounds = match &step {
            Step::Subtask(s) => Some(Workspace::subtask_bounds(
                s,
                start_mm,
                self.config.workspace_margin_mm + self.reference_lead_mm(s),
            )),
            Step::Grip { .. } => None,
        };
        let (active, state) = match step {
            Step::Grip { close, .. } => {
                self.gripper_closed = close;
                (Active::Grip { close }, TaskState::WaitTermination)
            }
            Step::Subtask(s) => {
                let impedance = match &s.compliance {
                    Some(c) => Impedance::of(c),
                    None => Impedance::free(self.config.free_stiffness_n_per_mm),
                };
                self.impedance = impedance;
                let trajectory = Trajectory::new(
                    &s.motion,
                    start_mm,
                    &impedance.rotation,
                    !s.until.is_empty(),
                );
                let state = running_state(&s);
                (
                    Active::Subtask {
                        trajectory,
                        s_mm: 0.0,
                        speed_mm_s: s.speed_mm_s.unwrap_or(self.config.default_speed_mm_s),
                        two_stage: TwoStage::of(&s),
                    },
                    state,
                )
            }
        };
        Running {
            active,
            start_cycle: self.cycle,
            start_mm,
            state,
            reference_mm: start_mm,
            armed: None,
            bounds,
            contact: ContactWatch::default(),
        }
    }

    /// How far a compliant subtask's reference may lead the tool: the
    /// robot's law f = K (x_ref − x) + fⁿ puts them |f − fⁿ| / k apart, and
    /// |f| stays below the supervised limit (or, without one, the largest
    /// `until` force, past which the subtask ends).
    fn reference_lead_mm(&self, s: &Subtask) -> f64 {
        let impedance = match &s.compliance {
            Some(c) => Impedance::of(c),
            None => Impedance::free(self.config.free_stiffness_n_per_mm),
        };
        let thresholds = s.until.iter().filter_map(|t| match t {
            phd_compiler::plan::Termination::Force { threshold_n, .. } => Some(threshold_n.abs()),
            _ => None,
        });
        let force_n = self
            .plan
            .supervision
            .max_force_n
            .unwrap_or(0.0)
            .max(thresholds.fold(0.0, f64::max));
        let nominal_n = Vector3::from(impedance.nominal_force_n).norm();
        let k_min = impedance
            .stiffness_n_per_mm
            .iter()
            .fold(f64::INFINITY, |a, &k| a.min(k));
        match k_min > 0.0 {
            true => (force_n + nominal_n) / k_min,
            false => 0.0,
        }
    }

    fn run_step(&mut self, state: &RobotState) -> StepProgress {
        let dt = 1.0 / self.config.rate_hz;
        let Some(running) = self.running.as_mut() else {
            return StepProgress::Running;
        };
        let elapsed_s = (self.cycle - running.start_cycle) as f64 * dt;
        let step = &self.plan.steps[self.step_index];
        match (&mut running.active, step) {
            (Active::Grip { close }, _) => {
                if state.gripper_closed == *close {
                    return StepProgress::Ended(None);
                }
                if elapsed_s > self.config.grip_timeout_s {
                    let verb = if *close { "close" } else { "open" };
                    return StepProgress::Failed(
                        None,
                        format!(
                            "step {}: the gripper did not {verb} within {} s",
                            self.step_index, self.config.grip_timeout_s
                        ),
                    );
                }
            }
            (
                Active::Subtask {
                    trajectory,
                    s_mm,
                    speed_mm_s,
                    two_stage,
                },
                Step::Subtask(subtask),
            ) => {
                let measured = Measured {
                    position_mm: position(state),
                    force_n: Vector3::from(state.wrench.force_n),
                    velocity_mm_s: self.velocity.velocity_mm_s(),
                    start_mm: running.start_mm,
                    elapsed_s,
                };
                let armed = running
                    .armed
                    .get_or_insert_with(|| Armed::at_start(&subtask.until, &measured));
                if let Some(i) = armed.first_firing(&subtask.until, &measured) {
                    return StepProgress::Ended(Some(i));
                }
                if let Some(why) = contact_lost(
                    &mut running.contact,
                    subtask,
                    &measured,
                    self.cycle,
                    &self.config,
                ) {
                    return StepProgress::Failed(Some(FailureKind::LostContact), why);
                }
                if let Some(why) = past_limit(subtask, &measured) {
                    return StepProgress::Failed(Some(FailureKind::DistanceLimit), why);
                }
                // eq. 3.36: past d_start the detected direction replaces
                // the nominal one.
                if let Some(direction) = two_stage
                    .as_mut()
                    .and_then(|t| t.observe(running.start_mm, measured.position_mm))
                {
                    *trajectory = Trajectory::new(
                        &Motion::Along { direction },
                        running.start_mm,
                        &Rotation3::identity(),
                        true,
                    );
                }
                *s_mm += *speed_mm_s * dt;
                let (reference, past_end) = trajectory.at(*s_mm);
                running.reference_mm = reference;
                if past_end && !trajectory.extends() {
                    running.state = TaskState::WaitTermination;
                    let arrived = (measured.position_mm - trajectory.end_mm()).norm()
                        <= self.config.arrive_tolerance_mm;
                    if subtask.until.is_empty() && arrived {
                        return StepProgress::Ended(None);
                    }
                }
                if elapsed_s > self.config.subtask_timeout_s {
                    return StepProgress::Failed(
                        Some(FailureKind::GuardTimeout),
                        format!(
                            "subtask `{}` (line {}): no termination within {} s",
                            subtask.name, subtask.source.line, self.config.subtask_timeout_s
                        ),
                    );
                }
            }
            (Active::Subtask { .. }, Step::Grip { .. }) => {
                return StepProgress::Failed(None, "executor: step and plan disagree".into())
            }
        }
        StepProgress::Running
    }
}

enum StepProgress {
    Running,
    Ended(Option<usize>),
    /// What failed (None: a failure no recovery answers) and why.
    Failed(Option<FailureKind>, String),
}

/// A subtask fails at its `limit distance` from where it started (the
/// measure of the `distance` predicate), its `until` tested first.
fn past_limit(subtask: &Subtask, measured: &Measured) -> Option<String> {
    let limit_mm = subtask.distance_limit_mm?;
    let d_mm = (measured.position_mm - measured.start_mm).norm();
    (d_mm >= limit_mm).then(|| {
        format!(
            "subtask `{}` (line {}): {d_mm:.1} mm from its start, at its limit distance {limit_mm} mm, with no termination",
            subtask.name, subtask.source.line
        )
    })
}

/// A pressing subtask has lost its contact when the force against its
/// press, once at half the nominal force or more, falls below
/// `contact_loss_fraction` of it and stays below `contact_regain_fraction`
/// for `contact_loss_s`. A subtask that ends
/// on the loss of its contact (thesis §5.2) is left to its `until`.
fn contact_lost(
    watch: &mut ContactWatch,
    subtask: &Subtask,
    measured: &Measured,
    cycle: u64,
    config: &ExecutorConfig,
) -> Option<String> {
    let press = subtask.press_direction()?;
    if subtask.until.iter().any(|t| subtask.is_contact_loss(t)) {
        return None;
    }
    let nominal_n = subtask
        .compliance
        .as_ref()
        .and_then(|c| c.nominal_force_n)
        .map_or(0.0, |f| f.norm());
    let pressing_n = measured.force_n.dot(&press);
    if pressing_n >= 0.5 * nominal_n {
        watch.felt = true;
    }
    if !watch.felt || pressing_n >= config.contact_regain_fraction * nominal_n {
        watch.low_since = None;
        return None;
    }
    if watch.low_since.is_none() && pressing_n >= config.contact_loss_fraction * nominal_n {
        return None;
    }
    let since = *watch.low_since.get_or_insert(cycle);
    let low_s = (cycle - since) as f64 / config.rate_hz;
    (low_s >= config.contact_loss_s).then(|| {
        format!(
            "subtask `{}` (line {}): lost its contact: {pressing_n:.2} N against the press, below {:.0} % of its {nominal_n} N for {low_s:.2} s",
            subtask.name,
            subtask.source.line,
            config.contact_regain_fraction * 100.0
        )
    })
}

fn running_state(s: &Subtask) -> TaskState {
    match s.compliance {
        Some(_) => TaskState::Comply,
        None => TaskState::Approach,
    }
}

fn position(state: &RobotState) -> Vector3<f64> {
    Vector3::from(state.pose.position_mm)
}

#[cfg(test)]
mod tests;
