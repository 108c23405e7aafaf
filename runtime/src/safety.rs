//! Safety supervision of a run: the plan's `supervise` envelope (force and
//! speed limits), the workspace envelope (`workspace`), the validation of
//! every robot state (`state`) and the watchdog on robot state. Any
//! violation is a safe stop with a reason; `supervise` never ends a subtask
//! normally (DESIGN.md, as ABB RAPID separates FCSupv* from FCCond*).

pub mod state;
pub mod workspace;

use std::fmt;

pub use state::{check_state, InvalidState, StateLimits};
pub use workspace::{Bounds, Reach, Workspace};

use phd_compiler::plan::Supervision;

/// Why a run stopped before the plan was done.
#[derive(Debug, Clone, PartialEq)]
pub enum StopReason {
    /// No valid robot state for `cycles` control cycles (none ever, or the
    /// robot node stopped publishing).
    NoState { cycles: u64, ever_received: bool },
    /// Robot states keep arriving but their sequence number does not
    /// advance: the robot is publishing an old state.
    StaleState { cycles: u64, sequence: i64 },
    /// The measured force magnitude exceeded the `supervise` limit.
    OverForce { force_n: f64, limit_n: f64 },
    /// The measured tool speed exceeded the `supervise` limit.
    OverSpeed { speed_mm_s: f64, limit_mm_s: f64 },
    /// Ctrl-C or another stop request from outside.
    Interrupted,
    /// A robot state failed validation; the hold is at the last valid one.
    InvalidState(InvalidState),
    /// The next reference would leave the workspace envelope.
    OutsideWorkspace {
        reference_mm: [f64; 3],
        envelope: String,
    },
    /// The control loop panicked; the hold was sent from the last valid state.
    Panicked(String),
    /// A real arm's driver stopped commanding it (a joint over its speed
    /// limit, a stale status: `arm::ArmFault`).
    ArmFault(String),
    /// A recovery action could not finish (a retract that never arrived,
    /// a gripper that never moved).
    RecoveryFailed(String),
    /// Something went wrong while recovering from `failure`: the recovery
    /// ended in a plain safe stop.
    DuringRecovery {
        failure: String,
        reason: Box<StopReason>,
    },
}

impl fmt::Display for StopReason {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            StopReason::NoState {
                cycles,
                ever_received: true,
            } => write!(
                f,
                "watchdog: no robot state for {cycles} cycles (robot node stopped?)"
            ),
            StopReason::NoState {
                cycles,
                ever_received: false,
            } => write!(
                f,
                "watchdog: no valid robot state received in {cycles} cycles"
            ),
            StopReason::StaleState { cycles, sequence } => write!(
                f,
                "watchdog: robot state stale for {cycles} cycles (sequence stuck at {sequence})"
            ),
            StopReason::OverForce { force_n, limit_n } => write!(
                f,
                "over-force: |f| = {force_n:.2} N exceeds the supervised {limit_n} N"
            ),
            StopReason::OverSpeed {
                speed_mm_s,
                limit_mm_s,
            } => write!(
                f,
                "over-speed: {speed_mm_s:.1} mm/s exceeds the supervised {limit_mm_s} mm/s"
            ),
            StopReason::Interrupted => write!(f, "interrupted (SIGINT, SIGTERM or SIGHUP)"),
            StopReason::InvalidState(why) => write!(f, "invalid robot state: {why}"),
            StopReason::OutsideWorkspace {
                reference_mm: p,
                envelope,
            } => write!(
                f,
                "workspace: the reference [{:.1}, {:.1}, {:.1}] mm would leave the {envelope}",
                p[0], p[1], p[2]
            ),
            StopReason::Panicked(why) => write!(f, "the control loop panicked: {why}"),
            StopReason::ArmFault(why) => write!(f, "the arm's driver stopped: {why}"),
            StopReason::RecoveryFailed(why) => write!(f, "recovery action failed: {why}"),
            StopReason::DuringRecovery { failure, reason } => {
                write!(f, "{reason}, during the recovery after {failure}")
            }
        }
    }
}

/// Counts cycles since the last fresh robot state: a state is fresh when
/// its sequence number is above every one seen before.
#[derive(Debug, Clone)]
pub struct Watchdog {
    /// States older than this many cycles stop the run.
    pub limit_cycles: u64,
    /// Before the first state the robot gets this long to come up.
    pub startup_cycles: u64,
    last_sequence: Option<i64>,
    cycles_since_fresh: u64,
    /// States that arrived since the last fresh one but repeated a sequence.
    repeats_since_fresh: u64,
}

impl Watchdog {
    pub fn new(limit_cycles: u64, startup_cycles: u64) -> Self {
        Watchdog {
            limit_cycles,
            startup_cycles,
            last_sequence: None,
            cycles_since_fresh: 0,
            repeats_since_fresh: 0,
        }
    }

    /// Whether a state with this sequence would be fresh.
    pub fn is_fresh(&self, sequence: i64) -> bool {
        self.last_sequence.is_none_or(|last| sequence > last)
    }

    /// Notes a decoded state's sequence number; true when it is fresh.
    pub fn observe(&mut self, sequence: i64) -> bool {
        if self.last_sequence.is_some_and(|last| sequence <= last) {
            self.repeats_since_fresh += 1;
            return false;
        }
        self.last_sequence = Some(sequence);
        self.cycles_since_fresh = 0;
        self.repeats_since_fresh = 0;
        true
    }

    /// Advances one control cycle; the reason to stop if the state is too old.
    pub fn tick(&mut self) -> Option<StopReason> {
        // Age of the newest state: 0 in the cycle it arrived.
        let age = self.cycles_since_fresh;
        self.cycles_since_fresh += 1;
        let limit = match self.last_sequence {
            None => self.startup_cycles,
            Some(_) => self.limit_cycles,
        };
        if age <= limit {
            return None;
        }
        Some(match self.last_sequence {
            Some(sequence) if self.repeats_since_fresh > 0 => StopReason::StaleState {
                cycles: age,
                sequence,
            },
            last => StopReason::NoState {
                cycles: age,
                ever_received: last.is_some(),
            },
        })
    }
}

/// Checks the `supervise` envelope against measured force and speed.
pub fn check_envelope(
    supervision: &Supervision,
    force_n: f64,
    speed_mm_s: f64,
) -> Option<StopReason> {
    if let Some(limit_n) = supervision.max_force_n {
        if force_n.is_nan() || force_n >= limit_n {
            return Some(StopReason::OverForce { force_n, limit_n });
        }
    }
    if let Some(limit_mm_s) = supervision.max_speed_mm_s {
        if speed_mm_s.is_nan() || speed_mm_s >= limit_mm_s {
            return Some(StopReason::OverSpeed {
                speed_mm_s,
                limit_mm_s,
            });
        }
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn watchdog_fires_one_cycle_after_its_limit_and_names_the_cause() {
        let mut w = Watchdog::new(3, 10);
        // Startup: ages 0..=10 are within the grace, age 11 stops.
        for _ in 0..=10 {
            assert_eq!(w.tick(), None);
        }
        assert!(matches!(
            w.tick(),
            Some(StopReason::NoState {
                cycles: 11,
                ever_received: false
            })
        ));
        let mut w = Watchdog::new(3, 10);
        assert!(w.observe(5));
        for _ in 0..=3 {
            assert_eq!(w.tick(), None);
        }
        assert!(matches!(
            w.tick(),
            Some(StopReason::NoState {
                ever_received: true,
                ..
            })
        ));
        // A repeated sequence is not fresh, and the reason says so.
        let mut w = Watchdog::new(2, 10);
        assert!(w.observe(7));
        assert!(!w.observe(7));
        assert!(!w.observe(6));
        for _ in 0..=2 {
            w.tick();
        }
        assert_eq!(
            w.tick(),
            Some(StopReason::StaleState {
                cycles: 3,
                sequence: 7
            })
        );
    }

    #[test]
    fn envelope_limits_are_strict_like_the_script_says() {
        let s = Supervision {
            max_force_n: Some(16.0),
            max_speed_mm_s: Some(150.0),
        };
        // `force < 16 N`: 15.99 is inside, 16 is not.
        assert_eq!(check_envelope(&s, 15.99, 149.0), None);
        assert!(matches!(
            check_envelope(&s, 16.0, 0.0),
            Some(StopReason::OverForce { .. })
        ));
        assert!(matches!(
            check_envelope(&s, 1.0, 150.0),
            Some(StopReason::OverSpeed { .. })
        ));
        assert!(check_envelope(&s, f64::NAN, 0.0).is_some());
        assert_eq!(check_envelope(&Supervision::default(), 1e9, 1e9), None);
    }
}
