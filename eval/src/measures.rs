//! What a trial measures from the robot states it sees: the peak force
//! and its constraint part (thesis eq. 3.5–3.6), per cycle and as the
//! analysis measured f_max in the demonstrations, and where the part was
//! left when the gripper let go of it.

use nalgebra::Vector3;
use phd_analysis::contact::forces::{constraint_force_max, preprocess, ForceOptions, GravityLoad};
use phd_demo::Sample;

use phd_runtime::messages::RobotState;

/// The robot's run sampled like a demonstration (the world's sensor rate),
/// split into its contact states (the task's subtasks, or the replayed
/// demonstration's segments), so that its largest constraint force is
/// measured by the estimator that gave the script its `f_max` evidence
/// ([`constraint_force_max`] over [`preprocess`]: eq. 3.5–3.6 on moving
/// samples inside each state, a 5-sample average). A robot held to f_max
/// is then measured the way the humans who set f_max were; the cycle-level
/// peaks ([`ForcePeaks`]) are reported beside it.
#[derive(Debug, Clone)]
pub struct StateForces {
    period_s: f64,
    next_s: f64,
    /// (state index, samples) in the order the states ran.
    states: Vec<(usize, Vec<Sample>)>,
}

impl StateForces {
    pub fn new(sample_rate_hz: f64) -> StateForces {
        StateForces {
            period_s: 1.0 / sample_rate_hz,
            next_s: 0.0,
            states: Vec::new(),
        }
    }

    /// Takes the state at `t_s` (a sample when one is due) in contact state
    /// `state_index`.
    pub fn observe(&mut self, state_index: usize, t_s: f64, state: &RobotState) {
        if t_s + 1e-9 < self.next_s {
            return;
        }
        self.next_s += self.period_s;
        let sample = Sample {
            t_s,
            position_mm: state.pose.position_mm,
            force_n: state.wrench.force_n,
            grip_closed: state.gripper_closed,
        };
        match self.states.last_mut() {
            Some((i, samples)) if *i == state_index => samples.push(sample),
            _ => self.states.push((state_index, vec![sample])),
        }
    }

    /// The largest constraint force of any state, N, and that state's index
    /// (None before any sample).
    pub fn peak(&self) -> (f64, Option<usize>) {
        let opts = ForceOptions::default();
        self.states
            .iter()
            .map(|(i, samples)| {
                let split = preprocess(samples, &GravityLoad::NONE, &opts);
                (constraint_force_max(&[&split]), Some(*i))
            })
            .fold((0.0, None), |best, s| if s.0 > best.0 { s } else { best })
    }
}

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
    pub fn observe(&mut self, state: &RobotState, dt_s: f64) {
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
        self.constraint_force_n = self.constraint_force_n.max(f_c.norm());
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
    use phd_runtime::messages::{Pose, Wrench};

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

    /// A run at 1 kHz: pressed at rest, then sliding along +x at 20 mm/s
    /// under a constraint force of `normal_n` with friction μ = 0.5, then
    /// stopped against a wall with a push of 12 N along x.
    fn pressed_slide_stop(normal_n: f64, peaks: &mut ForcePeaks, states: &mut StateForces) {
        let dt = 0.001;
        let mut x = 0.0;
        for k in 0..8000 {
            let t = k as f64 * dt;
            let (v, fx) = match t {
                t if t < 1.0 => (0.0, 4.0),              // static friction builds
                t if t < 7.0 => (20.0, -0.5 * normal_n), // sliding
                _ => (0.0, 12.0),                        // stopped at the wall
            };
            x += v * dt;
            let s = state(x, [fx, 0.0, -normal_n]);
            peaks.observe(&s, dt);
            states.observe(0, t, &s);
        }
    }

    #[test]
    fn the_state_estimate_is_the_sliding_constraint_force() {
        // Closed form: while sliding, f_c = f − (f·x̂)x̂ = (0, 0, −N), so the
        // estimate is N; the rest and the stop (all of f at rest) are left
        // out as the analysis leaves them out of f_max.
        let (mut peaks, mut states) = (ForcePeaks::default(), StateForces::new(37.0));
        pressed_slide_stop(6.0, &mut peaks, &mut states);
        let (f_c, state) = states.peak();
        assert!((f_c - 6.0).abs() < 1e-9, "{f_c}");
        assert_eq!(state, Some(0));
        // The cycle peak counts the stop: √(12² + 6²).
        assert!((peaks.constraint_force_n - 180f64.sqrt()).abs() < 1e-9);
    }

    #[test]
    fn the_largest_state_wins() {
        let mut states = StateForces::new(37.0);
        let mut peaks = ForcePeaks::default();
        pressed_slide_stop(6.0, &mut peaks, &mut states);
        // A second state, pressed harder.
        let mut second = StateForces::new(37.0);
        pressed_slide_stop(9.0, &mut peaks, &mut second);
        for (i, samples) in second.states {
            states.states.push((i + 1, samples));
        }
        let (f_c, state) = states.peak();
        assert!((f_c - 9.0).abs() < 1e-9, "{f_c}");
        assert_eq!(state, Some(1));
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
