//! Errors of a recording: one stable code per kind of bad recording (in
//! the compiler's one code table, beside the demonstration files' D00xx),
//! with the demonstration and the time where it was found.

use std::fmt;

/// Stable codes of recording errors. Never reuse a code.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum RecordCode {
    /// D0010: the arm's status stream has a gap inside a demonstration.
    StreamGap,
    /// D0011: a status with another joint count than the robot model's chain.
    JointCount,
    /// D0012: a wrench above the force sensor's range.
    OverRange,
    /// D0013: a demonstration with no contact where the others have one.
    NoContact,
    /// D0014: the force bias at rest drifts over a demonstration.
    BiasDrift,
    /// D0015: the event log or a message in it cannot be read.
    BadLog,
    /// D0016: nothing to record: no status of the arm, or no demonstration.
    NothingRecorded,
}

impl RecordCode {
    /// Every code, in order (the compiler's code table lists each).
    pub const ALL: [RecordCode; 7] = [
        RecordCode::StreamGap,
        RecordCode::JointCount,
        RecordCode::OverRange,
        RecordCode::NoContact,
        RecordCode::BiasDrift,
        RecordCode::BadLog,
        RecordCode::NothingRecorded,
    ];

    /// The stable code, `D0010`…
    pub fn code(self) -> &'static str {
        match self {
            RecordCode::StreamGap => "D0010",
            RecordCode::JointCount => "D0011",
            RecordCode::OverRange => "D0012",
            RecordCode::NoContact => "D0013",
            RecordCode::BiasDrift => "D0014",
            RecordCode::BadLog => "D0015",
            RecordCode::NothingRecorded => "D0016",
        }
    }
}

/// A bad recording: what, in which demonstration (none: outside every
/// demonstration), at which time (s since that demonstration's first
/// sample, or since the recording's first status outside one).
#[derive(Debug, Clone, PartialEq)]
pub struct RecordError {
    pub code: RecordCode,
    pub demonstration: Option<String>,
    pub t_s: Option<f64>,
    pub message: String,
}

impl RecordError {
    pub fn new(code: RecordCode, message: impl Into<String>) -> Self {
        RecordError {
            code,
            demonstration: None,
            t_s: None,
            message: message.into(),
        }
    }

    /// Where: the demonstration's name and the time in it.
    pub fn at(mut self, demonstration: Option<&str>, t_s: f64) -> Self {
        self.demonstration = demonstration.map(str::to_string);
        self.t_s = Some(t_s);
        self
    }
}

impl fmt::Display for RecordError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "error[{}]: ", self.code.code())?;
        match (&self.demonstration, self.t_s) {
            (Some(d), Some(t)) => write!(f, "{d} at {t:.3} s: ")?,
            (None, Some(t)) => write!(f, "recording at {t:.3} s: ")?,
            (Some(d), None) => write!(f, "{d}: ")?,
            (None, None) => {}
        }
        f.write_str(&self.message)
    }
}

impl std::error::Error for RecordError {}
