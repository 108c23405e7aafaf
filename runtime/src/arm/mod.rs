//! Real arms behind Drake's LCM driver interfaces, in torque mode: a KUKA
//! LBR iiwa (drake-iiwa-driver over FRI, or Drake's simulated iiwa:
//! `IIWA_STATUS`/`IIWA_COMMAND`) and a Franka Panda (drake-franka-driver
//! over libfranka: `PANDA_STATUS`/`PANDA_COMMAND`).
//!
//! [`driver::ArmDriver`] is a [`crate::robot::Robot`]: the executor's
//! compliance commands in, the tool's state out, the arm's torque command
//! published after each step. [`run::run_on_arm`] runs executor and driver
//! in one process (`phd run --arm`), in real time or in lock-step with a
//! simulated arm.

pub mod driver;
pub mod kinematics;
pub mod law;
pub mod lcmt;
pub mod limits;
pub mod run;
pub mod vendor;
pub mod wrench;

#[cfg(test)]
mod tests;

pub use driver::{ArmConfig, ArmDriver};
pub use limits::ArmFault;
pub use vendor::ArmKind;
