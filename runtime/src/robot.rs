//! The robot side of the protocol: what the executor commands and what it
//! is told back. A simulated robot (phd-eval's `SimRobot`) and a real arm's
//! driver both implement [`Robot`]; [`crate::node::run_robot`] runs one in
//! real time on a bus. [`CommandGate`] is the robot's half of the control
//! handshake and its command timeout, for every implementation to share.

use crate::messages::{ComplianceCommand, RobotState};

/// A robot that follows compliance commands and reports its state. Like
/// the executor it does no I/O: `receive` takes the bytes of a message,
/// `step` returns the state to publish.
pub trait Robot {
    /// Takes one received message; anything but a compliance command is
    /// ignored.
    fn receive(&mut self, channel: &str, data: &[u8]);
    /// Advances the robot by `dt_s` on the latest command and returns its
    /// state, stamped `time_us`.
    fn step(&mut self, time_us: i64, dt_s: f64) -> RobotState;
    /// Commands received that could not be decoded.
    fn ignored(&self) -> u32 {
        0
    }
    /// Channels to hear beyond the compliance command (a real arm's status).
    fn inputs(&self) -> Vec<&'static str> {
        Vec::new()
    }
    /// What to publish after a step besides the state (a real arm's command).
    fn outgoing(&mut self) -> Vec<(&'static str, Vec<u8>)> {
        Vec::new()
    }
    /// False while the robot does not know its state (a driver before the
    /// arm's first status): the state `step` returns is then not published.
    fn has_state(&self) -> bool {
        true
    }
    /// The executor this robot obeys or last obeyed (None: none yet); only
    /// that executor's task status ends `run_robot(.., until_task_ends)`.
    fn controller(&self) -> Option<i64> {
        None
    }
}

#[derive(Debug, Clone, Copy, PartialEq)]
struct Lease {
    executor_id: i64,
    last_sequence: i64,
    last_time_us: i64,
}

/// Which commands a robot obeys: one executor id at a time (the first to
/// command a free robot), with sequence numbers scoped to that lease, until
/// it releases or falls silent for `timeout_us`; then the robot holds where
/// it is with no force ([`CommandGate::command`] is None) and the next
/// executor may take it. A stale or spoofed sequence cannot lock the robot:
/// a command must advance the sequence by at most `max_sequence_step`, and
/// a lease that obeys nothing lapses.
#[derive(Debug, Clone)]
pub struct CommandGate {
    pub timeout_us: i64,
    pub max_sequence_step: i64,
    lease: Option<Lease>,
    last_controller: Option<i64>,
    command: Option<ComplianceCommand>,
    now_us: i64,
    /// Commands from an executor other than the lease holder.
    pub refused: u64,
    /// Commands of the lease holder whose sequence did not advance
    /// plausibly.
    pub out_of_sequence: u64,
    /// Commands with a value that is not finite.
    pub not_finite: u64,
}

impl CommandGate {
    pub fn new(timeout_us: i64) -> Self {
        CommandGate {
            timeout_us,
            max_sequence_step: 1000,
            lease: None,
            last_controller: None,
            command: None,
            now_us: 0,
            refused: 0,
            out_of_sequence: 0,
            not_finite: 0,
        }
    }

    /// Offers one decoded command; true when it is obeyed.
    pub fn offer(&mut self, c: ComplianceCommand) -> bool {
        if !finite(&c) {
            self.not_finite += 1;
            return false;
        }
        if let Some(lease) = self.lease {
            if lease.executor_id != c.executor_id {
                self.refused += 1;
                return false;
            }
            let step = c.sequence.saturating_sub(lease.last_sequence);
            if step <= 0 || step > self.max_sequence_step {
                self.out_of_sequence += 1;
                return false;
            }
        }
        self.last_controller = Some(c.executor_id);
        if c.release {
            self.lease = None;
            self.command = None;
        } else {
            self.lease = Some(Lease {
                executor_id: c.executor_id,
                last_sequence: c.sequence,
                last_time_us: self.now_us,
            });
            self.command = Some(c);
        }
        true
    }

    /// Advances the robot's clock: a lease silent for longer than the
    /// timeout lapses (zero-force hold).
    pub fn tick(&mut self, now_us: i64) {
        self.now_us = now_us;
        if let Some(lease) = self.lease {
            if now_us.saturating_sub(lease.last_time_us) > self.timeout_us {
                self.lease = None;
                self.command = None;
            }
        }
    }

    /// The command to follow; None: hold where the robot is, no force.
    pub fn command(&self) -> Option<&ComplianceCommand> {
        self.command.as_ref()
    }

    /// The executor id the robot obeys now (0: none), for `robot_state_t`.
    pub fn controller_id(&self) -> i64 {
        self.lease.map_or(0, |l| l.executor_id)
    }

    /// The executor obeyed now or last.
    pub fn last_controller(&self) -> Option<i64> {
        self.last_controller
    }
}

fn finite(c: &ComplianceCommand) -> bool {
    [
        &c.reference.position_mm[..],
        &c.reference.orientation_wxyz,
        &c.frame_pose.position_mm,
        &c.frame_pose.orientation_wxyz,
        &c.stiffness_n_per_mm,
        &c.rotational_stiffness_n_mm_per_rad,
        &c.damping_n_s_per_mm,
        &c.nominal_force_n,
    ]
    .iter()
    .all(|v| v.iter().all(|x| x.is_finite()))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn from(executor_id: i64, sequence: i64) -> ComplianceCommand {
        ComplianceCommand {
            executor_id,
            sequence,
            ..ComplianceCommand::default()
        }
    }

    #[test]
    fn one_executor_at_a_time_and_a_spoofed_sequence_does_not_lock_it_out() {
        let mut g = CommandGate::new(50_000);
        g.tick(0);
        assert!(g.offer(from(7, 1)));
        assert_eq!(g.controller_id(), 7);
        // A second executor is refused while 7 holds the lease.
        assert!(!g.offer(from(9, 100)));
        assert_eq!(g.refused, 1);
        // INT64_MAX under 7's id is not a plausible next sequence.
        assert!(!g.offer(from(7, i64::MAX)));
        let mut nan = from(7, 2);
        nan.reference.position_mm[0] = f64::NAN;
        assert!(!g.offer(nan));
        assert!(g.offer(from(7, 2)));
        // 50 ms of silence: the lease lapses, the robot holds, 9 may take it.
        g.tick(50_000);
        assert!(g.command().is_some());
        g.tick(50_001);
        assert_eq!((g.command(), g.controller_id()), (None, 0));
        assert!(g.offer(from(9, 5)));
        assert_eq!(g.controller_id(), 9);
        // A release hands the robot back at once.
        let mut last = from(9, 6);
        last.release = true;
        assert!(g.offer(last));
        assert_eq!((g.command(), g.controller_id()), (None, 0));
        assert_eq!(g.last_controller(), Some(9));
    }
}
