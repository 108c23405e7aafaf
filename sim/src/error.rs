//! Why a world cannot be used, and where: the file, and the 1-based line
//! and column of the value the TOML parser rejected or of the table
//! (`[[task.phase]]`, the piece) a check after parsing refused.

use std::fmt;

/// A world that cannot be used.
#[derive(Debug, Clone, PartialEq)]
pub enum WorldError {
    /// The text is not TOML, or not of a world's keys and types: where the
    /// TOML parser says.
    Syntax {
        file: String,
        line: usize,
        column: usize,
        message: String,
    },
    /// A value a check after parsing refused (out of range, not finite, a
    /// piece that is no solid).
    Invalid {
        file: String,
        /// 1-based; 0 when the error concerns the file as a whole.
        line: usize,
        column: usize,
        message: String,
    },
    /// The world file could not be read.
    Unreadable { file: String, message: String },
    /// No built-in world has this name.
    UnknownBuiltin {
        name: String,
        builtin: Vec<&'static str>,
    },
}

impl WorldError {
    /// A TOML or type error at byte `offset` of `text`.
    pub(crate) fn syntax(text: &str, file: &str, offset: Option<usize>, message: String) -> Self {
        let (line, column) = offset.map_or((1, 1), |o| line_column(text, o));
        WorldError::Syntax {
            file: file.to_string(),
            line,
            column,
            message,
        }
    }

    /// An error at byte `offset` of `text` (None: the whole file).
    pub(crate) fn at(text: &str, file: &str, offset: Option<usize>, message: String) -> Self {
        let (line, column) = offset.map_or((0, 0), |o| line_column(text, o));
        WorldError::Invalid {
            file: file.to_string(),
            line,
            column,
            message,
        }
    }
}

/// The 1-based line and column (in characters) of byte `offset`.
fn line_column(text: &str, offset: usize) -> (usize, usize) {
    let mut end = offset.min(text.len());
    while !text.is_char_boundary(end) {
        end -= 1;
    }
    let before = &text[..end];
    let line = before.matches('\n').count() + 1;
    let start = before.rfind('\n').map_or(0, |i| i + 1);
    (line, before[start..].chars().count() + 1)
}

impl fmt::Display for WorldError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            WorldError::Invalid {
                file,
                line: 0,
                message,
                ..
            } => write!(f, "{file}: {message}"),
            WorldError::Invalid {
                file,
                line,
                column,
                message,
            } => write!(f, "{file}:{line}:{column}: {message}"),
            WorldError::Syntax {
                file,
                line,
                column,
                message,
            } => write!(f, "{file}:{line}:{column}: {message}"),
            WorldError::Unreadable { file, message } => write!(f, "{file}: {message}"),
            WorldError::UnknownBuiltin { name, builtin } => write!(
                f,
                "no built-in world `{name}` (built-in: {})",
                builtin.join(", ")
            ),
        }
    }
}

impl std::error::Error for WorldError {}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn offsets_become_one_based_lines_and_columns() {
        let text = "a = 1\nbé = \"x\"\n";
        assert_eq!(line_column(text, 0), (1, 1));
        assert_eq!(line_column(text, 4), (1, 5));
        // `=` after the two-byte é is the fourth character of line 2.
        assert_eq!(line_column(text, text.find("= \"").expect("=")), (2, 4));
    }
}
