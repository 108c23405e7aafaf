//! `until` predicates (thesis §5.2: type 1, a new contact felt as a force or
//! velocity component; type 2, a distance or target region) evaluated on the
//! measured robot state, and the velocity estimate they need.

use nalgebra::Vector3;
use phd_compiler::plan::Termination;

/// What the predicates look at, in world coordinates.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Measured {
    pub position_mm: Vector3<f64>,
    pub force_n: Vector3<f64>,
    pub velocity_mm_s: Vector3<f64>,
    /// Where the subtask started.
    pub start_mm: Vector3<f64>,
    /// Time since the subtask started.
    pub elapsed_s: f64,
}

impl Measured {
    /// Straight-line distance from the start, what `distance` and `after`
    /// measure: robust to sensor noise, and equal to the travelled length
    /// on the straight moves they end.
    pub fn travelled_mm(&self) -> f64 {
        (self.position_mm - self.start_mm).norm()
    }
}

/// The value a predicate compares, in its unit.
pub fn value_of(termination: &Termination, m: &Measured) -> f64 {
    let along = |v: &Vector3<f64>, d: &Option<Vector3<f64>>| match d {
        Some(d) => v.dot(d),
        None => v.norm(),
    };
    match termination {
        Termination::Force { direction, .. } => along(&m.force_n, direction),
        Termination::Velocity { direction, .. } => along(&m.velocity_mm_s, direction),
        Termination::Distance { .. } => m.travelled_mm(),
        Termination::Time { .. } => m.elapsed_s,
        Termination::Within { center_mm, .. } => (m.position_mm - center_mm).norm(),
    }
}

/// Whether the predicate holds: a force or velocity with `after_mm` only
/// once the robot is that far from the subtask's start.
pub fn holds(termination: &Termination, m: &Measured) -> bool {
    let v = value_of(termination, m);
    match termination {
        Termination::Force {
            after_mm: Some(a), ..
        }
        | Termination::Velocity {
            after_mm: Some(a), ..
        } if m.travelled_mm() < *a => false,
        Termination::Force {
            comparison,
            threshold_n,
            ..
        } => comparison.holds(v, *threshold_n),
        Termination::Velocity {
            comparison,
            threshold_mm_s,
            ..
        } => comparison.holds(v, *threshold_mm_s),
        Termination::Distance {
            comparison,
            threshold_mm,
        } => comparison.holds(v, *threshold_mm),
        Termination::Time {
            comparison,
            threshold_s,
        } => comparison.holds(v, *threshold_s),
        Termination::Within { radius_mm, .. } => v <= *radius_mm,
    }
}

/// Whether a predicate detects a transition: a force or velocity component
/// (type 1, §5.2: a change from the steady state of the subtask, eq. 5.1).
/// Distance, time and target regions are places, not transitions.
pub fn is_transition(termination: &Termination) -> bool {
    matches!(
        termination,
        Termination::Force { .. } | Termination::Velocity { .. }
    )
}

/// Which predicates of a subtask may end it. A transition predicate ends
/// the subtask when it *becomes* true: one that already holds when the
/// subtask starts (the contact the previous subtask ended on still
/// pressing, a velocity condition on a robot at rest) is armed only once
/// it has stopped holding. The others end it whenever they hold.
#[derive(Debug, Clone, PartialEq)]
pub struct Armed(Vec<bool>);

impl Armed {
    /// The predicates as the subtask starts, measured `m`.
    pub fn at_start(until: &[Termination], m: &Measured) -> Armed {
        Armed(
            until
                .iter()
                .map(|t| !(is_transition(t) && holds(t, m)))
                .collect(),
        )
    }

    /// The first armed predicate that holds; arms those that do not hold.
    pub fn first_firing(&mut self, until: &[Termination], m: &Measured) -> Option<usize> {
        let mut fired = None;
        for (i, t) in until.iter().enumerate() {
            let h = holds(t, m);
            match self.0.get_mut(i) {
                Some(armed) if *armed && h => {
                    fired = fired.or(Some(i));
                }
                Some(armed) if !h => *armed = true,
                _ => {}
            }
        }
        fired
    }
}

/// A first-order low-pass on finite differences of position, over the
/// robot's own clock: velocity predicates compare against a few mm/s, so
/// one-cycle differences of a noisy position would trip them.
#[derive(Debug, Clone)]
pub struct VelocityEstimate {
    time_constant_s: f64,
    last: Option<(i64, Vector3<f64>)>,
    velocity_mm_s: Vector3<f64>,
}

impl VelocityEstimate {
    pub fn new(time_constant_s: f64) -> Self {
        VelocityEstimate {
            time_constant_s,
            last: None,
            velocity_mm_s: Vector3::zeros(),
        }
    }

    /// Takes a position stamped with the robot's time (µs).
    pub fn update(&mut self, time_us: i64, position_mm: Vector3<f64>) -> Vector3<f64> {
        if let Some((t0, p0)) = self.last {
            let dt = (time_us - t0) as f64 * 1e-6;
            if dt > 0.0 {
                let raw = (position_mm - p0) / dt;
                let alpha = dt / (self.time_constant_s + dt);
                self.velocity_mm_s += (raw - self.velocity_mm_s) * alpha;
            }
        }
        self.last = Some((time_us, position_mm));
        self.velocity_mm_s
    }

    pub fn velocity_mm_s(&self) -> Vector3<f64> {
        self.velocity_mm_s
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use phd_compiler::plan::Comparison;

    fn measured() -> Measured {
        Measured {
            position_mm: Vector3::new(10.0, 0.0, 0.0),
            force_n: Vector3::new(0.0, -1.5, -2.0),
            velocity_mm_s: Vector3::new(-7.0, 0.0, 0.0),
            start_mm: Vector3::new(4.0, 8.0, 0.0),
            elapsed_s: 2.0,
        }
    }

    #[test]
    fn predicates_compare_the_components_they_name() {
        let m = measured();
        // Force along the ramp normal (0, -0.6, -0.8): 0.9 + 1.6 = 2.5 N.
        let f = Termination::Force {
            direction: Some(Vector3::new(0.0, -0.6, -0.8)),
            comparison: Comparison::Above,
            threshold_n: 2.4,
            after_mm: None,
        };
        assert!((value_of(&f, &m) - 2.5).abs() < 1e-12 && holds(&f, &m));
        // Magnitude: |(0, -1.5, -2)| = 2.5.
        let f = Termination::Force {
            direction: None,
            comparison: Comparison::Above,
            threshold_n: 2.6,
            after_mm: None,
        };
        assert!(!holds(&f, &m));
        let v = Termination::Velocity {
            direction: Some(Vector3::new(-1.0, 0.0, 0.0)),
            comparison: Comparison::Above,
            threshold_mm_s: 6.0,
            after_mm: None,
        };
        assert!(holds(&v, &m));
        // `after`: the 2.5 N counts only once 10 mm from the start.
        let gated = |after_mm| Termination::Force {
            direction: Some(Vector3::new(0.0, -0.6, -0.8)),
            comparison: Comparison::Above,
            threshold_n: 2.4,
            after_mm: Some(after_mm),
        };
        assert!(holds(&gated(10.0), &m) && !holds(&gated(10.01), &m));
        // Distance from (4, 8, 0) to (10, 0, 0) is 10 mm.
        let d = |threshold_mm| Termination::Distance {
            comparison: Comparison::AtLeast,
            threshold_mm,
        };
        assert!(holds(&d(10.0), &m) && !holds(&d(10.01), &m));
        let w = Termination::Within {
            center_mm: Vector3::new(10.0, 3.0, 4.0),
            radius_mm: 5.0,
        };
        assert!(holds(&w, &m));
        let t = Termination::Time {
            comparison: Comparison::Below,
            threshold_s: 2.0,
        };
        assert!(!holds(&t, &m));
        // The first to hold ends the subtask (`or` is a list).
        let until = [t, d(10.01), w];
        assert_eq!(
            Armed::at_start(&until, &m).first_firing(&until, &m),
            Some(2)
        );
    }

    #[test]
    fn a_transition_already_true_at_the_start_waits_until_it_was_false() {
        let force_above = |threshold_n| Termination::Force {
            direction: Some(Vector3::new(0.0, 0.0, -1.0)),
            comparison: Comparison::AtLeast,
            threshold_n,
            after_mm: None,
        };
        let at = |fz_n: f64, x_mm: f64| Measured {
            position_mm: Vector3::new(x_mm, 0.0, 0.0),
            force_n: Vector3::new(0.0, 0.0, fz_n),
            velocity_mm_s: Vector3::zeros(),
            start_mm: Vector3::zeros(),
            elapsed_s: 0.0,
        };
        let until = [
            force_above(1.0),
            Termination::Distance {
                comparison: Comparison::AtLeast,
                threshold_mm: 50.0,
            },
        ];
        // Starts pressing down 2 N (the contact the last subtask ended on).
        let mut armed = Armed::at_start(&until, &at(-2.0, 0.0));
        assert_eq!(armed.first_firing(&until, &at(-2.0, 1.0)), None);
        // Lifts off: armed; touches down again: fires.
        assert_eq!(armed.first_firing(&until, &at(0.0, 5.0)), None);
        assert_eq!(armed.first_firing(&until, &at(-1.2, 9.0)), Some(0));
        // A place is not a transition: the distance ends it whenever it holds.
        let mut armed = Armed::at_start(&until, &at(-2.0, 60.0));
        assert_eq!(armed.first_firing(&until, &at(-2.0, 60.0)), Some(1));
        // Not holding at the start: a plain threshold.
        let mut armed = Armed::at_start(&until, &at(0.0, 0.0));
        assert_eq!(armed.first_firing(&until, &at(-1.0, 1.0)), Some(0));
    }

    #[test]
    fn velocity_estimate_converges_to_a_constant_speed() {
        let mut e = VelocityEstimate::new(0.01);
        // 20 mm/s along y sampled at 1 kHz for 0.2 s = 20 time constants.
        for k in 0..=200 {
            e.update(k * 1000, Vector3::new(0.0, 0.02 * k as f64, 0.0));
        }
        assert!((e.velocity_mm_s() - Vector3::new(0.0, 20.0, 0.0)).norm() < 1e-6);
    }
}
