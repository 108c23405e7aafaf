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
/// `None` when the force along the motion does not rise by
/// `min_rise_n` beyond its trend.
pub fn touch_onset(
    samples: &[ContactSample],
    direction: &Vector3<f64>,
    first: usize,
    lo: usize,
    hi: usize,
    end: usize,
    s: &TouchSearch,
) -> Option<usize> {
    let a = first.max(lo.saturating_sub(s.before_samples));
    let b = end.min(hi + s.reaction_samples + 1).min(samples.len());
    if b < a + s.before_samples.min(3) + s.reaction_samples.min(3) || hi < lo {
        return None;
    }
    let along: Vec<f64> = samples[a..b]
        .iter()
        .map(|x| x.force_n.dot(direction))
        .collect();
    // Vertices on a grid of a tenth of a sample: the touch falls anywhere
    // between two samples, and the first sample in contact is the one after.
    let steps = (hi - lo) * 10;
    let mut best: Option<(f64, f64, f64)> = None;
    for i in 0..=steps {
        let vertex = lo as f64 + i as f64 / 10.0;
        let Some((sse, rise_per_sample)) = broken_line(&along, a, vertex) else {
            continue;
        };
        if best.is_none_or(|(e, _, _)| sse < e) {
            best = Some((sse, vertex, rise_per_sample));
        }
    }
    let (_, vertex, rise) = best?;
    let rise_n = rise * s.reaction_samples as f64;
    (rise_n >= s.min_rise_n).then(|| (vertex.floor() as usize + 1).min(end.saturating_sub(1)))
}

/// Least-squares continuous broken line y = c₀ + c₁ min(k − v, 0) +
/// c₂ max(k − v, 0) through `y` (sample k = `a` + index) with its vertex at
/// `v`: the squared residual and the change of slope c₂ − c₁.
fn broken_line(y: &[f64], a: usize, vertex: f64) -> Option<(f64, f64)> {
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
    Some((syy - beta.dot(&rhs), beta[2] - beta[1]))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sample(k: usize, f: Vector3<f64>) -> ContactSample {
        ContactSample {
            t_s: k as f64 / 37.0,
            position_mm: Vector3::zeros(),
            force_n: f,
            velocity_mm_per_s: Vector3::zeros(),
            friction_n: Vector3::zeros(),
            constraint_n: f,
            moving: true,
        }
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
}
