//! Why the task analysis, or one of its subtasks, cannot be written: each
//! error keeps the typed error of the stage that failed, so a caller can
//! tell a segmentation failure from a number the builder refused.

use std::fmt;

use phd_compiler::diagnostics::Code;
use phd_compiler::syntax::build::BuildError;

use crate::contact::{ComplyError, ContactError};
use crate::free_space::FreeSpaceError;
use crate::segmentation::SegmentationError;
use crate::termination::TerminationError;

#[derive(Debug, Clone, PartialEq)]
pub enum TaskError {
    NoDemonstrations,
    Segmentation(SegmentationError),
    /// A number of the task's header or envelope the builder refuses.
    Number(BuildError),
    /// Subtask `index` (from 0, named `name`) could not be analysed.
    Subtask {
        index: usize,
        name: String,
        reason: SubtaskError,
    },
}

impl TaskError {
    /// Its stable code in the compiler's one table (A00xx).
    pub fn code(&self) -> Code {
        match self {
            TaskError::NoDemonstrations => Code::AnalysisTooFew,
            TaskError::Segmentation(SegmentationError::NoDemonstrations) => Code::AnalysisTooFew,
            TaskError::Segmentation(SegmentationError::Empty { .. }) => Code::AnalysisStatic,
            TaskError::Segmentation(SegmentationError::Disagree { .. }) => Code::AnalysisDisagree,
            TaskError::Number(_) => Code::AnalysisNumber,
            TaskError::Subtask { reason, .. } => reason.code(),
        }
    }
}

impl SubtaskError {
    /// Its stable code in the compiler's one table (A00xx).
    pub fn code(&self) -> Code {
        match self {
            SubtaskError::Contact(_) | SubtaskError::Comply(_) | SubtaskError::NotOneSurface => {
                Code::AnalysisContact
            }
            SubtaskError::FreeSpace(FreeSpaceError::TooFewDemonstrations { .. }) => {
                Code::AnalysisTooFew
            }
            SubtaskError::FreeSpace(_) | SubtaskError::NoBufferFits { .. } => {
                Code::AnalysisFreeSpace
            }
            SubtaskError::Termination(TerminationError::Number(_)) | SubtaskError::Number(_) => {
                Code::AnalysisNumber
            }
            SubtaskError::Termination(_) => Code::AnalysisTermination,
        }
    }
}

impl fmt::Display for TaskError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            TaskError::NoDemonstrations => write!(f, "no demonstrations to analyse"),
            TaskError::Segmentation(e) => write!(f, "segmentation: {e}"),
            TaskError::Number(e) => e.fmt(f),
            TaskError::Subtask {
                index,
                name,
                reason,
            } => write!(f, "subtask {} (`{name}`): {reason}", index + 1),
        }
    }
}

impl std::error::Error for TaskError {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        match self {
            TaskError::NoDemonstrations => None,
            TaskError::Segmentation(e) => Some(e),
            TaskError::Number(e) => Some(e),
            TaskError::Subtask { reason, .. } => Some(reason),
        }
    }
}

impl From<BuildError> for TaskError {
    fn from(e: BuildError) -> Self {
        TaskError::Number(e)
    }
}

/// Why one subtask cannot be written.
#[derive(Debug, Clone, PartialEq)]
pub enum SubtaskError {
    /// The contact analysis of ch. 3 failed.
    Contact(ContactError),
    /// The contact state's `comply` block cannot be written.
    Comply(ComplyError),
    /// The free-space planner failed for a reason other than a buffer too
    /// wide for the region.
    FreeSpace(FreeSpaceError),
    /// Not even an eighth of the configured buffer fits between the
    /// demonstrations (§2.2.5, §3.5.2.1); `smallest_mm` is the last tried.
    NoBufferFits { smallest_mm: f64 },
    /// A path on the surface was asked of a state not read as one surface.
    NotOneSurface,
    /// No termination condition could be learned (ch. 5).
    Termination(TerminationError),
    /// A number the builder refuses (not finite, a zero direction).
    Number(BuildError),
}

impl fmt::Display for SubtaskError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            SubtaskError::Contact(e) => write!(f, "contact analysis: {e}"),
            SubtaskError::Comply(e) => e.fmt(f),
            SubtaskError::FreeSpace(e) => e.fmt(f),
            SubtaskError::NoBufferFits { smallest_mm } => write!(
                f,
                "the demonstrations run too close together for any buffer (tried down to {smallest_mm} mm)"
            ),
            SubtaskError::NotOneSurface => write!(f, "the state is not read as one surface"),
            SubtaskError::Termination(e) => write!(f, "termination: {e}"),
            SubtaskError::Number(e) => e.fmt(f),
        }
    }
}

impl std::error::Error for SubtaskError {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        match self {
            SubtaskError::Contact(e) => Some(e),
            SubtaskError::Comply(e) => Some(e),
            SubtaskError::FreeSpace(e) => Some(e),
            SubtaskError::Termination(e) => Some(e),
            SubtaskError::Number(e) => Some(e),
            SubtaskError::NoBufferFits { .. } | SubtaskError::NotOneSurface => None,
        }
    }
}

impl From<BuildError> for SubtaskError {
    fn from(e: BuildError) -> Self {
        SubtaskError::Number(e)
    }
}

impl From<ContactError> for SubtaskError {
    fn from(e: ContactError) -> Self {
        SubtaskError::Contact(e)
    }
}

impl From<ComplyError> for SubtaskError {
    fn from(e: ComplyError) -> Self {
        SubtaskError::Comply(e)
    }
}

impl From<TerminationError> for SubtaskError {
    fn from(e: TerminationError) -> Self {
        SubtaskError::Termination(e)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn subtask(reason: SubtaskError) -> TaskError {
        TaskError::Subtask {
            index: 0,
            name: "contact_1".into(),
            reason,
        }
    }

    /// Each stage's failure has its code; the command-line cases of
    /// tests/cli_codes.rs reach all but A0008 (no edit of a shipped set
    /// leaves a subtask with neither a separating signal nor motion), which
    /// this case pins.
    #[test]
    fn each_stage_has_its_code() {
        let cases = [
            (TaskError::NoDemonstrations, "A0001"),
            (
                subtask(SubtaskError::Termination(TerminationError::NoMotion)),
                "A0008",
            ),
            (
                subtask(SubtaskError::FreeSpace(
                    FreeSpaceError::TooFewDemonstrations { found: 1 },
                )),
                "A0001",
            ),
            (
                subtask(SubtaskError::NoBufferFits { smallest_mm: 0.3 }),
                "A0007",
            ),
            (subtask(SubtaskError::NotOneSurface), "A0006"),
        ];
        for (error, id) in cases {
            assert_eq!(error.code().id(), id, "{error}");
        }
    }
}
