//! Recovery after a subtask fails: the plan's `on failure` actions (the
//! subtask's own, else the task's), one at a time, in free motion with no
//! nominal force, under the same supervision as the task (LANGUAGE.md, `on
//! failure`). The quantity that failed may stay over its limit while it
//! falls at the start; anything else that goes wrong is a plain safe stop.

use nalgebra::Vector3;
use phd_compiler::plan::{RecoveryAction, RetractPoint};
use std::fmt;

use crate::safety::StopReason;

/// What made a subtask fail.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FailureKind {
    /// The `supervise` force limit.
    OverForce,
    /// The `supervise` speed limit.
    OverSpeed,
    /// No `until` predicate held in time (the subtask timeout).
    GuardTimeout,
    /// The robot state stopped advancing (the watchdog).
    StaleState,
    /// The contact the subtask presses on was lost.
    LostContact,
    /// The tool reached the subtask's `limit distance` from its start with
    /// no `until` predicate met.
    DistanceLimit,
}

impl FailureKind {
    /// The failures a recovery answers; the others (an invalid state, an
    /// interrupt, the workspace wall) are safe stops at once.
    pub fn of(reason: &StopReason) -> Option<FailureKind> {
        match reason {
            StopReason::OverForce { .. } => Some(FailureKind::OverForce),
            StopReason::OverSpeed { .. } => Some(FailureKind::OverSpeed),
            StopReason::StaleState { .. }
            | StopReason::NoState {
                ever_received: true,
                ..
            } => Some(FailureKind::StaleState),
            _ => None,
        }
    }

    pub fn name(self) -> &'static str {
        match self {
            FailureKind::OverForce => "over-force",
            FailureKind::OverSpeed => "over-speed",
            FailureKind::GuardTimeout => "guard timeout",
            FailureKind::StaleState => "stale state",
            FailureKind::LostContact => "lost contact",
            FailureKind::DistanceLimit => "distance limit",
        }
    }
}

/// A subtask's failure, as the recovery reports it.
#[derive(Debug, Clone, PartialEq)]
pub struct Failure {
    pub kind: FailureKind,
    pub step_index: usize,
    pub subtask: String,
    /// The message of the failure (the stop reason's or the timeout's).
    pub message: String,
    pub cycle: u64,
    pub position_mm: Vector3<f64>,
    pub force_n: Vector3<f64>,
}

impl fmt::Display for Failure {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "subtask `{}` failed ({}): {}",
            self.subtask,
            self.kind.name(),
            self.message
        )
    }
}

/// What the recovery did, for the caller's record and the report.
#[derive(Debug, Clone, PartialEq)]
pub struct RecoveryReport {
    pub failure: Failure,
    /// The actions that completed, as `retract 10 mm along [..] at 20 mm/s`.
    pub done: Vec<String>,
    /// None while running or when it finished; the reason of the safe stop
    /// a failure during the recovery became.
    pub stopped: Option<StopReason>,
    /// Whether every action ran (or `stop` ended it).
    pub finished: bool,
    /// The largest measured force magnitude during the recovery, N.
    pub peak_force_n: f64,
    pub start_cycle: u64,
    pub end_cycle: Option<u64>,
}

impl RecoveryReport {
    /// What it did, on one line.
    pub fn summary(&self) -> String {
        match self.done.is_empty() {
            true => "nothing".to_string(),
            false => self.done.join("; "),
        }
    }
}

/// The action being run and its progress.
#[derive(Debug, Clone)]
pub(super) enum Phase {
    /// Before the next action starts.
    Next,
    Moving {
        from_mm: Vector3<f64>,
        to_mm: Vector3<f64>,
        speed_mm_s: f64,
        s_mm: f64,
        start_cycle: u64,
    },
    Grip {
        close: bool,
        start_cycle: u64,
    },
    Wait {
        end_cycle: u64,
    },
}

/// A recovery in progress.
#[derive(Debug, Clone)]
pub(super) struct Recovering {
    pub actions: Vec<RecoveryAction>,
    pub index: usize,
    pub phase: Phase,
    /// Where the failed subtask began (`retract to start`).
    pub subtask_start_mm: Vector3<f64>,
    pub reference_mm: Vector3<f64>,
    /// Until this cycle the run waits for a fresh robot state (the failure
    /// was a stale one) before it moves.
    pub await_state_until: Option<u64>,
    /// The failing quantity's value at the failure (with 5 % for noise)
    /// and the last cycle of the grace: until then, or until it first falls
    /// below its limit, it may stay above the limit but not grow past this.
    pub grace: Option<(f64, u64)>,
    pub report: RecoveryReport,
}

/// One cycle of an action.
pub(super) enum Progress {
    Running,
    /// The action is done.
    Done,
    /// The recovery ends here (`stop`, or the last action done).
    Finished,
    Failed(String),
}

/// Where the next action's retract goes, from `at`.
pub(super) fn retract_target(
    action: &RecoveryAction,
    at: Vector3<f64>,
    subtask_start_mm: Vector3<f64>,
) -> Option<(Vector3<f64>, f64)> {
    match action {
        RecoveryAction::RetractAlong {
            direction,
            distance_mm,
            speed_mm_s,
            ..
        } => Some((at + direction * *distance_mm, *speed_mm_s)),
        RecoveryAction::RetractTo {
            target, speed_mm_s, ..
        } => {
            let to = match target {
                RetractPoint::World { point_mm } => *point_mm,
                RetractPoint::SubtaskStart => subtask_start_mm,
            };
            Some((to, *speed_mm_s))
        }
        _ => None,
    }
}

/// An action as the report writes it.
pub(super) fn describe(action: &RecoveryAction, from: Vector3<f64>, to: Vector3<f64>) -> String {
    let p = |v: Vector3<f64>| format!("[{:.1}, {:.1}, {:.1}] mm", v.x, v.y, v.z);
    match action {
        RecoveryAction::RetractAlong {
            distance_mm,
            direction: d,
            speed_mm_s,
            ..
        } => format!(
            "retracted {distance_mm} mm along [{:.3}, {:.3}, {:.3}] at {speed_mm_s} mm/s, {} to {}",
            d.x,
            d.y,
            d.z,
            p(from),
            p(to)
        ),
        RecoveryAction::RetractTo { speed_mm_s, .. } => {
            format!("retracted at {speed_mm_s} mm/s, {} to {}", p(from), p(to))
        }
        RecoveryAction::Grip { close: true, .. } => "closed the gripper".into(),
        RecoveryAction::Grip { close: false, .. } => "opened the gripper".into(),
        RecoveryAction::Wait { duration_s, .. } => format!("waited {duration_s} s"),
        RecoveryAction::Stop { .. } => "stopped".into(),
    }
}
