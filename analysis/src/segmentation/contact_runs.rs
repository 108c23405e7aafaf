//! Where the task is and where the part touches the workpiece (thesis §4.2,
//! §4.4): the task runs from the gripper closing to its opening, contact is
//! a force magnitude above the noise level after gravity removal, and
//! bounces (contact lost and regained within 0.3 s) are one transition.

use nalgebra::Vector3;
use phd_demo::Sample;

/// The task span: the first run of samples with the gripper closed
/// (§4.2: "any opening or closing of the gripper indicates the beginning
/// and end of the task"). A recording whose gripper never closes is taken
/// whole: a gripper without a pressure sensor reads open throughout.
pub fn task_span(samples: &[Sample]) -> (usize, usize) {
    match samples.iter().position(|s| s.grip_closed) {
        Some(start) => {
            let len = samples[start..]
                .iter()
                .position(|s| !s.grip_closed)
                .unwrap_or(samples.len() - start);
            (start, start + len)
        }
        None => (0, samples.len()),
    }
}

/// Thresholds of the contact test.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ContactThresholds {
    /// |f| above which a sample is certainly in contact, N.
    pub contact_force_n: f64,
    /// |f| above which a sample next to a contact still belongs to it, N:
    /// the force of a new contact rises over a sample or two, and the
    /// noise alone rarely reaches this level (hysteresis).
    pub onset_force_n: f64,
    /// Free gaps shorter than this between contacts are bounces (§4.4), s.
    pub bounce_s: f64,
    /// Contacts shorter than this between free motions (after the bounce
    /// merge) are grazes, s: no controller acts in a few samples, and the
    /// thesis's free-motion analysis (Ch. 2) keeps the path off the
    /// obstacle anyway.
    pub min_contact_s: f64,
}

/// Contact (true) or free motion of every sample of `forces` (contact
/// forces, gravity removed), sampled at `times_s`.
pub fn contact_mask(forces: &[Vector3<f64>], times_s: &[f64], th: &ContactThresholds) -> Vec<bool> {
    let n = forces.len();
    let mut mask: Vec<bool> = forces
        .iter()
        .map(|f| f.norm() > th.contact_force_n)
        .collect();
    // Hysteresis: grow each contact over neighbours above the onset level.
    for k in 1..n {
        if mask[k - 1] && !mask[k] && forces[k].norm() > th.onset_force_n {
            mask[k] = true;
        }
    }
    for k in (0..n.saturating_sub(1)).rev() {
        if mask[k + 1] && !mask[k] && forces[k].norm() > th.onset_force_n {
            mask[k] = true;
        }
    }
    // §4.4: "any number of transitions between unconstrained motion and
    // constrained motion, that occurred within a short period of time, were
    // treated as a single contact state transition" (0.3 s): free gaps
    // shorter than that between two contacts are filled. The contact starts
    // at its first touch, as the simulator's ground truth labels it.
    let mut k = 0;
    while k < n {
        if mask[k] {
            k += 1;
            continue;
        }
        let gap_start = k;
        while k < n && !mask[k] {
            k += 1;
        }
        // The gap lasts from its first free sample to its last: a sensor
        // that sees the contact only above its noise shortens each contact
        // and lengthens each gap by up to a sample at either end.
        let bounded = gap_start > 0 && k < n;
        if bounded && times_s[k - 1] - times_s[gap_start] < th.bounce_s {
            mask[gap_start..k].iter_mut().for_each(|m| *m = true);
        }
    }
    for (start, end, contact) in runs(&mask) {
        if contact && times_s[end - 1] - times_s[start] < th.min_contact_s {
            mask[start..end].iter_mut().for_each(|m| *m = false);
        }
    }
    mask
}

/// Maximal runs of equal values, as `(start, end, value)` with `end`
/// exclusive.
pub fn runs(mask: &[bool]) -> Vec<(usize, usize, bool)> {
    let mut out = Vec::new();
    let mut start = 0;
    for k in 1..=mask.len() {
        if k == mask.len() || mask[k] != mask[start] {
            out.push((start, k, mask[start]));
            start = k;
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn forces(magnitudes: &[f64]) -> Vec<Vector3<f64>> {
        magnitudes
            .iter()
            .map(|m| Vector3::new(0.0, 0.0, -m))
            .collect()
    }

    #[test]
    fn a_bounce_shorter_than_the_merge_period_is_one_contact() {
        // 10 Hz: contact, 0.2 s off (a bounce), contact; then 0.5 s off.
        let f = forces(&[
            0.0, 0.0, 3.0, 3.0, 0.0, 0.0, 3.0, 3.0, 0.0, 0.0, 0.0, 0.0, 0.0, 3.0,
        ]);
        let t: Vec<f64> = (0..f.len()).map(|k| k as f64 * 0.1).collect();
        let th = ContactThresholds {
            contact_force_n: 1.0,
            onset_force_n: 0.5,
            bounce_s: 0.3,
            min_contact_s: 0.0,
        };
        let r = runs(&contact_mask(&f, &t, &th));
        assert_eq!(
            r,
            vec![(0, 2, false), (2, 8, true), (8, 13, false), (13, 14, true)]
        );
    }

    #[test]
    fn the_onset_level_extends_a_contact_but_does_not_start_one() {
        let f = forces(&[0.2, 0.7, 2.0, 0.7, 0.2, 0.7, 0.2]);
        let t: Vec<f64> = (0..f.len()).map(|k| k as f64).collect();
        let th = ContactThresholds {
            contact_force_n: 1.0,
            onset_force_n: 0.5,
            bounce_s: 0.3,
            min_contact_s: 0.0,
        };
        let mask = contact_mask(&f, &t, &th);
        assert_eq!(mask, vec![false, true, true, true, false, false, false]);
    }

    #[test]
    fn an_isolated_graze_is_free_motion() {
        let f = forces(&[0.0, 0.0, 2.0, 0.0, 0.0, 0.0, 0.0, 2.0, 2.0, 2.0, 2.0]);
        let t: Vec<f64> = (0..f.len()).map(|k| k as f64 * 0.1).collect();
        let th = ContactThresholds {
            contact_force_n: 1.0,
            onset_force_n: 0.5,
            bounce_s: 0.3,
            min_contact_s: 0.15,
        };
        let r = runs(&contact_mask(&f, &t, &th));
        assert_eq!(r, vec![(0, 7, false), (7, 11, true)]);
    }

    #[test]
    fn the_task_is_the_first_closed_gripper_run() {
        let s = |g| Sample {
            t_s: 0.0,
            position_mm: [0.0; 3],
            force_n: [0.0; 3],
            grip_closed: g,
        };
        let samples = [s(false), s(true), s(true), s(false), s(true)];
        assert_eq!(task_span(&samples), (1, 3));
        assert_eq!(task_span(&[s(false), s(false)]), (0, 2));
    }
}
