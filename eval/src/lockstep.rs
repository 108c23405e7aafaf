//! Executor and robot in lock-step on one shared bus with a simulated
//! clock (memq is one queue per LCM instance, so both nodes share it in one
//! thread): deterministic runs for tests and `phd demo`, recorded like a
//! real one.

use phd_runtime::bus::{Bus, BusError};
use phd_runtime::executor::{Executor, Outcome};
use phd_runtime::messages::{channels, RobotState, TaskStatus};
use phd_runtime::node::drain;
use phd_runtime::robot::Robot;

/// What the lock-step harness does with the robot's state this cycle (the
/// fault tests use it to play a broken robot).
#[derive(Debug, Clone)]
pub enum Tamper {
    Publish,
    /// Publish this state instead.
    Replace(RobotState),
    /// Publish these bytes instead.
    Bytes(Vec<u8>),
    /// Publish nothing.
    Drop,
}

/// How a lock-step run went.
#[derive(Debug, Clone)]
pub struct LockstepReport {
    pub outcome: Option<Outcome>,
    pub cycles: u64,
    /// Every status the executor published.
    pub statuses: Vec<TaskStatus>,
}

/// Runs executor and robot alternately on one bus, at the executor's rate
/// on a simulated clock, until the run ends or `max_cycles`. The bus
/// carries every message (so [`Bus::record`] logs the run).
pub fn run_lockstep<R: Robot>(
    bus: &mut Bus,
    executor: &mut Executor,
    robot: &mut R,
    max_cycles: u64,
    mut tamper: impl FnMut(u64, &RobotState) -> Tamper,
) -> Result<LockstepReport, BusError> {
    let _state = bus.subscribe(channels::ROBOT_STATE)?;
    let _command = bus.subscribe(channels::COMPLIANCE_COMMAND)?;
    let dt_s = 1.0 / executor.config().rate_hz;
    let mut statuses = Vec::new();
    let mut cycles = 0;
    while cycles < max_cycles {
        cycles += 1;
        let time_us = (cycles as f64 * dt_s * 1e6).round() as i64;
        let state = robot.step(time_us, dt_s);
        match tamper(cycles, &state) {
            Tamper::Publish => bus.publish(channels::ROBOT_STATE, &state)?,
            Tamper::Replace(other) => bus.publish(channels::ROBOT_STATE, &other)?,
            Tamper::Bytes(bytes) => bus.publish_bytes(channels::ROBOT_STATE, &bytes)?,
            Tamper::Drop => {}
        }
        drain(bus, |c, d| {
            executor.receive(c, d);
            robot.receive(c, d);
        })?;
        let out = executor.cycle(time_us);
        if let Some(command) = &out.command {
            bus.publish(channels::COMPLIANCE_COMMAND, command)?;
        }
        if let Some(status) = out.status {
            bus.publish(channels::TASK_STATUS, &status)?;
            statuses.push(status);
        }
        drain(bus, |c, d| {
            executor.receive(c, d);
            robot.receive(c, d);
        })?;
        if out.outcome.is_some() {
            break;
        }
    }
    Ok(LockstepReport {
        outcome: executor.outcome().cloned(),
        cycles,
        statuses,
    })
}
