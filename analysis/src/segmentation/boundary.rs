//! Where exactly a subtask ends. The loop of Fig. 4.2 cuts where its test
//! first fails, which is late: a mean angle or a line error needs several
//! samples past a change to exceed its threshold, and a stop at a new
//! contact is consistent with both states until the part moves again.
//! The part usually stops where it meets a new surface (§4.2.1: "possible
//! (and indeed likely)"), and a demonstrator who ends a subtask by distance
//! stops before turning: the cut moves back to the onset of the first stop
//! before it after which the motion turns: to the touch in that stop when
//! the force along the motion shows one (touch.rs), else to where the part
//! came to rest (braking.rs: a stop at a distance shows no touch, and the
//! demonstrator slows into it); without a stop, to the corner where the
//! path turns; otherwise to the onset of the largest change of the
//! measured force, which a new contact causes within a few samples
//! (Fig. 4.1b).

use nalgebra::Vector3;

use super::braking::rest_onset;
use super::primary::LineAccumulator;
use super::touch::{touch_onset, TouchSearch};
use crate::contact::forces::ContactSample;

/// Parameters of the search.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RefineParams {
    /// How far back from the loop's cut the change may lie, samples.
    pub window_samples: usize,
    /// Samples in each of the two means whose difference measures the
    /// change of force.
    pub half_width: usize,
    /// A change of the mean force smaller than this is no contact change
    /// (the force noise of a 3-sample mean is ~0.2 N), N.
    pub min_change_n: f64,
    /// Samples of steady force (or motion) before a change that the onset
    /// fit uses.
    pub steady_samples: usize,
    /// Below this speed the part is stopping, mm/s.
    pub stop_speed_mm_per_s: f64,
    /// The motion before and after a stop turns by more than this at a
    /// transition, rad.
    pub turn_angle_rad: f64,
    /// Travel below which a stretch of positions has no direction, mm.
    pub min_travel_mm: f64,
    /// How a touch is told from the force at a stop (touch.rs).
    pub touch: TouchSearch,
    /// How far before the stop found from the positions the touch may
    /// lie, samples; it may lie anywhere in the stop after it (a pause
    /// before the touch, or a part the press slid along the new surface,
    /// merges two stops into one).
    pub touch_back_samples: usize,
    /// The longest deceleration into a stop at a distance, samples.
    pub max_braking_samples: usize,
}

/// The refined cut between a subtask starting at `start` and the next one
/// ending at `next_end`, from the loop's `cut`. Never earlier than
/// `start + min_len`, never at or past `next_end`.
pub fn refine(
    samples: &[ContactSample],
    start: usize,
    cut: usize,
    next_end: usize,
    min_len: usize,
    p: &RefineParams,
) -> usize {
    let lo = (start + min_len).max(cut.saturating_sub(p.window_samples));
    let hi = (cut + p.half_width).min(next_end.saturating_sub(1));
    if lo >= hi {
        return cut;
    }
    // Slow: below the stop speed, or, when no stop is that slow, below half
    // the subtask's median speed: the velocity fit spans 0.5 s, so a
    // hesitation of 0.15 s between two motions only dips the fitted speed.
    let mut speeds: Vec<f64> = (start..cut)
        .map(|k| samples[k].velocity_mm_per_s.norm())
        .collect();
    speeds.sort_by(f64::total_cmp);
    let typical = speeds.get(speeds.len() / 2).copied().unwrap_or(0.0);
    for stop_speed in [
        p.stop_speed_mm_per_s,
        p.stop_speed_mm_per_s.max(0.5 * typical),
    ] {
        if let Some(c) = turning_stop(samples, start, lo, hi, next_end, min_len, stop_speed, p) {
            return c;
        }
    }
    corner(samples, lo, (cut + p.steady_samples).min(next_end), p)
        .or_else(|| force_onset(samples, start, lo, hi, min_len, p))
        .unwrap_or(cut)
}

/// The corner of a path that turns without stopping: the split of `a..b`
/// into two least-squares lines with the smallest total error, if the two
/// lines differ by more than the turn angle.
fn corner(samples: &[ContactSample], a: usize, b: usize, p: &RefineParams) -> Option<usize> {
    let m = 4;
    if b < a + 2 * m {
        return None;
    }
    let line = |x: usize, y: usize| {
        let mut acc = LineAccumulator::new();
        (x..y).for_each(|k| acc.push(&samples[k].position_mm));
        acc.fit()
    };
    let (c, _) = ((a + m)..=(b - m))
        .map(|c| (c, line(a, c).0 + line(c, b).0))
        .min_by(|x, y| x.1.total_cmp(&y.1))?;
    let (d1, d2) = (line(a, c).1, line(c, b).1);
    let travel = |x: usize, y: usize| (samples[y - 1].position_mm - samples[x].position_mm).norm();
    let turned = d1.dot(&d2).abs().clamp(0.0, 1.0).acos() > p.turn_angle_rad;
    (turned && travel(a, c) >= p.min_travel_mm && travel(c, b) >= p.min_travel_mm).then_some(c)
}

/// The onset of the first stop in `lo..hi` (below `stop_speed`) after which
/// the motion turns.
#[allow(clippy::too_many_arguments)]
fn turning_stop(
    samples: &[ContactSample],
    start: usize,
    lo: usize,
    hi: usize,
    next_end: usize,
    min_len: usize,
    stop_speed: f64,
    p: &RefineParams,
) -> Option<usize> {
    let slow = |k: usize| samples[k].velocity_mm_per_s.norm() < stop_speed;
    // The end of this subtask comes after it has moved: the stop (and the
    // settling) that began it at the previous transition is passed over.
    let origin = samples[start].position_mm;
    let mut k = lo;
    while k < hi && (samples[k].position_mm - origin).norm() < 2.0 * p.min_travel_mm {
        k += 1;
    }
    while k < hi && slow(k) {
        k += 1;
    }
    while k < hi {
        if !slow(k) {
            k += 1;
            continue;
        }
        let s0 = k;
        while k < next_end && slow(k) {
            k += 1;
        }
        let e0 = k;
        let first = (start + min_len).max(s0.saturating_sub(p.steady_samples));
        // The part is still from c to the end of the slow stretch: a pause
        // merged into it earlier (slow creeping in between) is passed over
        // for the stillness that the next motion leaves.
        let c = stop_onset(samples, first, e0.max(s0 + 1));
        if turns(samples, start, c, e0, next_end, p) {
            // The positions carry 0.8 mm of noise against a stop of a mm
            // a sample; the force along the motion tells the instant of a
            // touch to a fraction of a sample (touch.rs). A stop that no
            // touch explains (a distance reached) stays where it is.
            let before = start.max(c.saturating_sub(p.steady_samples));
            let touch = motion_direction(samples, before, c, p).and_then(|d| {
                touch_onset(
                    samples,
                    &d,
                    start + min_len,
                    c.saturating_sub(p.touch_back_samples),
                    e0.max(c + 1),
                    next_end,
                    &p.touch,
                )
            });
            // A stop that no touch explains is where the demonstrator meant
            // to stop, and it may have slowed into it (braking.rs).
            let rest = || {
                rest_onset(
                    samples,
                    first,
                    e0.max(c + 1),
                    c.saturating_sub(2),
                    e0.max(c + 1),
                    p.max_braking_samples,
                )
            };
            return Some(touch.or_else(rest).unwrap_or(c));
        }
    }
    None
}

/// The motion before `c` and after `e` differ in direction.
fn turns(
    samples: &[ContactSample],
    start: usize,
    c: usize,
    e: usize,
    next_end: usize,
    p: &RefineParams,
) -> bool {
    let before = motion_direction(samples, start.max(c.saturating_sub(p.steady_samples)), c, p);
    let after = motion_direction(samples, e, (e + p.steady_samples).min(next_end), p);
    match (before, after) {
        (Some(b), Some(a)) => b.dot(&a).clamp(-1.0, 1.0).acos() > p.turn_angle_rad,
        _ => false,
    }
}

/// The direction of the least-squares line through the positions of
/// `a..b`, oriented along the travel; `None` when they barely move.
fn motion_direction(
    samples: &[ContactSample],
    a: usize,
    b: usize,
    p: &RefineParams,
) -> Option<Vector3<f64>> {
    if b < a + 4 {
        return None;
    }
    let travel = samples[b - 1].position_mm - samples[a].position_mm;
    if travel.norm() < p.min_travel_mm {
        return None;
    }
    let mut line = LineAccumulator::new();
    (a..b).for_each(|k| line.push(&samples[k].position_mm));
    let d = line.fit().1;
    Some(d * d.dot(&travel).signum())
}

/// The onset of the largest force change in `lo..hi`.
fn force_onset(
    samples: &[ContactSample],
    start: usize,
    lo: usize,
    hi: usize,
    min_len: usize,
    p: &RefineParams,
) -> Option<usize> {
    let h = p.half_width.max(1);
    if lo + 2 * h > hi {
        return None;
    }
    let force = |k: usize| samples[k].force_n;
    let mean = |a: usize, b: usize| (a..b).map(force).sum::<Vector3<f64>>() / (b - a) as f64;
    // The largest step of the force between two adjacent h-sample means.
    let mut best = (0.0, lo);
    for k in (lo + h)..=(hi - h) {
        let step = (mean(k, k + h) - mean(k - h, k)).norm();
        if step > best.0 {
            best = (step, k);
        }
    }
    let (step, peak) = best;
    (step >= p.min_change_n).then(|| {
        let a = (start + min_len).max(peak.saturating_sub(p.steady_samples));
        onset(samples, a, peak + h, |s| s.force_n, Hinge::Rising)
    })
}

/// Onset of a stop in `a..b`: positions moving at a constant velocity
/// until c, then still.
fn stop_onset(samples: &[ContactSample], a: usize, b: usize) -> usize {
    if b < a + 3 {
        return b.saturating_sub(1).max(a);
    }
    onset(samples, a, b, |s| s.position_mm, Hinge::Stopping)
}

/// Which side of the onset c is constant.
#[derive(Clone, Copy)]
enum Hinge {
    /// y = y₀ before c, y₀ + (k − c + 1) s from c on (a change starting).
    Rising,
    /// y = y₀ + (k − c) s before c, y₀ from c on (a motion stopping).
    Stopping,
}

/// The onset c in `a..b` of a hinge fitted by least squares per component
/// with c shared: the c minimising the squared residual.
fn onset(
    samples: &[ContactSample],
    a: usize,
    b: usize,
    value: impl Fn(&ContactSample) -> Vector3<f64>,
    hinge: Hinge,
) -> usize {
    let mut best = (f64::INFINITY, a);
    for c in (a + 1)..b {
        let mut sse = 0.0;
        for axis in 0..3 {
            // Regressors 1 and r_k; 2x2 normal equations.
            let (mut n, mut sr, mut srr, mut sy, mut sry, mut syy) = (0.0, 0.0, 0.0, 0.0, 0.0, 0.0);
            for (i, sample) in samples[a..b].iter().enumerate() {
                let k = a + i;
                let r = match hinge {
                    Hinge::Rising => (k + 1).saturating_sub(c) as f64,
                    Hinge::Stopping => -(c.saturating_sub(k) as f64),
                };
                let y = value(sample)[axis];
                n += 1.0;
                sr += r;
                srr += r * r;
                sy += y;
                sry += r * y;
                syy += y * y;
            }
            let det = n * srr - sr * sr;
            if det.abs() < 1e-12 {
                sse += syy - sy * sy / n;
                continue;
            }
            let y0 = (srr * sy - sr * sry) / det;
            let slope = (n * sry - sr * sy) / det;
            // Residual of a least-squares fit: Σy² − β·Xᵀy.
            sse += syy - y0 * sy - slope * sry;
        }
        if sse < best.0 {
            best = (sse, c);
        }
    }
    best.1
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sample(k: usize, f: Vector3<f64>) -> ContactSample {
        ContactSample::with_force(k as f64 / 37.0, f, false)
    }

    /// 37 Hz demonstration-like settings.
    fn params() -> RefineParams {
        RefineParams {
            window_samples: 40,
            half_width: 3,
            min_change_n: 1.0,
            steady_samples: 15,
            stop_speed_mm_per_s: 10.0,
            turn_angle_rad: 0.5,
            min_travel_mm: 3.0,
            touch: TouchSearch {
                before_samples: 6,
                reaction_samples: 4,
                min_rise_n: 1.0,
            },
            touch_back_samples: 4,
            max_braking_samples: 18,
        }
    }

    #[test]
    fn the_onset_of_a_force_ramp_is_found_to_the_sample() {
        // Steady 3 N down until sample 40, then a ramp of 0.8 N per sample
        // sideways: the onset is sample 40 whatever the loop's cut.
        let samples: Vec<ContactSample> = (0..80)
            .map(|k| {
                let ramp = if k >= 40 { 0.8 * (k - 39) as f64 } else { 0.0 };
                sample(k, Vector3::new(ramp.min(6.0), 0.0, -3.0))
            })
            .collect();
        let p = params();
        for cut in [52, 60, 70] {
            assert_eq!(refine(&samples, 0, cut, 80, 5, &p), 40, "cut {cut}");
        }
    }

    #[test]
    fn a_steady_force_leaves_the_cut_alone() {
        let samples: Vec<ContactSample> = (0..60)
            .map(|k| sample(k, Vector3::new(0.0, 0.0, -3.0)))
            .collect();
        let p = params();
        assert_eq!(refine(&samples, 0, 45, 60, 5, &p), 45);
    }
}
