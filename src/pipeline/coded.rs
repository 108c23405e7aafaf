//! Errors of the pipeline with a stable code of the compiler's one table:
//! A00xx a set of demonstrations the analysis refuses, W00xx a world file,
//! F00xx a file a command reads or writes, U0001 a command-line argument,
//! P00xx a peer simulator (Drake) missing or failed, D0017 a missing
//! sidecar. Each
//! names where: the file and line, or the folder and the demonstration (and
//! its time) in the message. `main` prints one as it is, without the chain
//! of contexts around it, so the code comes first.

use phd_compiler::diagnostics::Code;
use std::fmt;
use std::path::Path;

/// A coded error: `error[CODE]: place: message`.
#[derive(Debug, Clone, PartialEq)]
pub struct Coded {
    pub code: Code,
    /// The file (`path:line:column` where known) or folder; empty when the
    /// message says it.
    pub place: String,
    pub message: String,
}

impl Coded {
    pub fn new(code: Code, place: impl fmt::Display, message: impl Into<String>) -> Coded {
        Coded {
            code,
            place: place.to_string(),
            message: message.into(),
        }
    }

    /// About the file or folder at `path`.
    pub fn at(code: Code, path: &Path, message: impl Into<String>) -> Coded {
        Coded::new(code, path.display(), message)
    }
}

impl fmt::Display for Coded {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "error[{}]: ", self.code.id())?;
        if !self.place.is_empty() {
            write!(f, "{}: ", self.place)?;
        }
        f.write_str(&self.message)
    }
}

impl std::error::Error for Coded {}

/// `Err(Coded)` as an anyhow error.
pub fn fail<T>(
    code: Code,
    place: impl fmt::Display,
    message: impl Into<String>,
) -> anyhow::Result<T> {
    Err(Coded::new(code, place, message).into())
}

/// U0001 for an option's value or a combination of options the command
/// cannot use; `option` names it (`--count`).
pub fn bad_argument(option: &str, message: impl Into<String>) -> anyhow::Error {
    Coded::new(Code::BadArgument, option, message).into()
}

/// F0006 for a file or folder that cannot be read.
pub fn unreadable(path: &Path, e: &std::io::Error) -> anyhow::Error {
    Coded::at(Code::FileUnreadable, path, format!("cannot be read: {e}")).into()
}

/// E0404 for the robot model at `path`: it does not parse, or has no
/// such chain.
pub fn bad_robot_model(path: &Path, e: impl fmt::Display) -> anyhow::Error {
    Coded::at(Code::RobotModel, path, e.to_string()).into()
}

/// The robot model (URDF) at `path`: F0006 if it cannot be read, E0404 if
/// it does not parse.
pub fn read_robot_model(path: &Path) -> anyhow::Result<phd_kinematics::RobotModel> {
    let text = std::fs::read_to_string(path).map_err(|e| unreadable(path, &e))?;
    phd_kinematics::RobotModel::parse(&text).map_err(|e| bad_robot_model(path, e))
}

/// The coded error in `err`'s chain, if any, printed as `main` prints it:
/// a pipeline, demonstration-file or recording code first.
pub fn coded_text(err: &anyhow::Error) -> Option<String> {
    err.chain().find_map(|e| {
        e.downcast_ref::<Coded>()
            .map(ToString::to_string)
            .or_else(|| {
                e.downcast_ref::<phd_demo::DemoError>()
                    .map(ToString::to_string)
            })
            .or_else(|| {
                e.downcast_ref::<phd_record::RecordError>()
                    .map(ToString::to_string)
            })
    })
}
