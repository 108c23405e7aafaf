//! `on failure { … }` on the Movemaster. The controller senses no force,
//! so the one failure it can see is a guarded move that runs out before
//! its event (the `GT` after the steps); that jump goes to the failed
//! subtask's recovery (its own, else the task's), which runs its actions
//! and ends at `ED`. Retracts are the same steps as any relative move
//! (`DW`, as loops when the profile says so) at the retract's speed level;
//! `retract to start` goes back (`MS`) to a position the subtask stored
//! with `HE` as it began (H: the Python client sends `HE n`); `wait` is
//! `TI` (U); `stop` ends the block.

use super::command::{Command, Hand};
use super::lower::{Label, Lowering, Op, Origin};
use phd_compiler::plan::{Plan, Recovery, RecoveryAction, RetractPoint, Source};

/// A recovery block to write once a jump needs it: for one recovery and
/// one hand state (a shared task-level block runs after subtasks that hold
/// the part and after ones that do not; `MS` states the hand).
#[derive(Debug, Clone)]
pub(super) struct Pending {
    pub recovery: Recovery,
    pub hand: Hand,
    pub label: Label,
}

/// Whether any recovery of the plan goes back to where its subtask began.
pub(super) fn returns_to_start(plan: &Plan) -> bool {
    let subtasks = plan.steps.iter().filter_map(|s| match s {
        phd_compiler::plan::Step::Subtask(t) => t.recovery.as_ref(),
        _ => None,
    });
    subtasks.chain(plan.recovery.as_ref()).any(|r| {
        r.actions.iter().any(|a| {
            matches!(
                a,
                RecoveryAction::RetractTo {
                    target: RetractPoint::SubtaskStart,
                    ..
                }
            )
        })
    })
}

impl Lowering<'_> {
    /// The label a failure of the current subtask jumps to.
    pub(super) fn failure_label(&mut self) -> Label {
        let Some(r) = self.recovery.clone() else {
            self.fail_used = true;
            return self.fail;
        };
        let hand = self.hand;
        if let Some(p) = self
            .pending
            .iter()
            .find(|p| p.recovery.source.start == r.source.start && p.hand == hand)
        {
            return p.label;
        }
        let label = self.label();
        self.pending.push(Pending {
            recovery: r,
            hand,
            label,
        });
        label
    }

    /// Writes every recovery block a failure jumps to, each ending at `ED`.
    pub(super) fn recovery_blocks(&mut self, script_name: &str) {
        let mut i = 0;
        while i < self.pending.len() {
            let p = self.pending[i].clone();
            self.ops.push(Op::Comment(format!(
                "failure: recovery ({script_name}:{})",
                p.recovery.source.line
            )));
            self.ops.push(Op::Mark(p.label));
            // Reached from anywhere: state the speed again.
            self.speed = None;
            self.hand = p.hand;
            for a in &p.recovery.actions {
                if !self.action(a) {
                    break;
                }
            }
            self.need("ED", p.recovery.source);
            self.cmd(Command::End);
            i += 1;
        }
    }

    /// One action; false after `stop`.
    fn action(&mut self, a: &RecoveryAction) -> bool {
        let free_step = self.profile.coordinates.max_step_mm;
        match a {
            RecoveryAction::RetractAlong {
                direction,
                distance_mm,
                speed_mm_s,
                source,
            } => {
                self.set_speed(Some(*speed_mm_s));
                let from = Origin::Statement { source: *source };
                let exit = self.label();
                self.steps(direction * *distance_mm, free_step, &[], exit, from);
                self.ops.push(Op::Mark(exit));
            }
            RecoveryAction::RetractTo {
                target,
                speed_mm_s,
                source,
            } => {
                self.set_speed(Some(*speed_mm_s));
                let from = Origin::Statement { source: *source };
                let n = match target {
                    RetractPoint::World { point_mm } => self.define(point_mm, from),
                    RetractPoint::SubtaskStart => self.start_position(),
                };
                self.ops.push(Op::Trace(from));
                self.cmd(Command::MoveStraight(n, 1, self.hand));
            }
            RecoveryAction::Grip { close, .. } => {
                self.hand = if *close { Hand::Closed } else { Hand::Open };
                self.cmd(if *close {
                    Command::GripClose
                } else {
                    Command::GripOpen
                });
            }
            RecoveryAction::Wait { duration_s, source } => {
                self.need("TI", *source);
                self.cmd(Command::Timer((duration_s * 10.0).round() as u32));
            }
            RecoveryAction::Stop { .. } => return false,
        }
        true
    }

    /// Stores where the subtask begins (`HE`), when a recovery goes back.
    pub(super) fn mark_start(&mut self, s: Source) {
        if self.start_position.is_some() {
            let n = self.start_position();
            self.ops.push(Op::Trace(Origin::Subtask { subtask: s }));
            self.cmd(Command::Here(n));
        }
    }

    /// The position `HE` stores the subtask's start in: the controller's
    /// last, kept out of the `PD`s.
    fn start_position(&self) -> u32 {
        self.start_position.unwrap_or(self.profile.memory.positions)
    }
}
