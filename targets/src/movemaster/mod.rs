//! The Movemaster backend (RV-M1 family): checked plans to line-numbered
//! command files, and an emulator of the controller that rejects what the
//! controller would reject and runs programs against a workcell.

pub mod command;
pub mod controller;
pub mod emulator;
pub mod execute;
pub mod file;
pub mod fnv;
pub mod lower;
mod motion;
pub mod reach;
mod recovery;
pub mod serial;
mod termination;
pub mod trace;
pub mod upload;

pub use command::{parse_command, Command, Hand, Pose};
pub use file::{command_file, program, Program};
pub use reach::Arm;
pub use termination::Tests;
