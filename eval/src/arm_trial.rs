//! Trials on an arm behind its own LCM messages (the Drake peer) instead
//! of the simulated robot: the runtime's arm driver and the executor in
//! this process, cycled exactly as `phd run --arm` cycles them
//! ([`arm_cycle`]), the arm stepped once per command over a
//! [`LockStepArm`]. Each trial is judged as [`crate::trial`] judges the
//! simulated robot's: the driver's states (tool pose by forward kinematics,
//! wrench estimated from the arm's external joint torques, as a sensor
//! reports it) go through the same [`Measures`], so the peak constraint
//! force is measured at the world's sensor rate per contact state, and the
//! part's end against the same goal.

use phd_compiler::plan::{Plan, Supervision};
use phd_demo::Misalignment;
use phd_runtime::arm::run::arm_cycle;
use phd_runtime::arm::ArmDriver;
use phd_runtime::messages::{channels, Message};
use phd_runtime::robot::Robot;
use phd_runtime::safety::check_envelope;

use crate::cell::Cell;
use crate::replay::{Replay, ReplayConfig};
use crate::trial::{
    task_record, trial_executor, Criteria, Measures, TaskRun, TrialConfig, TrialRecord,
};

/// An arm that steps when commanded: it answers each command with its
/// next status (and sends one status before the first command).
pub trait LockStepArm {
    /// The arm's next status message.
    fn next_status(&mut self) -> Result<Vec<u8>, ArmLinkError>;
    /// Sends the arm a message of `channel`.
    fn send(&mut self, channel: &str, bytes: &[u8]) -> Result<(), ArmLinkError>;
}

/// The link to the arm failed (not a failed trial: the run is void).
#[derive(Debug, Clone, PartialEq)]
pub struct ArmLinkError(pub String);

impl std::fmt::Display for ArmLinkError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for ArmLinkError {}

/// The arm's next status into the driver; its utime is the cycle's time.
fn next_cycle(driver: &mut ArmDriver, arm: &mut dyn LockStepArm) -> Result<i64, ArmLinkError> {
    let bytes = arm.next_status()?;
    driver.receive(driver.arm().status_channel(), &bytes);
    driver.fresh_utime().ok_or_else(|| {
        ArmLinkError(format!(
            "the arm's status did not decode as {}",
            driver.arm().status_channel()
        ))
    })
}

/// The driver answered the status (a lock-stepped arm waits for that).
fn answered(sent: bool, driver: &ArmDriver) -> Result<(), ArmLinkError> {
    if sent {
        return Ok(());
    }
    Err(ArmLinkError(format!(
        "the driver sent no {} for a fresh status",
        driver.arm().command_channel()
    )))
}

/// Runs the plan once on the arm, whose workpiece has `misalignment`; the
/// control rate is the arm's (one cycle per status, `config.rate_hz`).
#[allow(clippy::too_many_arguments)]
pub fn arm_task_trial(
    plan: &Plan,
    cell: &Cell,
    criteria: &Criteria,
    config: &TrialConfig,
    driver: &mut ArmDriver,
    arm: &mut dyn LockStepArm,
    index: usize,
    misalignment: Misalignment,
) -> Result<TrialRecord, ArmLinkError> {
    let (mut executor, max_cycles) = trial_executor(plan, config.rate_hz);
    let dt_s = 1.0 / config.rate_hz;
    let mut measures = Measures::new(cell);
    let mut last_mm = None;
    let mut cycles = 0;
    while cycles < max_cycles {
        cycles += 1;
        let time_us = next_cycle(driver, arm)?;
        let mut sent = false;
        let cycle = arm_cycle(&mut executor, driver, time_us, dt_s, |channel, bytes| {
            sent = true;
            arm.send(channel, bytes)
        })?;
        answered(sent, driver)?;
        if let Some(state) = &cycle.state {
            measures.observe(executor.ended.len(), cycles as f64 * dt_s, state, dt_s);
            last_mm = Some(state.pose.position_mm);
        }
        if cycle.outcome.is_some() {
            break;
        }
    }
    let part_mm = measures.release.part_mm(last_mm.unwrap_or_default().into());
    let run = TaskRun {
        executor: &executor,
        measures: &measures,
        end: cell.end_at(part_mm, &misalignment),
        cycles,
        max_cycles,
    };
    Ok(task_record(
        plan,
        criteria,
        config,
        index,
        misalignment,
        &run,
    ))
}

/// The replay baseline on the arm: the demonstration's positions as the
/// driver's impedance reference at the replay's stiffness, stopped by
/// `supervision`'s force limit on the driver's estimated force, as
/// [`crate::replay::replay_trial`] plays it on the simulated robot.
#[allow(clippy::too_many_arguments)]
pub fn arm_replay_trial(
    replay: &Replay,
    replay_config: &ReplayConfig,
    supervision: &Supervision,
    cell: &Cell,
    criteria: &Criteria,
    config: &TrialConfig,
    driver: &mut ArmDriver,
    arm: &mut dyn LockStepArm,
    index: usize,
    misalignment: Misalignment,
) -> Result<TrialRecord, ArmLinkError> {
    let force_only = Supervision {
        max_force_n: supervision.max_force_n,
        max_speed_mm_s: None,
        workspace: None,
    };
    let dt_s = 1.0 / config.rate_hz;
    let max_cycles = ((replay.duration_s + replay_config.hold_s) * config.rate_hz).ceil() as u64;
    let mut measures = Measures::new(cell);
    let mut last_mm = None;
    let mut stop = None;
    let mut cycles = 0;
    while cycles < max_cycles {
        cycles += 1;
        let time_us = next_cycle(driver, arm)?;
        let t_s = cycles as f64 * dt_s;
        let command = replay.command(replay_config, cell, cycles, time_us, t_s);
        driver.receive(channels::COMPLIANCE_COMMAND, &command.encode());
        let state = driver.step(time_us, dt_s);
        let mut sent = false;
        for (channel, bytes) in driver.outgoing() {
            sent = true;
            arm.send(channel, &bytes)?;
        }
        answered(sent, driver)?;
        measures.observe(replay.state_at(t_s), t_s, &state, dt_s);
        last_mm = Some(state.pose.position_mm);
        let force_n = nalgebra::Vector3::from(state.wrench.force_n).norm();
        if let Some(reason) = check_envelope(&force_only, force_n, 0.0) {
            stop = Some(reason.to_string());
            break;
        }
        if let Some(fault) = driver.fault() {
            stop = Some(fault.to_string());
            break;
        }
    }
    let part_mm = measures.release.part_mm(last_mm.unwrap_or_default().into());
    let end = cell.end_at(part_mm, &misalignment);
    let outcome = match &stop {
        Some(reason) => format!("safe stop: {reason}"),
        None => "done".to_string(),
    };
    let mut record = TrialRecord::judged(
        index,
        config.seed.wrapping_add(index as u64),
        misalignment,
        stop.is_none(),
        outcome,
        end.goal_error_mm,
        &measures.peaks,
        measures.states.peak().0,
        cycles,
        config.rate_hz,
        criteria,
    );
    record.end_mm = end.in_goal_frame_mm;
    record.time_s = record.time_s.min(replay.duration_s);
    Ok(record)
}
