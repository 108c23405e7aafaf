//! What a trial measures from the robot states it sees: the peak force
//! and its constraint part (thesis eq. 3.5–3.6), and where the part was
//! left when the gripper let go of it.

use nalgebra::Vector3;

use crate::messages::RobotState;

/// Peak force magnitudes of a run, from the robot states it published.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct ForcePeaks {
    pub force_n: f64,
    /// The constraint part, eq. 3.6.
    pub constraint_force_n: f64,
    last_position_mm: Option<Vector3<f64>>,
}

impl ForcePeaks {
    /// Below this speed the friction direction is unknown (sticking).
    const MOVING_MM_S: f64 = 1.0;

    /// Takes one state: position and contact force, `dt_s` after the last.
    /// Returns whether the constraint force reached a new peak.
    pub fn observe(&mut self, state: &RobotState, dt_s: f64) -> bool {
        let p = Vector3::from(state.pose.position_mm);
        let f = Vector3::from(state.wrench.force_n);
        let v = self
            .last_position_mm
            .map_or(Vector3::zeros(), |q| (p - q) / dt_s);
        self.last_position_mm = Some(p);
        // eq. 3.5–3.6: f_f = (fᵀv̂)v̂, f_c = f − f_f.
        let f_c = if v.norm() > Self::MOVING_MM_S {
            let v_hat = v.normalize();
            f - v_hat * f.dot(&v_hat)
        } else {
            f
        };
        self.force_n = self.force_n.max(f.norm());
        let higher = f_c.norm() > self.constraint_force_n;
        self.constraint_force_n = self.constraint_force_n.max(f_c.norm());
        higher
    }
}

/// Where the part is left: the gripper's last opening after it held the
/// part (a later closing takes it again).
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Release {
    closed: bool,
    at_mm: Option<Vector3<f64>>,
}

impl Release {
    pub fn observe(&mut self, state: &RobotState) {
        if state.gripper_closed {
            self.at_mm = None;
        } else if self.closed {
            self.at_mm = Some(Vector3::from(state.pose.position_mm));
        }
        self.closed = state.gripper_closed;
    }

    /// The part's position, base frame: where it was let go, else `tool_mm`.
    pub fn part_mm(&self, tool_mm: Vector3<f64>) -> Vector3<f64> {
        self.at_mm.unwrap_or(tool_mm)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::messages::{Pose, Wrench};

    fn state(x_mm: f64, force_n: [f64; 3]) -> RobotState {
        RobotState {
            pose: Pose::at([x_mm, 0.0, 0.0]),
            wrench: Wrench {
                force_n,
                torque_n_mm: [0.0; 3],
            },
            ..RobotState::default()
        }
    }

    #[test]
    fn friction_along_the_motion_is_not_constraint_force() {
        let mut peaks = ForcePeaks::default();
        // At rest: all 5 N count (the friction direction is unknown).
        peaks.observe(&state(0.0, [3.0, 4.0, 0.0]), 0.001);
        assert_eq!((peaks.force_n, peaks.constraint_force_n), (5.0, 5.0));
        let mut peaks = ForcePeaks::default();
        peaks.observe(&state(0.0, [0.0; 3]), 0.001);
        // Moving along +x at 20 mm/s: f_f = (3, 0, 0), f_c = (0, 4, 0).
        peaks.observe(&state(0.02, [3.0, 4.0, 0.0]), 0.001);
        assert!((peaks.force_n - 5.0).abs() < 1e-12);
        assert!((peaks.constraint_force_n - 4.0).abs() < 1e-12);
    }

    #[test]
    fn the_part_stays_where_the_gripper_let_go_of_it() {
        let at = |x_mm: f64, closed: bool| RobotState {
            gripper_closed: closed,
            ..state(x_mm, [0.0; 3])
        };
        let mut r = Release::default();
        // Open from the start: never held, the part is at the tool.
        r.observe(&at(1.0, false));
        assert_eq!(r.part_mm(Vector3::x()), Vector3::x());
        r.observe(&at(2.0, true));
        r.observe(&at(3.0, false));
        r.observe(&at(9.0, false));
        assert_eq!(r.part_mm(Vector3::zeros()), Vector3::new(3.0, 0.0, 0.0));
        // Taken again: at the tool.
        r.observe(&at(10.0, true));
        assert_eq!(r.part_mm(Vector3::y()), Vector3::y());
    }
}
