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

/// Where the direction's measurement starts, and where the detected
/// direction replaces the nominal one, as fractions of d_start: the
/// thesis needs only "a measurable distance (less than d_start)", and the
/// force drifts by k·d·sin φ until the switch, so the sooner the better;
/// but the settling into the contact after it is first touched must be
/// over, and a baseline of d_start/4 from d_start/4 was not (the example
/// lid_on_box task missed its goal at the range's corners by 0.5 mm).
const MEASURE_FROM: f64 = 0.375;
const SWITCH_AT: f64 = 0.75;

/// Where the first stage of one subtask is.
#[derive(Debug, Clone, PartialEq)]
pub struct TwoStage {
    d_start_mm: f64,
    /// The script's direction of motion (world): progress is measured
    /// along it, so a descent onto the surface at the start (free motion
    /// ended above it) is neither travel nor part of the direction.
    nominal: Vector3<f64>,
    /// Where the robot was at MEASURE_FROM·d_start: the direction is
    /// measured from there, past the settling into the contact.
    from_mm: Option<Vector3<f64>>,
    done: bool,
}

impl TwoStage {
    /// The two-stage controller of a subtask that moves in a straight line
    /// under compliance with `d_start` evidence (an ambiguous state, or a
    /// surface moved along one direction); None otherwise.
    pub fn of(subtask: &Subtask) -> Option<TwoStage> {
        let d_start_mm = *subtask.evidence.get("d_start")?;
        let Motion::Along { direction } = subtask.motion else {
            return None;
        };
        (subtask.compliance.is_some() && d_start_mm > 0.0).then_some(TwoStage {
            d_start_mm,
            nominal: direction,
            from_mm: None,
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
        let travelled = (position_mm - start_mm).dot(&self.nominal);
        if self.from_mm.is_none() && travelled >= MEASURE_FROM * self.d_start_mm {
            self.from_mm = Some(position_mm);
        }
        let from = self.from_mm?;
        if travelled < SWITCH_AT * self.d_start_mm {
            return None;
        }
        self.done = true;
        (position_mm - from).try_normalize(1e-9)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn first_stage_of_10_mm_along_x() -> TwoStage {
        TwoStage {
            d_start_mm: 10.0,
            nominal: Vector3::x(),
            from_mm: None,
            done: false,
        }
    }

    #[test]
    fn the_direction_is_measured_from_three_eighths_to_three_quarters_of_d_start() {
        let mut s = first_stage_of_10_mm_along_x();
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

    #[test]
    fn a_descent_onto_the_surface_is_not_part_of_the_direction() {
        let mut s = first_stage_of_10_mm_along_x();
        let start = Vector3::zeros();
        // Lands 12 mm below the start (the free motion before ended above
        // the surface), then slides along x tilted 1° towards −z.
        let tilt = 1f64.to_radians();
        let path = (0..120)
            .map(|k| Vector3::new(0.0, 0.0, -0.1 * k as f64))
            .chain((0..200).map(|k| {
                let s_mm = 0.1 * k as f64;
                Vector3::new(s_mm * tilt.cos(), 0.0, -12.0 - s_mm * tilt.sin())
            }));
        let detected = path.filter_map(|p| s.observe(start, p)).next();
        let expected = Vector3::new(tilt.cos(), 0.0, -tilt.sin());
        let d = detected.expect("detected");
        assert!(d.angle(&expected) < 1e-9, "{d}");
    }
}
