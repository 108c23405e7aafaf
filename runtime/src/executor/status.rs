//! The task status the executor publishes: where in the plan it is, in
//! which state, why it stopped, and how many messages it ignored.

use super::{Executor, Outcome};
use crate::messages::{TaskState, TaskStatus};
use phd_compiler::plan::Step;

impl Executor {
    /// The status to publish this cycle: on every change of step or state,
    /// and every `status_every_cycles` cycles.
    pub(super) fn status(&mut self, time_us: i64) -> Option<TaskStatus> {
        let (index, name) = self.current_step_name();
        let state = match &self.outcome {
            Some(Outcome::Done) => TaskState::Done,
            Some(Outcome::Failed(_) | Outcome::Refused { .. }) => TaskState::Failed,
            Some(Outcome::SafeStop(_)) => TaskState::SafeStop,
            Some(Outcome::Recovered { .. }) => TaskState::Recovered,
            None if self.recovering.is_some() => TaskState::Recovering,
            None => self
                .running
                .as_ref()
                .map_or(TaskState::Approach, |r| r.state),
        };
        let key = (index, state);
        let changed = self.last_status_key != Some(key);
        if !changed && self.cycle % self.config.status_every_cycles.max(1) != 0 {
            return None;
        }
        self.last_status_key = Some(key);
        self.status_sequence += 1;
        let reason = match &self.outcome {
            Some(Outcome::Done) | None => self.last_ignored.clone().unwrap_or_default(),
            Some(o) => match &self.last_ignored {
                Some(ignored) => format!("{o} (last {ignored})"),
                None => o.to_string(),
            },
        };
        Some(TaskStatus {
            time_us,
            sequence: self.status_sequence,
            task: self.plan.task.clone(),
            subtask_index: index as i32,
            subtask: name,
            state,
            reason,
            ignored_malformed: self.ignored_malformed,
            ignored_wrong_fingerprint: self.ignored_wrong_fingerprint,
            executor_id: self.config.executor_id,
            failure: self.recovery().map_or_else(String::new, |r| {
                let did = r.summary();
                match &r.stopped {
                    Some(why) => format!("{}; recovery did {did}, then stopped: {why}", r.failure),
                    None => format!("{}; recovery did {did}", r.failure),
                }
            }),
        })
    }

    fn current_step_name(&self) -> (usize, String) {
        let index = self.step_index.min(self.plan.steps.len().saturating_sub(1));
        let name = match self.plan.steps.get(index) {
            Some(Step::Subtask(s)) => s.name.clone(),
            Some(Step::Grip { close: true, .. }) => "grip close".into(),
            Some(Step::Grip { close: false, .. }) => "grip open".into(),
            None => String::new(),
        };
        (index, name)
    }
}
