//! The contact-loss rule (thesis §5.2), once for the checker and the
//! backends: while the compliance presses the tool into a contact with the
//! reference beyond it, the tool gains velocity along the press only when
//! the constraint gives way. So a rising velocity along the press means the
//! pressed contact was lost, and a robot that senses no velocity can still
//! tell it from a contact input that goes off.

use super::{Comparison, Subtask, Termination};
use nalgebra::Vector3;

/// How far a velocity predicate's direction may be from the press, deg.
pub const CONTACT_LOSS_MAX_ANGLE_DEG: f64 = 10.0;

impl Subtask {
    /// The unit direction the compliance presses in: its nominal force's.
    pub fn press_direction(&self) -> Option<Vector3<f64>> {
        self.compliance
            .as_ref()
            .and_then(|c| c.nominal_force_n)
            .and_then(|f| f.try_normalize(1e-9))
    }

    /// Whether `term` can only mean that the pressed contact was lost: a
    /// rising velocity within [`CONTACT_LOSS_MAX_ANGLE_DEG`] of the press.
    pub fn is_contact_loss(&self, term: &Termination) -> bool {
        let Termination::Velocity {
            direction: Some(d),
            comparison: Comparison::Above | Comparison::AtLeast,
            ..
        } = term
        else {
            return false;
        };
        let cos = CONTACT_LOSS_MAX_ANGLE_DEG.to_radians().cos();
        self.press_direction()
            .is_some_and(|p| p.dot(d) >= cos * d.norm())
    }
}

#[cfg(test)]
mod tests {
    use crate::plan::{lower, Step};

    /// The first subtask's `until` is contact loss, for a press along -x.
    fn loss(comply: &str, until: &str) -> bool {
        let src = format!(
            "task t {{\n  guarded side {{\n{comply}    move along [0, 0, 1]\n    speed 10 mm/s\n    until {until}\n  }}\n}}\n"
        );
        let parsed = crate::parse(&src);
        let plan = lower(&parsed.file, &src).expect("lowers");
        let Some(Step::Subtask(s)) = plan.steps.first() else {
            panic!("no subtask")
        };
        s.is_contact_loss(&s.until[0])
    }

    const PRESS_X: &str =
        "    comply in surface(normal [-1, 0, 0]) {\n      force 4 N along normal\n    }\n";

    /// A direction `deg` degrees from -x, in the x-y plane.
    fn off_x(deg: f64) -> String {
        let (s, c) = deg.to_radians().sin_cos();
        format!("velocity along [{:.5}, {:.5}, 0] > 6 mm/s", -c, s)
    }

    #[test]
    fn a_rising_velocity_within_ten_degrees_of_the_press() {
        assert!(loss(PRESS_X, &off_x(0.0)));
        assert!(loss(PRESS_X, &off_x(9.5)));
        assert!(!loss(PRESS_X, &off_x(10.5)));
        assert!(!loss(PRESS_X, &off_x(180.0)));
    }

    #[test]
    fn not_a_falling_velocity_nor_without_a_press() {
        assert!(!loss(PRESS_X, "velocity along [-1, 0, 0] < 6 mm/s"));
        assert!(!loss(PRESS_X, "force along [-1, 0, 0] > 6 N"));
        assert!(!loss("", "velocity along [-1, 0, 0] > 6 mm/s"));
        let no_force =
            "    comply in surface(normal [-1, 0, 0]) {\n      stiffness x >= 1 N/mm\n    }\n";
        assert!(!loss(no_force, "velocity along [-1, 0, 0] > 6 mm/s"));
    }
}
