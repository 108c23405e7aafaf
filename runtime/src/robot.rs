//! The robot side of the protocol: what the executor commands and what it
//! is told back. A simulated robot (phd-eval's `SimRobot`) and a real arm's
//! driver both implement [`Robot`]; [`crate::node::run_robot`] runs one in
//! real time on a bus.

use crate::messages::RobotState;

/// A robot that follows compliance commands and reports its state. Like
/// the executor it does no I/O: `receive` takes the bytes of a message,
/// `step` returns the state to publish.
pub trait Robot {
    /// Takes one received message; anything but a compliance command is
    /// ignored.
    fn receive(&mut self, channel: &str, data: &[u8]);
    /// Advances the robot by `dt_s` on the latest command and returns its
    /// state, stamped `time_us`.
    fn step(&mut self, time_us: i64, dt_s: f64) -> RobotState;
    /// Commands received that could not be decoded.
    fn ignored(&self) -> u32 {
        0
    }
}
