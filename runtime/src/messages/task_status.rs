//! `phd.task_status_t`: where the executor is in the plan and why it stopped.

use super::codec::{DecodeError, Message, Reader, Writer};
use super::fingerprint::{Field, FieldType, Schema};

/// The executor state of the current subtask (the `STATE_*` constants).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum TaskState {
    #[default]
    Approach,
    Comply,
    WaitTermination,
    Done,
    Failed,
    SafeStop,
    /// A subtask failed; its `on failure` actions are running.
    Recovering,
    /// A subtask failed and its recovery ran to its end (the task failed).
    Recovered,
}

impl TaskState {
    pub fn code(self) -> i8 {
        match self {
            TaskState::Approach => 0,
            TaskState::Comply => 1,
            TaskState::WaitTermination => 2,
            TaskState::Done => 3,
            TaskState::Failed => 4,
            TaskState::SafeStop => 5,
            TaskState::Recovering => 6,
            TaskState::Recovered => 7,
        }
    }

    pub fn from_code(code: i8) -> Option<Self> {
        Some(match code {
            0 => TaskState::Approach,
            1 => TaskState::Comply,
            2 => TaskState::WaitTermination,
            3 => TaskState::Done,
            4 => TaskState::Failed,
            5 => TaskState::SafeStop,
            6 => TaskState::Recovering,
            7 => TaskState::Recovered,
            _ => return None,
        })
    }
}

/// Progress and outcome of a task run, with counts of ignored messages.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct TaskStatus {
    pub time_us: i64,
    pub sequence: i64,
    pub task: String,
    /// 0-based index of the subtask in the plan.
    pub subtask_index: i32,
    pub subtask: String,
    pub state: TaskState,
    /// Why the task ended; while running, empty or why the last ignored
    /// message was ignored.
    pub reason: String,
    pub ignored_malformed: i32,
    pub ignored_wrong_fingerprint: i32,
    /// The executor that publishes it (`compliance_command_t.executor_id`).
    pub executor_id: i64,
    /// From a failure on (recovering, recovered, or a safe stop during the
    /// recovery): which subtask failed, how, and what the recovery did;
    /// otherwise empty.
    pub failure: String,
}

const fn scalar(name: &'static str, ty: &'static str) -> Field {
    Field {
        name,
        ty: FieldType::Primitive(ty),
        dims: &[],
    }
}

/// runtime/lcm/task_status_t.lcm
pub static TASK_STATUS_SCHEMA: Schema = Schema {
    type_name: "phd.task_status_t",
    fields: &[
        scalar("time_us", "int64_t"),
        scalar("sequence", "int64_t"),
        scalar("task", "string"),
        scalar("subtask_index", "int32_t"),
        scalar("subtask", "string"),
        scalar("state", "int8_t"),
        scalar("reason", "string"),
        scalar("ignored_malformed", "int32_t"),
        scalar("ignored_wrong_fingerprint", "int32_t"),
        scalar("executor_id", "int64_t"),
        scalar("failure", "string"),
    ],
};

impl Message for TaskStatus {
    const SCHEMA: &'static Schema = &TASK_STATUS_SCHEMA;

    fn encode_members(&self, w: &mut Writer) {
        w.i64(self.time_us);
        w.i64(self.sequence);
        w.string(&self.task);
        w.i32(self.subtask_index);
        w.string(&self.subtask);
        w.i8(self.state.code());
        w.string(&self.reason);
        w.i32(self.ignored_malformed);
        w.i32(self.ignored_wrong_fingerprint);
        w.i64(self.executor_id);
        w.string(&self.failure);
    }

    fn decode_members(r: &mut Reader<'_>) -> Result<Self, DecodeError> {
        let time_us = r.i64()?;
        let sequence = r.i64()?;
        let task = r.string()?;
        let subtask_index = r.i32()?;
        let subtask = r.string()?;
        let code = r.i8()?;
        let state = TaskState::from_code(code).ok_or(DecodeError::BadEnum {
            type_name: r.type_name(),
            member: "state",
            value: code.into(),
        })?;
        Ok(TaskStatus {
            time_us,
            sequence,
            task,
            subtask_index,
            subtask,
            state,
            reason: r.string()?,
            ignored_malformed: r.i32()?,
            ignored_wrong_fingerprint: r.i32()?,
            executor_id: r.i64()?,
            failure: r.string()?,
        })
    }
}
