//! The quadrant method of thesis App. III, the 3D baseline: a proposed
//! straight segment is inside the obstacle-free region while a
//! demonstration lies, beyond the buffer, in each of the four quadrants
//! around it (eq. AIII.5, AIII.2–AIII.4); the path is grown segment by
//! segment, each direction found by stepping diagonally away from the
//! quadrant that ran out first and halving the step on a repeat.
//!
//! Coverage here is exact for polylines: the piece of a demonstration
//! segment inside a buffered quadrant (a convex set) covers the range of x
//! it spans, so every covered x has a demonstration crossing its
//! cross-section plane in that quadrant.

use std::collections::HashSet;

use super::error::FreeSpaceError;
use super::geometry::{add3, cross3, dist3, dot3, norm3, scale3, sub3, P3};

/// A frame aligned with a proposed segment (Fig. AIII.2): `x` along it.
#[derive(Debug, Clone, Copy)]
pub struct SegmentFrame {
    pub origin: P3,
    pub x: P3,
    pub y: P3,
    pub z: P3,
}

impl SegmentFrame {
    /// Frame at `origin` with `x` along `dir`, `y` horizontal (world z as
    /// up unless `dir` is near vertical), turned by `roll_rad` about `x`.
    pub fn new(origin: P3, dir: P3, roll_rad: f64) -> SegmentFrame {
        let x = scale3(dir, 1.0 / norm3(dir));
        let up = if x[2].abs() < 0.9 {
            [0.0, 0.0, 1.0]
        } else {
            [0.0, 1.0, 0.0]
        };
        let y0 = cross3(up, x);
        let y0 = scale3(y0, 1.0 / norm3(y0));
        let z0 = cross3(x, y0);
        let (s, c) = roll_rad.sin_cos();
        SegmentFrame {
            origin,
            x,
            y: add3(scale3(y0, c), scale3(z0, s)),
            z: add3(scale3(y0, -s), scale3(z0, c)),
        }
    }

    pub fn local(&self, p: P3) -> P3 {
        let d = sub3(p, self.origin);
        [dot3(d, self.x), dot3(d, self.y), dot3(d, self.z)]
    }
}

/// Zones round start and target where the buffer is waived: `(centre,
/// radius)`.
pub type Zones = [(P3, f64); 2];

/// Radius round a proposed line within which demonstrations count for it.
pub const LOCAL_RADIUS_MM: f64 = 60.0;

/// The four buffered quadrants of eq. AIII.5 as `(sign y, sign z)`:
/// 1 = (−, +), 2 = (+, +), 3 = (+, −), 4 = (−, −).
const QUADRANTS: [(f64, f64); 4] = [(-1.0, 1.0), (1.0, 1.0), (1.0, -1.0), (-1.0, -1.0)];

/// Parameter range of `f0 + t (f1 − f0) ≥ b` within [t0, t1].
fn clip_half(f0: f64, f1: f64, b: f64, t: (f64, f64)) -> Option<(f64, f64)> {
    let (mut lo, mut hi) = t;
    let df = f1 - f0;
    if df.abs() < 1e-15 {
        return (f0 >= b).then_some((lo, hi));
    }
    let tc = (b - f0) / df;
    if df > 0.0 {
        lo = lo.max(tc);
    } else {
        hi = hi.min(tc);
    }
    (lo <= hi).then_some((lo, hi))
}

/// How far along `frame.x` (up to `length`) every quadrant stays covered,
/// and the quadrant (1–4) that runs out first (0 when all reach `length`).
pub fn valid_length(
    demos: &[Vec<P3>],
    frame: &SegmentFrame,
    length: f64,
    buffer_mm: f64,
    zones: &Zones,
) -> (f64, usize) {
    let mut covered: [Vec<(f64, f64)>; 4] = Default::default();
    // Inside the zones the buffer is waived (§2.2.5): there a demonstration
    // on the right side of the line at all counts.
    let mut zone_x: Vec<(f64, f64)> = Vec::new();
    for &(c, r) in zones {
        let lc = frame.local(c);
        let perp2 = lc[1] * lc[1] + lc[2] * lc[2];
        if r * r > perp2 {
            let h = (r * r - perp2).sqrt();
            zone_x.push((lc[0] - h, lc[0] + h));
        }
    }
    for demo in demos {
        let local: Vec<P3> = demo.iter().map(|&p| frame.local(p)).collect();
        for w in local.windows(2) {
            let (p, q) = (w[0], w[1]);
            if p[0].max(q[0]) < 0.0 || p[0].min(q[0]) > length {
                continue;
            }
            // Only demonstrations near the line bound it: a cross-section
            // plane also cuts far legs of every demonstration (a steep line's
            // near-horizontal plane cuts the approach and departure), which
            // would certify lines straight through the obstacle.
            if p[1].hypot(p[2]).min(q[1].hypot(q[2])) > LOCAL_RADIUS_MM {
                continue;
            }
            for (k, &(sy, sz)) in QUADRANTS.iter().enumerate() {
                let piece = |b: f64| {
                    clip_half(sy * p[1], sy * q[1], b, (0.0, 1.0))
                        .and_then(|t| clip_half(sz * p[2], sz * q[2], b, t))
                        .map(|(t0, t1)| {
                            let x0 = p[0] + t0 * (q[0] - p[0]);
                            let x1 = p[0] + t1 * (q[0] - p[0]);
                            (x0.min(x1), x0.max(x1))
                        })
                };
                if let Some(iv) = piece(buffer_mm) {
                    covered[k].push(iv);
                }
                if !zone_x.is_empty() {
                    if let Some((a, b)) = piece(0.0) {
                        for &(za, zb) in &zone_x {
                            let (lo, hi) = (a.max(za), b.min(zb));
                            if lo <= hi {
                                covered[k].push((lo, hi));
                            }
                        }
                    }
                }
            }
        }
    }
    let mut best = (length, 0);
    for (k, intervals) in covered.iter_mut().enumerate() {
        intervals.sort_by(|a, b| a.0.total_cmp(&b.0));
        let mut reach = 0.0;
        let mut started = false;
        for &(a, b) in intervals.iter() {
            if a > reach + 1e-12 {
                break;
            }
            if b >= reach {
                reach = b;
                started = true;
            }
        }
        let x = if started { reach.min(length) } else { 0.0 };
        if x < best.0 {
            best = (x, k + 1);
        }
    }
    best
}

/// Whether the whole segment `a → b` is inside the region by the quadrant
/// test at roll angle `roll_rad`.
pub fn segment_valid(
    demos: &[Vec<P3>],
    a: P3,
    b: P3,
    roll_rad: f64,
    buffer_mm: f64,
    zones: &Zones,
) -> bool {
    let len = dist3(a, b);
    if len == 0.0 {
        return true;
    }
    let frame = SegmentFrame::new(a, sub3(b, a), roll_rad);
    valid_length(demos, &frame, len, buffer_mm, zones).1 == 0
}

/// App. III synthesis of a 3D path from `start` to `target`.
pub fn quadrant_path(
    demos: &[Vec<P3>],
    start: P3,
    target: P3,
    buffer_mm: f64,
    zones: &Zones,
) -> Result<Vec<P3>, FreeSpaceError> {
    const MAX_SEGMENTS: usize = 500;
    // Slope accuracy threshold of the convergence.
    const MIN_STEP: f64 = 1e-4;
    let mut path = vec![start];
    let mut p = start;
    // The previous segment's direction: from 80 % along it, it is still
    // certified for the remaining 20 %, so it always makes progress.
    let mut previous: Option<P3> = None;
    for _ in 0..MAX_SEGMENTS {
        let to_target = sub3(target, p);
        let dist = norm3(to_target);
        if dist <= 1e-9 {
            return Ok(path);
        }
        let base = SegmentFrame::new(p, to_target, 0.0);
        let direction = |u: f64, v: f64| add3(base.x, add3(scale3(base.y, u), scale3(base.z, v)));
        let eval = |u: f64, v: f64| {
            let d = direction(u, v);
            valid_length(
                demos,
                &SegmentFrame::new(p, d, 0.0),
                dist * 4.0,
                buffer_mm,
                zones,
            )
        };
        let (x_direct, _) = valid_length(demos, &base, dist, buffer_mm, zones);
        if x_direct >= dist {
            path.push(target);
            return Ok(path);
        }
        let (mut u, mut v) = (0.0f64, 0.0f64);
        let mut step = 0.25;
        let mut tried: HashSet<(i64, i64)> = HashSet::new();
        let key = |u: f64, v: f64| ((u / MIN_STEP).round() as i64, (v / MIN_STEP).round() as i64);
        tried.insert(key(u, v));
        let mut last = eval(u, v);
        let mut best = (last.0, u, v);
        let mut guard = 0;
        while step >= MIN_STEP && guard < 10_000 {
            guard += 1;
            // Step diagonally towards the quadrant opposite the one that
            // ran out: I → III, II → IV, III → I, IV → II.
            let (du, dv) = match last.1 {
                1 => (1.0, -1.0),
                2 => (-1.0, -1.0),
                3 => (-1.0, 1.0),
                4 => (1.0, 1.0),
                _ => break,
            };
            let (nu, nv) = (u + du * step, v + dv * step);
            if !tried.insert(key(nu, nv)) {
                step /= 2.0;
                continue;
            }
            u = nu;
            v = nv;
            last = eval(u, v);
            if last.0 > best.0 {
                best = (last.0, u, v);
            }
            if last.1 == 0 {
                break;
            }
        }
        // The converged direction; if it advanced less than the best
        // direction tried, take the best (the thesis takes the shorter of
        // the two limiting lines, which is the converged one).
        // The thesis takes the converged direction; where the region is thin
        // it converges on a direction that barely advances, so the longest
        // certified direction tried is taken when it goes further.
        let (mut x, du, dv) = if last.0 >= best.0 {
            (last.0, u, v)
        } else {
            best
        };
        let mut d = direction(du, dv);
        if x < 1.0 {
            // Diagonal steps can trap the search on one diagonal where the
            // region is thin: fall back to a grid of directions.
            for i in -20..=20 {
                for j in -20..=20 {
                    let (gu, gv) = (f64::from(i) * 0.1, f64::from(j) * 0.1);
                    let (xg, _) = eval(gu, gv);
                    if xg > x {
                        x = xg;
                        d = direction(gu, gv);
                    }
                }
            }
        }
        if x < 1e-3 {
            if let Some(prev) = previous {
                let (xp, _) = valid_length(
                    demos,
                    &SegmentFrame::new(p, prev, 0.0),
                    dist * 4.0,
                    buffer_mm,
                    zones,
                );
                if xp > x {
                    x = xp;
                    d = prev;
                }
            }
        }
        if x < 1e-3 {
            return Err(FreeSpaceError::NoPath {
                detail: format!(
                    "the quadrant method cannot advance from ({:.1}, {:.1}, {:.1}) mm: no direction keeps a demonstration \
                     in all four quadrants beyond the {buffer_mm} mm buffer (after {} segments)",
                    p[0], p[1], p[2], path.len() - 1,
                ),
            });
        }
        let d = scale3(d, 1.0 / norm3(d));
        previous = Some(d);
        // Stop short of the boundary (at 80 %) so the next segment starts
        // inside, where its turned cross-section still finds every quadrant.
        let step_len = (0.8 * x).min(dist);
        p = add3(p, scale3(d, step_len));
        path.push(p);
    }
    Err(FreeSpaceError::NoPath {
        detail: format!("the quadrant method did not reach the target in {MAX_SEGMENTS} segments"),
    })
}
