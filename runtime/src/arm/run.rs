//! Executor and arm driver in one process (`phd run --arm`): each cycle the
//! driver answers the arm's newest status with a torque command and hands
//! its state to the executor, whose compliance command the driver follows
//! from the next status on. The `phd` messages go on the bus too, so a run
//! can be recorded and watched like a two-process one.
//!
//! Real time: cycles at the executor's rate on the wall clock (the driver
//! commands nothing in a cycle without a fresh status). Lock-step: one
//! cycle per fresh status, on the arm's clock, for a simulated arm that
//! steps when it is commanded (deterministic runs).

use std::sync::atomic::{AtomicBool, Ordering};
use std::time::{Duration, Instant};

use super::driver::ArmDriver;
use super::limits::ArmFault;
use crate::bus::{Bus, BusError};
use crate::executor::{Executor, Outcome};
use crate::messages::{channels, Message, RobotState};
use crate::node::{drain, utime_now, wait_until, LoopStats};
use crate::robot::Robot;
use crate::safety::StopReason;

/// How cycles are paced.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Pace {
    /// At the executor's rate on the wall clock.
    RealTime,
    /// One cycle per fresh status; no status within `timeout` (within
    /// `startup_timeout` for the first, while the simulator starts) is a
    /// fault.
    LockStep {
        timeout: Duration,
        startup_timeout: Duration,
    },
}

/// How a run on an arm ended.
#[derive(Debug, Clone)]
pub struct ArmRun {
    pub outcome: Outcome,
    pub stats: LoopStats,
    /// Why the driver stopped commanding the arm, if it did.
    pub fault: Option<ArmFault>,
    pub commands: u64,
}

/// What one cycle gave besides the arm's command.
#[derive(Debug, Clone, Default)]
pub struct Cycle {
    /// The state the executor received (None before the arm's first status).
    pub state: Option<RobotState>,
    /// The `phd` messages of the cycle, for the bus: the state, the
    /// executor's command and its status.
    pub messages: Vec<(&'static str, Vec<u8>)>,
    /// The executor's outcome once the run ends.
    pub outcome: Option<Outcome>,
}

/// One cycle at `time_us`, over any transport: the driver's step (its
/// command to the arm goes out through `send_arm` at once, so that a
/// lock-stepped arm steps while the executor cycles), then the executor's
/// cycle on the driver's state, whose command the driver follows from the
/// next status on.
pub fn arm_cycle<E>(
    executor: &mut Executor,
    driver: &mut ArmDriver,
    time_us: i64,
    dt_s: f64,
    mut send_arm: impl FnMut(&'static str, &[u8]) -> Result<(), E>,
) -> Result<Cycle, E> {
    let state = driver.step(time_us, dt_s);
    for (channel, bytes) in driver.outgoing() {
        send_arm(channel, &bytes)?;
    }
    let mut cycle = Cycle::default();
    if driver.has_state() {
        let bytes = state.encode();
        executor.receive(channels::ROBOT_STATE, &bytes);
        cycle.messages.push((channels::ROBOT_STATE, bytes));
        cycle.state = Some(state);
    }
    if let Some(fault) = driver.fault() {
        executor.force_safe_stop(StopReason::ArmFault(fault.to_string()));
    }
    let out = executor.cycle(time_us);
    if let Some(command) = &out.command {
        let bytes = command.encode();
        driver.receive(channels::COMPLIANCE_COMMAND, &bytes);
        cycle.messages.push((channels::COMPLIANCE_COMMAND, bytes));
    }
    if let Some(status) = &out.status {
        cycle
            .messages
            .push((channels::TASK_STATUS, status.encode()));
    }
    cycle.outcome = out.outcome;
    Ok(cycle)
}

/// [`arm_cycle`] on the bus.
fn cycle(
    bus: &mut Bus,
    executor: &mut Executor,
    driver: &mut ArmDriver,
    time_us: i64,
    dt_s: f64,
) -> Result<Option<Outcome>, BusError> {
    let cycle = arm_cycle(executor, driver, time_us, dt_s, |channel, bytes| {
        bus.publish_bytes(channel, bytes)
    })?;
    for (channel, bytes) in &cycle.messages {
        bus.publish_bytes(channel, bytes)?;
    }
    Ok(cycle.outcome)
}

/// Runs the executor on the arm until the run ends (`stop` is a safe stop).
pub fn run_on_arm(
    bus: &mut Bus,
    executor: &mut Executor,
    driver: &mut ArmDriver,
    stop: &AtomicBool,
    pace: Pace,
) -> Result<ArmRun, BusError> {
    let _status = bus.subscribe(driver.arm().status_channel())?;
    let period = Duration::from_secs_f64(1.0 / executor.config().rate_hz);
    let dt_s = period.as_secs_f64();
    let mut stats = LoopStats::default();
    let mut deadline = Instant::now() + period;
    loop {
        let time_us = match pace {
            Pace::RealTime => {
                wait_until(bus, deadline, |c, d| driver.receive(c, d))?;
                drain(bus, |c, d| driver.receive(c, d))?;
                utime_now()
            }
            Pace::LockStep {
                timeout,
                startup_timeout,
            } => {
                let wait = match driver.fresh_utime() {
                    Some(_) => timeout,
                    None => startup_timeout,
                };
                next_status(bus, driver, wait)?
            }
        };
        let woke = Instant::now();
        if stop.load(Ordering::SeqCst) {
            executor.request_stop();
        }
        let outcome = cycle(bus, executor, driver, time_us, dt_s)?;
        match pace {
            Pace::RealTime => deadline = stats.record(deadline, woke, Instant::now(), period),
            // No deadlines in lock-step: the work only.
            Pace::LockStep { .. } => stats.work_us.push(woke.elapsed().as_secs_f64() * 1e6),
        }
        if let Some(outcome) = outcome {
            bus.poll()?;
            return Ok(ArmRun {
                outcome,
                stats,
                fault: driver.fault().cloned(),
                commands: driver.commands,
            });
        }
    }
}

/// Waits for the next fresh status (its utime is the cycle's time); after
/// `timeout` without one the driver's step faults it as stale.
fn next_status(bus: &mut Bus, driver: &mut ArmDriver, timeout: Duration) -> Result<i64, BusError> {
    let deadline = Instant::now() + timeout;
    while !driver.has_fresh_status() {
        let left = deadline.saturating_duration_since(Instant::now());
        if left.is_zero() {
            driver.expire();
            break;
        }
        if let Some(event) = bus.recv_timeout(left)? {
            driver.receive(&event.channel, &event.data);
        }
    }
    Ok(driver.fresh_utime().unwrap_or_else(utime_now))
}
