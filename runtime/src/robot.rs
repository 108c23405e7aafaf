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
    /// Channels to hear beyond the compliance command (a real arm's status).
    fn inputs(&self) -> Vec<&'static str> {
        Vec::new()
    }
    /// What to publish after a step besides the state (a real arm's command).
    fn outgoing(&mut self) -> Vec<(&'static str, Vec<u8>)> {
        Vec::new()
    }
    /// False while the robot does not know its state (a driver before the
    /// arm's first status): the state `step` returns is then not published.
    fn has_state(&self) -> bool {
        true
    }
}
