//! Running the executor and a robot on a bus in real time, one bus per node
//! (`phd run`, `phd sim-robot`, across processes over udpm). The lock-step
//! loop with a simulated clock lives in phd-eval.

use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;
use std::time::{Duration, Instant, SystemTime, UNIX_EPOCH};

use crate::bus::{Bus, BusError};
use crate::executor::{Executor, Outcome};
use crate::messages::{channels, ComplianceCommand, Message, TaskState, TaskStatus};
use crate::robot::Robot;
use crate::safety::StopReason;

/// A flag set by SIGINT (Ctrl-C), SIGTERM or SIGHUP. Installing a second
/// handler in one process fails; the error says so.
pub fn stop_on_ctrl_c() -> Result<Arc<AtomicBool>, String> {
    let flag = Arc::new(AtomicBool::new(false));
    let set = Arc::clone(&flag);
    ctrlc::set_handler(move || set.store(true, Ordering::SeqCst))
        .map_err(|e| format!("cannot install the Ctrl-C handler: {e}"))?;
    Ok(flag)
}

/// LCM's utime: microseconds since the Unix epoch.
pub fn utime_now() -> i64 {
    SystemTime::now()
        .duration_since(UNIX_EPOCH)
        .map_or(0, |d| d.as_micros() as i64)
}

/// Hands every queued message to `take`.
pub fn drain(bus: &mut Bus, mut take: impl FnMut(&str, &[u8])) -> Result<(), BusError> {
    bus.poll()?;
    while let Some(event) = bus.try_recv() {
        take(&event.channel, &event.data);
    }
    Ok(())
}

/// Timing of a real-time loop, µs.
#[derive(Debug, Clone, Default)]
pub struct LoopStats {
    /// Per cycle: from waking to the command published.
    pub work_us: Vec<f64>,
    /// Per cycle: how late the cycle woke after its deadline.
    pub lateness_us: Vec<f64>,
    /// Cycles that ended after the next cycle's deadline.
    pub missed_deadlines: u64,
    /// Cycle slots skipped to catch up after an overrun.
    pub skipped_cycles: u64,
}

impl LoopStats {
    /// Records one cycle; returns the next deadline (slots already past
    /// are skipped rather than run in a burst).
    pub(crate) fn record(
        &mut self,
        deadline: Instant,
        woke: Instant,
        done: Instant,
        period: Duration,
    ) -> Instant {
        self.work_us.push((done - woke).as_secs_f64() * 1e6);
        self.lateness_us.push((woke - deadline).as_secs_f64() * 1e6);
        let mut next = deadline + period;
        if done > next {
            self.missed_deadlines += 1;
        }
        while next + period < done {
            next += period;
            self.skipped_cycles += 1;
        }
        next
    }
}

/// Sleeps until `deadline`: the OS sleep overshoots by tens of µs, so the
/// last stretch is spent polling the bus (which also keeps it drained).
pub(crate) fn wait_until(
    bus: &mut Bus,
    deadline: Instant,
    mut take: impl FnMut(&str, &[u8]),
) -> Result<(), BusError> {
    const SPIN: Duration = Duration::from_micros(200);
    let now = Instant::now();
    if deadline > now + SPIN {
        std::thread::sleep(deadline - now - SPIN);
    }
    while Instant::now() < deadline {
        drain(bus, &mut take)?;
        std::hint::spin_loop();
    }
    Ok(())
}

/// Runs the executor in real time at its rate until the run ends or `stop`
/// is set (then it stops safely: one last cycle publishes a hold command
/// and the final status). A panic in a cycle is a safe stop too: the loop
/// catches it and runs the stopping cycle on the last valid state.
pub fn run_executor(
    bus: &mut Bus,
    executor: &mut Executor,
    stop: &AtomicBool,
) -> Result<(Outcome, LoopStats), BusError> {
    let _state = bus.subscribe(channels::ROBOT_STATE)?;
    let period = Duration::from_secs_f64(1.0 / executor.config().rate_hz);
    let mut stats = LoopStats::default();
    let mut deadline = Instant::now() + period;
    loop {
        wait_until(bus, deadline, |c, d| executor.receive(c, d))?;
        let woke = Instant::now();
        drain(bus, |c, d| executor.receive(c, d))?;
        if stop.load(Ordering::SeqCst) {
            executor.request_stop();
        }
        let now = utime_now();
        let out = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| executor.cycle(now)))
            .unwrap_or_else(|panic| {
                executor.force_safe_stop(StopReason::Panicked(panic_message(&*panic)));
                executor.cycle(now)
            });
        if let Some(command) = &out.command {
            bus.publish(channels::COMPLIANCE_COMMAND, command)?;
        }
        if let Some(status) = &out.status {
            bus.publish(channels::TASK_STATUS, status)?;
        }
        let done = Instant::now();
        let this = deadline;
        deadline = stats.record(this, woke, done, period);
        if let Some(outcome) = out.outcome {
            // The final status again, for subscribers on a lossy transport.
            if let Some(status) = &out.status {
                for _ in 0..3 {
                    bus.publish(channels::TASK_STATUS, status)?;
                }
            }
            flush_final(bus, out.command.as_ref(), out.status.as_ref())?;
            return Ok((outcome, stats));
        }
    }
}

fn panic_message(panic: &(dyn std::any::Any + Send)) -> String {
    panic
        .downcast_ref::<&str>()
        .map(|s| s.to_string())
        .or_else(|| panic.downcast_ref::<String>().cloned())
        .unwrap_or_else(|| "(no message)".into())
}

/// Handles the bus until the final command and status have come back on it
/// (udpm and memq loop a node's own messages back; a recording writes what
/// comes back), or 250 ms pass: the recorded log then ends with them.
fn flush_final(
    bus: &mut Bus,
    command: Option<&ComplianceCommand>,
    status: Option<&TaskStatus>,
) -> Result<(), BusError> {
    let _own = bus.subscribe(&format!(
        "{}|{}",
        channels::COMPLIANCE_COMMAND,
        channels::TASK_STATUS
    ))?;
    let mut command_back = command.is_none();
    let mut status_back = status.is_none();
    let deadline = Instant::now() + Duration::from_millis(250);
    while !(command_back && status_back) && Instant::now() < deadline {
        bus.handle_timeout(Duration::from_millis(10))?;
        while let Some(event) = bus.try_recv() {
            let data = &event.data[..];
            if event.channel == channels::COMPLIANCE_COMMAND {
                let back = ComplianceCommand::decode(data).ok();
                command_back |= back.as_ref() == command;
            } else if event.channel == channels::TASK_STATUS {
                let back = TaskStatus::decode(data).ok();
                status_back |= back.as_ref() == status;
            }
        }
    }
    Ok(())
}

/// Whether `status` ends the task of a robot that obeys (or last obeyed)
/// `controller`: only the end of that executor's task counts, so another
/// executor's (or a forged) DONE does not stop the robot node.
pub fn ends_the_task(controller: Option<i64>, status: &TaskStatus) -> bool {
    controller == Some(status.executor_id)
        && matches!(
            status.state,
            TaskState::Done | TaskState::Failed | TaskState::SafeStop
        )
}

/// Runs a robot in real time at `rate_hz` until `stop` is set,
/// `max_duration` passes, or (with `until_task_ends`) a task status says the
/// run ended. Returns its timing (one entry per state published).
pub fn run_robot<R: Robot>(
    bus: &mut Bus,
    robot: &mut R,
    rate_hz: f64,
    stop: &AtomicBool,
    max_duration: Duration,
    until_task_ends: bool,
) -> Result<LoopStats, BusError> {
    let _command = bus.subscribe(channels::COMPLIANCE_COMMAND)?;
    let _status = bus.subscribe(channels::TASK_STATUS)?;
    let mut _inputs = Vec::new();
    for channel in robot.inputs() {
        _inputs.push(bus.subscribe(channel)?);
    }
    let period = Duration::from_secs_f64(1.0 / rate_hz);
    let dt_s = period.as_secs_f64();
    let start = Instant::now();
    let ended = std::cell::Cell::new(false);
    let take = |robot: &mut R, c: &str, d: &[u8]| {
        if c == channels::TASK_STATUS {
            if let Ok(s) = TaskStatus::decode(d) {
                ended.set(ended.get() | ends_the_task(robot.controller(), &s));
            }
        } else {
            robot.receive(c, d);
        }
    };
    let mut stats = LoopStats::default();
    let mut deadline = start + period;
    while !stop.load(Ordering::SeqCst) && start.elapsed() < max_duration {
        wait_until(bus, deadline, |c, d| take(robot, c, d))?;
        let woke = Instant::now();
        drain(bus, |c, d| take(robot, c, d))?;
        if until_task_ends && ended.get() {
            break;
        }
        let state = robot.step(utime_now(), dt_s);
        for (channel, bytes) in robot.outgoing() {
            bus.publish_bytes(channel, &bytes)?;
        }
        if robot.has_state() {
            bus.publish(channels::ROBOT_STATE, &state)?;
        }
        deadline = stats.record(deadline, woke, Instant::now(), period);
    }
    Ok(stats)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn only_the_obeyed_executors_end_of_task_ends_the_robot_node() {
        let done = |executor_id| TaskStatus {
            state: TaskState::Done,
            executor_id,
            ..TaskStatus::default()
        };
        assert!(ends_the_task(Some(7), &done(7)));
        assert!(!ends_the_task(Some(7), &done(8)));
        // Before any executor commanded it, no status ends it.
        assert!(!ends_the_task(None, &done(0)));
        let running = TaskStatus {
            state: TaskState::Comply,
            executor_id: 7,
            ..TaskStatus::default()
        };
        assert!(!ends_the_task(Some(7), &running));
    }
}
