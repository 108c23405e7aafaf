//! Running a recovery, one control cycle at a time: which failures start
//! one, the supervision it runs under, and each action's progress.

use nalgebra::Vector3;
use phd_compiler::plan::{RecoveryAction, Step};

use super::recovery::*;
use super::{position, Executor, Outcome};
use crate::executor::command::Impedance;
use crate::messages::RobotState;
use crate::safety::{check_envelope, StopReason};

impl Executor {
    /// Starts the recovery for a safety stop that is a failure of the
    /// running subtask (over-force, over-speed, stale state); false when
    /// it is not one or the plan has no recovery for it.
    pub(super) fn recover_from(&mut self, reason: &StopReason) -> bool {
        let Some(kind) = FailureKind::of(reason) else {
            return false;
        };
        let grace = match reason {
            StopReason::OverForce { force_n, .. } => Some(*force_n),
            StopReason::OverSpeed { speed_mm_s, .. } => Some(*speed_mm_s),
            _ => None,
        };
        self.begin_recovery(kind, reason.to_string(), grace)
    }

    /// Starts the recovery of the running subtask; false when the current
    /// step is no subtask or the plan has no recovery for it.
    pub(super) fn begin_recovery(
        &mut self,
        kind: FailureKind,
        message: String,
        grace: Option<f64>,
    ) -> bool {
        let (Some(Step::Subtask(s)), Some(state)) =
            (self.plan.steps.get(self.step_index), self.latest)
        else {
            return false;
        };
        let Some(recovery) = self.plan.recovery_for(s) else {
            return false;
        };
        let here = position(&state);
        let failure = Failure {
            kind,
            step_index: self.step_index,
            subtask: s.name.clone(),
            message,
            cycle: self.cycle,
            position_mm: here,
            force_n: Vector3::from(state.wrench.force_n),
        };
        let rate = self.config.rate_hz;
        let cycles = |s: f64| (s * rate).ceil() as u64;
        self.recovering = Some(Recovering {
            actions: recovery.actions.clone(),
            index: 0,
            phase: Phase::Next,
            subtask_start_mm: self.running.as_ref().map_or(here, |r| r.start_mm),
            reference_mm: here,
            await_state_until: (kind == FailureKind::StaleState)
                .then(|| self.cycle + cycles(self.config.recovery_state_wait_s)),
            grace: grace.map(|g| (g * 1.05, self.cycle + cycles(self.config.recovery_grace_s))),
            report: RecoveryReport {
                peak_force_n: failure.force_n.norm(),
                failure,
                done: Vec::new(),
                stopped: None,
                finished: false,
                start_cycle: self.cycle,
                end_cycle: None,
            },
        });
        self.running = None;
        self.impedance = Impedance::free(self.config.free_stiffness_n_per_mm);
        true
    }

    /// One cycle of the recovery.
    pub(super) fn recovery_cycle(&mut self) {
        // The peak counts the state that may stop the recovery, too.
        if let (Some(state), Some(rec)) = (self.latest, self.recovering.as_mut()) {
            let force = Vector3::from(state.wrench.force_n).norm();
            rec.report.peak_force_n = rec.report.peak_force_n.max(force);
        }
        if let Some(reason) = self.recovery_safety() {
            return self.stop_recovery(reason);
        }
        let Some(state) = self.latest else { return };
        let Some(rec) = self.recovering.as_mut() else {
            return;
        };
        if rec.await_state_until.is_some() {
            return; // holding still until the state is fresh again
        }
        for _ in 0..=rec.actions.len() {
            match self.recovery_step(&state) {
                Progress::Running => break,
                Progress::Done => {}
                Progress::Finished => return self.finish_recovery(),
                Progress::Failed(why) => {
                    return self.stop_recovery(StopReason::RecoveryFailed(why))
                }
            }
        }
        self.check_recovery_reference();
    }

    /// The supervision of a recovery: an invalid state, an interrupt, a
    /// stale state (but while awaiting the first fresh one after a stale
    /// failure) and the `supervise` envelope (but the quantity that failed,
    /// not growing, within the grace) stop it.
    fn recovery_safety(&mut self) -> Option<StopReason> {
        if let Some(fault) = self.fault.clone() {
            return Some(fault);
        }
        if self.stop_requested {
            return Some(StopReason::Interrupted);
        }
        let stale = self.watchdog.tick();
        let latest = self.latest;
        let cycle = self.cycle;
        let rec = self.recovering.as_mut()?;
        match (stale, rec.await_state_until) {
            (Some(_), Some(until)) if cycle <= until => return None,
            (Some(reason), _) => return Some(reason),
            (None, Some(_)) => {
                rec.await_state_until = None;
                if let Some(s) = latest {
                    rec.reference_mm = position(&s);
                }
            }
            (None, None) => {}
        }
        let state = latest?;
        let force = Vector3::from(state.wrench.force_n).norm();
        let Some(over) = check_envelope(
            &self.plan.supervision,
            force,
            self.velocity.velocity_mm_s().norm(),
        ) else {
            rec.grace = None; // fallen below the limit: no more grace
            return None;
        };
        let within_grace = |value: f64| {
            rec.grace
                .is_some_and(|(g, until)| cycle <= until && value <= g)
        };
        let excused = match (&over, rec.report.failure.kind) {
            (StopReason::OverForce { force_n, .. }, FailureKind::OverForce) => {
                within_grace(*force_n)
            }
            (StopReason::OverSpeed { speed_mm_s, .. }, FailureKind::OverSpeed) => {
                within_grace(*speed_mm_s)
            }
            _ => false,
        };
        (!excused).then_some(over)
    }

    /// Runs the current action for one cycle.
    fn recovery_step(&mut self, state: &RobotState) -> Progress {
        let here = position(state);
        let (cycle, rate) = (self.cycle, self.config.rate_hz);
        let (settle_s, grip_timeout_s) =
            (self.config.recovery_settle_s, self.config.grip_timeout_s);
        let arrive_mm = self.config.arrive_tolerance_mm;
        let Some(rec) = self.recovering.as_mut() else {
            return Progress::Finished;
        };
        let Some(action) = rec.actions.get(rec.index).cloned() else {
            return Progress::Finished;
        };
        if let Phase::Next = rec.phase {
            rec.phase = match &action {
                RecoveryAction::Stop { .. } => {
                    rec.report.done.push(describe(&action, here, here));
                    return Progress::Finished;
                }
                RecoveryAction::Grip { close, .. } => {
                    self.gripper_closed = *close;
                    Phase::Grip {
                        close: *close,
                        start_cycle: cycle,
                    }
                }
                RecoveryAction::Wait { duration_s, .. } => Phase::Wait {
                    end_cycle: cycle + (duration_s * rate).ceil() as u64,
                },
                retract => {
                    let (to_mm, speed_mm_s) =
                        retract_target(retract, here, rec.subtask_start_mm).unwrap_or((here, 1.0));
                    rec.reference_mm = here;
                    Phase::Moving {
                        from_mm: here,
                        to_mm,
                        speed_mm_s,
                        s_mm: 0.0,
                        start_cycle: cycle,
                    }
                }
            };
        }
        let elapsed_s = |start: u64| (cycle - start) as f64 / rate;
        let (done, from, to) = match &mut rec.phase {
            Phase::Next => return Progress::Running,
            Phase::Moving {
                from_mm,
                to_mm,
                speed_mm_s,
                s_mm,
                start_cycle,
            } => {
                let length = (*to_mm - *from_mm).norm();
                *s_mm += *speed_mm_s / rate;
                let u = if length > 0.0 {
                    (*s_mm / length).min(1.0)
                } else {
                    1.0
                };
                rec.reference_mm = *from_mm + (*to_mm - *from_mm) * u;
                let arrived = u >= 1.0 && (here - *to_mm).norm() <= arrive_mm;
                let allowed_s = length / *speed_mm_s + settle_s;
                if !arrived && elapsed_s(*start_cycle) > allowed_s {
                    return Progress::Failed(format!(
                        "the retract to [{:.1}, {:.1}, {:.1}] mm did not arrive within {allowed_s:.1} s",
                        to_mm.x, to_mm.y, to_mm.z
                    ));
                }
                (arrived, *from_mm, *to_mm)
            }
            Phase::Grip { close, start_cycle } => {
                if state.gripper_closed != *close && elapsed_s(*start_cycle) > grip_timeout_s {
                    let verb = if *close { "close" } else { "open" };
                    return Progress::Failed(format!(
                        "the gripper did not {verb} within {grip_timeout_s} s"
                    ));
                }
                (state.gripper_closed == *close, here, here)
            }
            Phase::Wait { end_cycle } => (cycle >= *end_cycle, here, here),
        };
        if !done {
            return Progress::Running;
        }
        rec.report.done.push(describe(&action, from, to));
        rec.index += 1;
        rec.phase = Phase::Next;
        match rec.index >= rec.actions.len() {
            true => Progress::Finished,
            false => Progress::Done,
        }
    }

    /// The recovery's reference must stay inside the workspace envelope.
    fn check_recovery_reference(&mut self) {
        let (Some(rec), Some(workspace)) = (&self.recovering, &self.workspace) else {
            return;
        };
        let r = rec.reference_mm;
        if !workspace.admits(&r) {
            let envelope = workspace.describe();
            self.stop_recovery(StopReason::OutsideWorkspace {
                reference_mm: [r.x, r.y, r.z],
                envelope,
            });
        }
    }

    fn finish_recovery(&mut self) {
        let cycle = self.cycle;
        let Some(rec) = self.recovering.as_mut() else {
            return;
        };
        rec.report.finished = true;
        rec.report.end_cycle = Some(cycle);
        self.outcome = Some(Outcome::Recovered {
            failure: rec.report.failure.to_string(),
            did: rec.report.summary(),
        });
    }

    /// A failure during the recovery: a plain safe stop.
    fn stop_recovery(&mut self, reason: StopReason) {
        let cycle = self.cycle;
        let Some(rec) = self.recovering.as_mut() else {
            return;
        };
        rec.report.stopped = Some(reason.clone());
        rec.report.end_cycle = Some(cycle);
        self.outcome = Some(Outcome::SafeStop(StopReason::DuringRecovery {
            failure: rec.report.failure.to_string(),
            reason: Box::new(reason),
        }));
    }
}
