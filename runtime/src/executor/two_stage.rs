//! The two-stage controller of thesis §3.5.2.3 (eq. 3.36): a straight move
//! under compliance follows the script's nominal direction for the first
//! `d_start` of travel; then the direction the robot was detected to move in
//! replaces it ("the detected directions of motion replace the nominal
//! directions, and are used to update the compliance controller reference
//! trajectory"). On a misaligned surface the nominal reference drifts into
//! or out of the surface by d·sin φ, and the force with it by k·d·sin φ;
//! the detected direction lies along the constraint, so past `d_start` the
//! force stays what the first stage gave.

use nalgebra::Vector3;
use phd_compiler::plan::{Motion, Subtask};

/// Where the first stage of one subtask is.
#[derive(Debug, Clone, PartialEq)]
pub struct TwoStage {
    d_start_mm: f64,
    /// Where the robot was at d_start/2: the direction is measured from
    /// there, past the settling into the contact at the start.
    halfway_mm: Option<Vector3<f64>>,
    done: bool,
}

impl TwoStage {
    /// The two-stage controller of a subtask that moves in a straight line
    /// under compliance with `d_start` evidence (an ambiguous state, or a
    /// surface moved along one direction); None otherwise.
    pub fn of(subtask: &Subtask) -> Option<TwoStage> {
        let d_start_mm = *subtask.evidence.get("d_start")?;
        let straight = matches!(subtask.motion, Motion::Along { .. });
        (straight && subtask.compliance.is_some() && d_start_mm > 0.0).then_some(TwoStage {
            d_start_mm,
            halfway_mm: None,
            done: false,
        })
    }

    /// Takes the measured position; returns the detected direction of
    /// motion once, on the cycle the first stage ends.
    pub fn observe(
        &mut self,
        start_mm: Vector3<f64>,
        position_mm: Vector3<f64>,
    ) -> Option<Vector3<f64>> {
        if self.done {
            return None;
        }
        let travelled = (position_mm - start_mm).norm();
        if self.halfway_mm.is_none() && travelled >= 0.5 * self.d_start_mm {
            self.halfway_mm = Some(position_mm);
        }
        let halfway = self.halfway_mm?;
        if travelled < self.d_start_mm {
            return None;
        }
        self.done = true;
        (position_mm - halfway).try_normalize(1e-9)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_direction_is_measured_over_the_second_half_of_the_first_stage() {
        let mut s = TwoStage {
            d_start_mm: 10.0,
            halfway_mm: None,
            done: false,
        };
        let start = Vector3::zeros();
        // Settles 1 mm into the contact (−y), then slides along x tilted
        // by 2° towards +z: the settling must not enter the direction.
        let tilt = 2f64.to_radians();
        let at = |s_mm: f64| Vector3::new(s_mm * tilt.cos(), -(s_mm.min(1.0)), s_mm * tilt.sin());
        let mut detected = None;
        for k in 0..200 {
            let d = s.observe(start, at(k as f64 * 0.1));
            if d.is_some() {
                assert!(detected.is_none(), "detected twice");
                detected = d;
            }
        }
        let d = detected.expect("detected");
        let expected = Vector3::new(tilt.cos(), 0.0, tilt.sin());
        assert!(d.angle(&expected) < 1e-9, "{d}");
    }
}
