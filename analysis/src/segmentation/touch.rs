//! The instant a moving part meets a new surface (Fig. 4.1b), from the
//! force along its motion.
//!
//! Before the touch the part slides, and the force along its direction of
//! motion v̂ is the friction part of eq. 3.5, f_f = (fᵀv̂)v̂, which changes
//! only slowly. From the touch on the new surface holds the part while the
//! hand goes on at its reference speed: a demonstrator reacts to a touch no
//! sooner than a reaction time later (§5.3; a simple reaction time to touch
//! is 0.1–0.2 s), so for that long the hand presses on and the force along
//! v̂ grows as K v_ref t (the model of App. V, eq. AV.9), leaving the friction
//! cone about f̂_c,prev (eq. 4.3). The touch is the vertex of a continuous
//! broken line fitted to fᵀv̂: the force's own trend before it, a steeper
//! rise after it. The components across v̂ are left out: in a two-constraint
//! state the demonstrator's push swings about the edge (Fig. 3.13), which
//! bends them without any change of contact.

use nalgebra::{Matrix3, Vector3};

use crate::contact::forces::ContactSample;

/// Where to look for a touch and what counts as one.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TouchSearch {
    /// Samples of the old state's force trend that the fit uses before the
    /// earliest vertex it considers.
    pub before_samples: usize,
    /// Samples the hand presses on after a touch before it can react
    /// (the shortest reaction time); the fit uses this many after the
    /// latest vertex it considers.
    pub reaction_samples: usize,
    /// Below this rise of fᵀv̂ over the reaction time beyond the old trend
    /// the change is no touch (the fitted trend of a few samples carries
    /// ~0.2 N of noise), N.
    pub min_rise_n: f64,
}

/// The first sample of a new contact whose vertex lies in `lo..=hi`
/// (sample indices; the touch happens between the vertex's samples, and
/// the first sample after it is the first in contact), for a part that
/// moved along `direction` before it. Fits use samples in `first..end`.
/// `None` when the force along the motion nowhere starts to rise by
/// `min_rise_n` over the reaction time.
///
/// A stop may hold more than the touch (a pause before it, the press and
/// the easing back after it): the first vertex from `lo` on whose own
/// neighbourhood shows the rise is taken, and then placed to a tenth of a
/// sample by one fit over a window that is the same for every vertex
/// tried.
pub fn touch_onset(
    samples: &[ContactSample],
    direction: &Vector3<f64>,
    first: usize,
    lo: usize,
    hi: usize,
    end: usize,
    s: &TouchSearch,
) -> Option<usize> {
    let end = end.min(samples.len());
    let along: Vec<f64> = samples[..end]
        .iter()
        .map(|x| x.force_n.dot(direction))
        .collect();
    let lo = lo.max(first + s.before_samples.min(3));
    let hi = hi.min(end.saturating_sub(s.reaction_samples.min(3) + 1));
    let window = |v: usize, half: usize| {
        let a = first.max(v.saturating_sub(s.before_samples + half));
        (a, end.min(v + s.reaction_samples + half + 1))
    };
    let reaction = s.reaction_samples as f64;
    // A touch: the force along the motion grows after the vertex, and
    // faster than before it.
    let rises = |fit: Option<(f64, f64, f64)>| {
        fit.is_some_and(|(_, after, change)| {
            let before = after - change;
            after * reaction >= s.min_rise_n
                && change * reaction >= s.min_rise_n
                && before * reaction > -s.min_rise_n
        })
    };
    let near = (lo..=hi).find(|&v| {
        let (a, b) = window(v, 0);
        rises(broken_line(&along[a..b], a, v as f64))
    })?;
    // Within a sample or two of it, on one window.
    let (lo, hi) = (near.saturating_sub(2).max(lo), (near + 2).min(hi));
    let (a, b) = window(near, 2);
    let steps = (hi - lo) * 10;
    let (vertex, fit) = (0..=steps)
        .map(|i| lo as f64 + i as f64 / 10.0)
        .filter_map(|v| broken_line(&along[a..b], a, v).map(|fit| (v, fit)))
        .min_by(|x, y| x.1 .0.total_cmp(&y.1 .0))?;
    rises(Some(fit)).then(|| (vertex.floor() as usize + 1).min(end.saturating_sub(1)))
}

/// Least-squares continuous broken line y = c₀ + c₁ min(k − v, 0) +
/// c₂ max(k − v, 0) through `y` (sample k = `a` + index) with its vertex at
/// `v`: the squared residual, the slope after the vertex c₂ and the change
/// of slope c₂ − c₁.
fn broken_line(y: &[f64], a: usize, vertex: f64) -> Option<(f64, f64, f64)> {
    let mut normal = Matrix3::<f64>::zeros();
    let mut rhs = Vector3::zeros();
    let mut syy = 0.0;
    for (i, &v) in y.iter().enumerate() {
        let d = (a + i) as f64 - vertex;
        let x = Vector3::new(1.0, d.min(0.0), d.max(0.0));
        normal += x * x.transpose();
        rhs += x * v;
        syy += v * v;
    }
    let beta = normal.try_inverse()? * rhs;
    Some((syy - beta.dot(&rhs), beta[2], beta[2] - beta[1]))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sample(k: usize, f: Vector3<f64>) -> ContactSample {
        ContactSample::with_force(k as f64 / 37.0, f, true)
    }

    const SEARCH: TouchSearch = TouchSearch {
        before_samples: 6,
        reaction_samples: 4,
        min_rise_n: 1.0,
    };

    /// Sliding along +x with 4 N of friction while the push across the
    /// motion swings (y grows quadratically, as a sweep bends it), then a
    /// wall met at t = 40.3 samples: from there the force along x grows by
    /// 0.8 N per sample (K v_ref / rate). The first sample in contact is 41.
    fn wall_at_40_3() -> Vec<ContactSample> {
        (0..60)
            .map(|k| {
                let t = k as f64;
                let press = 0.8 * (t - 40.3).max(0.0);
                let swing = 0.02 * (t - 30.0).powi(2);
                sample(k, Vector3::new(4.0 + press, -2.0 - swing, -9.0))
            })
            .collect()
    }

    #[test]
    fn the_first_sample_after_the_touch_is_found_whatever_the_push_across() {
        let samples = wall_at_40_3();
        for (lo, hi) in [(35, 43), (38, 41), (40, 46)] {
            let got = touch_onset(&samples, &Vector3::x(), 0, lo, hi, 60, &SEARCH);
            assert_eq!(got, Some(41), "vertex searched in {lo}..={hi}");
        }
    }

    #[test]
    fn no_touch_when_the_force_along_the_motion_does_not_rise() {
        // The same swing across the motion and no wall; then a hand that
        // stops pushing (the force along the motion falls): a pause.
        let samples: Vec<ContactSample> = (0..60)
            .map(|k| {
                let t = k as f64;
                let ease = 0.5 * (t - 40.0).max(0.0);
                let swing = 0.02 * (t - 30.0).powi(2);
                sample(k, Vector3::new(4.0 - ease, -2.0 - swing, -9.0))
            })
            .collect();
        assert_eq!(
            touch_onset(&samples, &Vector3::x(), 0, 35, 45, 60, &SEARCH),
            None
        );
        // Looking along y instead, the swing alone is no touch either.
        let samples = wall_at_40_3();
        assert_eq!(
            touch_onset(&samples, &Vector3::y(), 0, 35, 45, 60, &SEARCH),
            None
        );
    }

    #[test]
    fn a_pause_before_the_touch_is_passed_over() {
        // Friction 2.4 N along the motion; a pause from sample 20 (the hand
        // stops and the part sticks, the compliant hand still holding most
        // of its push: 2.2 N), the hand going on from 44 (back to 2.4 N),
        // the floor met at t = 46.6: the first sample in contact is 47,
        // though the stop began at 20. (A hand that relaxed in the pause
        // and pushed again to break the sticking would look like a touch
        // where it started again, two samples early here.)
        let samples: Vec<ContactSample> = (0..70)
            .map(|k| {
                let t = k as f64;
                let along = match k {
                    0..=19 => 2.4,
                    20..=43 => 2.2,
                    _ => 2.4 + 1.0 * (t - 46.6).max(0.0),
                };
                sample(k, Vector3::new(along.min(9.0), 0.3, -6.0))
            })
            .collect();
        let got = touch_onset(&samples, &Vector3::x(), 0, 16, 60, 70, &SEARCH);
        assert_eq!(got, Some(47));
    }

    #[test]
    fn the_end_of_a_push_that_eases_off_is_no_touch() {
        // At rest after a distance: the push along the old motion eases
        // from 5 N to 0.4 N over 6 samples (the next subtask's push builds
        // up) and then creeps up by 0.4 N a sample: its slope turns
        // upwards, but a part at rest whose force was falling met nothing.
        let samples: Vec<ContactSample> = (0..50)
            .map(|k| {
                let t = k as f64;
                let along = if k < 20 {
                    5.0
                } else if k < 26 {
                    5.0 - 0.77 * (t - 19.0)
                } else {
                    0.4 + 0.4 * (t - 26.0).min(3.0)
                };
                sample(k, Vector3::new(0.0, along, -6.0))
            })
            .collect();
        assert_eq!(
            touch_onset(&samples, &Vector3::y(), 0, 10, 40, 50, &SEARCH),
            None
        );
    }
}
