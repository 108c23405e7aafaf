//! Where a part that slowed into a stop comes to rest. A demonstrator who
//! ends a subtask at a distance it knows slows down into it (§5.3: for a
//! type 2 termination "the speed of the demonstrator's reference
//! trajectory will drop"), so the positions do not stop at a corner: a
//! constant-velocity model puts the stop inside the deceleration. The
//! model here is the simplest one that slows: cruise at v, a constant
//! deceleration over T samples to rest at c, still from c on (T = 0 is the
//! abrupt stop of a touch).

use nalgebra::Vector3;

use crate::contact::forces::ContactSample;

/// The rest onset c in `lo..hi` of the positions in `a..b` (with
/// `a <= lo`, `hi <= b`), for decelerations of up to `max_braking`
/// samples, fitted by least squares per component with c and T shared.
pub fn rest_onset(
    samples: &[ContactSample],
    a: usize,
    b: usize,
    lo: usize,
    hi: usize,
    max_braking: usize,
) -> Option<usize> {
    let b = b.min(samples.len());
    let mut best: Option<(f64, usize)> = None;
    for c in lo.max(a + 2)..hi.min(b) {
        for t in 0..=max_braking.min(c - a - 1) {
            let Some(sse) = residual(&samples[a..b], a, c, t) else {
                continue;
            };
            if best.is_none_or(|(e, _)| sse < e) {
                best = Some((sse, c));
            }
        }
    }
    best.map(|(_, c)| c)
}

/// Displacement from the rest position per unit cruise speed at sample k:
/// p(k) = p_c + v g(k).
fn shape(k: usize, c: usize, t: usize) -> f64 {
    if k >= c {
        return 0.0;
    }
    let before = (c - k) as f64;
    let t = t as f64;
    if before >= t {
        // Cruising: the braking covers v T / 2.
        -(before - 0.5 * t)
    } else {
        -before * before / (2.0 * t)
    }
}

/// Squared residual of the fit p = p_c + v g(k) over `window` (sample k =
/// `a` + index), summed over the three components.
fn residual(window: &[ContactSample], a: usize, c: usize, t: usize) -> Option<f64> {
    let (mut n, mut sg, mut sgg) = (0.0, 0.0, 0.0);
    let (mut sy, mut sgy, mut syy) = (Vector3::zeros(), Vector3::zeros(), Vector3::zeros());
    for (i, s) in window.iter().enumerate() {
        let g = shape(a + i, c, t);
        let y = s.position_mm;
        n += 1.0;
        sg += g;
        sgg += g * g;
        sy += y;
        sgy += g * y;
        syy += y.component_mul(&y);
    }
    let det = n * sgg - sg * sg;
    if det.abs() < 1e-9 {
        return None;
    }
    let mut sse = 0.0;
    for axis in 0..3 {
        let p_c = (sgg * sy[axis] - sg * sgy[axis]) / det;
        let v = (n * sgy[axis] - sg * sy[axis]) / det;
        sse += syy[axis] - p_c * sy[axis] - v * sgy[axis];
    }
    Some(sse)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn at(k: usize, x: f64) -> ContactSample {
        ContactSample {
            t_s: k as f64 / 37.0,
            position_mm: Vector3::new(3.0, x, 12.5),
            force_n: Vector3::zeros(),
            velocity_mm_per_s: Vector3::zeros(),
            friction_n: Vector3::zeros(),
            constraint_n: Vector3::zeros(),
            moving: true,
        }
    }

    #[test]
    fn a_part_that_slows_into_a_stop_rests_where_the_deceleration_ends() {
        // 0.7 mm a sample until sample 20, then a constant deceleration to
        // rest at sample 32 (v² ∝ the distance left), still afterwards.
        let samples: Vec<ContactSample> = (0..50)
            .map(|k| {
                let x = match k {
                    0..=20 => 0.7 * k as f64,
                    21..=31 => {
                        let u = (k - 20) as f64;
                        14.0 + 0.7 * u - 0.7 * u * u / 24.0
                    }
                    _ => 14.0 + 0.7 * 6.0,
                };
                at(k, x)
            })
            .collect();
        assert_eq!(rest_onset(&samples, 5, 50, 15, 45, 18), Some(32));
    }

    #[test]
    fn an_abrupt_stop_rests_at_once() {
        let samples: Vec<ContactSample> = (0..40).map(|k| at(k, 0.9 * k.min(25) as f64)).collect();
        assert_eq!(rest_onset(&samples, 5, 40, 15, 35, 18), Some(25));
    }
}
