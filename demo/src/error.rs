//! Errors of reading demonstration files: one stable code per kind of bad
//! input, with the file and the 1-based line where it was found.

use std::fmt;

/// Stable codes of demonstration-file errors. Never reuse a code.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ErrorCode {
    /// D0001: the header lacks a required column (or there is no header).
    MissingColumn,
    /// D0002: a cell is not a number (or, for `grip`, not 0 or 1).
    NonNumericCell,
    /// D0003: a cell is NaN or infinite.
    NotFinite,
    /// D0004: time does not increase strictly from one sample to the next.
    TimeNotIncreasing,
    /// D0005: a line has fewer cells than the header (a truncated line).
    TruncatedLine,
    /// D0006: a line has more cells than the header.
    ExtraCells,
    /// D0007: the file could not be read (I/O error, not UTF-8).
    Unreadable,
    /// D0008: the header names the same column twice.
    DuplicateColumn,
    /// D0009: a `# key: value` metadata line of a known key has a value of
    /// the wrong kind, or a key is given twice.
    BadMetadata,
}

impl ErrorCode {
    /// Every code, in order (the compiler's code table lists each).
    pub const ALL: [ErrorCode; 9] = [
        ErrorCode::MissingColumn,
        ErrorCode::NonNumericCell,
        ErrorCode::NotFinite,
        ErrorCode::TimeNotIncreasing,
        ErrorCode::TruncatedLine,
        ErrorCode::ExtraCells,
        ErrorCode::Unreadable,
        ErrorCode::DuplicateColumn,
        ErrorCode::BadMetadata,
    ];

    /// The stable code, `D0001`…
    pub fn code(self) -> &'static str {
        match self {
            ErrorCode::MissingColumn => "D0001",
            ErrorCode::NonNumericCell => "D0002",
            ErrorCode::NotFinite => "D0003",
            ErrorCode::TimeNotIncreasing => "D0004",
            ErrorCode::TruncatedLine => "D0005",
            ErrorCode::ExtraCells => "D0006",
            ErrorCode::Unreadable => "D0007",
            ErrorCode::DuplicateColumn => "D0008",
            ErrorCode::BadMetadata => "D0009",
        }
    }
}

/// A bad demonstration file: what, where (file, 1-based line; 0 if the whole
/// file), and a message naming the offending column or value.
#[derive(Debug, Clone, PartialEq)]
pub struct DemoError {
    pub code: ErrorCode,
    pub file: String,
    pub line: usize,
    pub message: String,
}

impl fmt::Display for DemoError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "error[{}]: {}:{}: {}",
            self.code.code(),
            self.file,
            self.line,
            self.message
        )
    }
}

impl std::error::Error for DemoError {}
