//! Loop removal (thesis eq. 2.2): a trajectory that returns to a position it
//! already passed has the motion in between cut out, so that every
//! demonstration is an arc and two of them bound Jordan regions (§2.2.1).

use super::geometry::{add3, dot3, scale3, segment_intersection, sub3, P2, P3};

/// eq. 2.2 in the plane: `x'(s') = x(s) − {x(a < s < b) | x(a) = x(b)}`.
/// Each time the trajectory crosses its own past, the earliest crossed
/// segment and the crossing point close the loop and everything between is
/// dropped. Returns the loop-free polyline and the number of loops removed.
pub fn remove_loops_2d(points: &[P2]) -> (Vec<P2>, usize) {
    let mut out: Vec<P2> = Vec::with_capacity(points.len());
    let mut loops = 0;
    for &p in points {
        if out.last() == Some(&p) {
            continue;
        }
        let n = out.len();
        if n >= 3 {
            let a = out[n - 1];
            // Segments 0..n-2 end before the one that shares the vertex `a`.
            let hit = (0..n - 2)
                .find_map(|j| segment_intersection(out[j], out[j + 1], a, p).map(|(t, _)| (j, t)));
            if let Some((j, t)) = hit {
                let q = [
                    out[j][0] + t * (out[j + 1][0] - out[j][0]),
                    out[j][1] + t * (out[j + 1][1] - out[j][1]),
                ];
                out.truncate(j + 1);
                if out.last() != Some(&q) {
                    out.push(q);
                }
                loops += 1;
            }
        }
        if out.last() != Some(&p) {
            out.push(p);
        }
    }
    (out, loops)
}

/// Closest points of segments `p0p1` and `q0q1` in space: parameters
/// `(s, t)` in [0, 1] and the distance.
fn closest_parameters(p0: P3, p1: P3, q0: P3, q1: P3) -> (f64, f64, f64) {
    let d1 = sub3(p1, p0);
    let d2 = sub3(q1, q0);
    let r = sub3(p0, q0);
    let a = dot3(d1, d1);
    let e = dot3(d2, d2);
    let f = dot3(d2, r);
    let (s, t) = if a <= 1e-18 && e <= 1e-18 {
        (0.0, 0.0)
    } else if a <= 1e-18 {
        (0.0, (f / e).clamp(0.0, 1.0))
    } else {
        let c = dot3(d1, r);
        if e <= 1e-18 {
            ((-c / a).clamp(0.0, 1.0), 0.0)
        } else {
            let b = dot3(d1, d2);
            let denom = a * e - b * b;
            let mut s = if denom > 1e-18 {
                ((b * f - c * e) / denom).clamp(0.0, 1.0)
            } else {
                0.0
            };
            let mut t = (b * s + f) / e;
            if t < 0.0 {
                t = 0.0;
                s = (-c / a).clamp(0.0, 1.0);
            } else if t > 1.0 {
                t = 1.0;
                s = ((b - c) / a).clamp(0.0, 1.0);
            }
            (s, t)
        }
    };
    let cp = add3(p0, scale3(d1, s));
    let cq = add3(q0, scale3(d2, t));
    let d = sub3(cp, cq);
    (s, t, dot3(d, d).sqrt())
}

/// eq. 2.2 in space, where a trajectory never meets its past exactly: a
/// return within `tolerance_mm` of an earlier position, after travelling at
/// least four tolerances, closes a loop, cut at the earlier point.
pub fn remove_loops_3d(points: &[P3], tolerance_mm: f64) -> (Vec<P3>, usize) {
    let mut out: Vec<P3> = Vec::with_capacity(points.len());
    // Distance travelled at each vertex of `out`.
    let mut s_at: Vec<f64> = Vec::with_capacity(points.len());
    let mut loops = 0;
    for &p in points {
        if out.last() == Some(&p) {
            continue;
        }
        let n = out.len();
        if n >= 3 && tolerance_mm > 0.0 {
            let a = out[n - 1];
            let seg_len = dot3(sub3(p, a), sub3(p, a)).sqrt();
            let hit = (0..n - 2).find_map(|j| {
                let (sj, t, d) = closest_parameters(out[j], out[j + 1], a, p);
                let s_j = s_at[j] + sj * (s_at[j + 1] - s_at[j]);
                let s_new = s_at[n - 1] + t * seg_len;
                (d <= tolerance_mm && s_new - s_j >= 4.0 * tolerance_mm).then_some((j, sj))
            });
            if let Some((j, sj)) = hit {
                let q = add3(out[j], scale3(sub3(out[j + 1], out[j]), sj));
                let s_q = s_at[j] + sj * (s_at[j + 1] - s_at[j]);
                out.truncate(j + 1);
                s_at.truncate(j + 1);
                if out.last() != Some(&q) {
                    out.push(q);
                    s_at.push(s_q);
                }
                loops += 1;
            }
        }
        if out.last() != Some(&p) {
            let s = match (out.last(), s_at.last()) {
                (Some(&l), Some(&s)) => s + dot3(sub3(p, l), sub3(p, l)).sqrt(),
                _ => 0.0,
            };
            out.push(p);
            s_at.push(s);
        }
    }
    (out, loops)
}

/// The planar part of a 3D point.
pub fn planar(p: P3) -> P2 {
    [p[0], p[1]]
}
