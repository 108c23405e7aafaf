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

/// Parameter range of `p + t (q − p)`, t in [0, 1], within `radius` of the
/// frame's x axis (a quadratic in t).
fn clip_cylinder(p: P3, q: P3, radius: f64) -> Option<(f64, f64)> {
    let (dy, dz) = (q[1] - p[1], q[2] - p[2]);
    let a = dy * dy + dz * dz;
    let b = p[1] * dy + p[2] * dz;
    let c = p[1] * p[1] + p[2] * p[2] - radius * radius;
    if a < 1e-18 {
        return (c <= 0.0).then_some((0.0, 1.0));
    }
    let disc = b * b - a * c;
    if disc < 0.0 {
        return None;
    }
    let root = disc.sqrt();
    let (lo, hi) = (((-b - root) / a).max(0.0), ((-b + root) / a).min(1.0));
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
            // Only crossings near the line bound it: a cross-section plane
            // also cuts far legs of every demonstration (a steep line's
            // near-horizontal plane cuts the approach and departure), which
            // would certify lines straight through the obstacle.
            let Some(near) = clip_cylinder(p, q, LOCAL_RADIUS_MM) else {
                continue;
            };
            for (k, &(sy, sz)) in QUADRANTS.iter().enumerate() {
                let piece = |b: f64| {
                    clip_half(sy * p[1], sy * q[1], b, near)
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

/// Quadrant-frame rolls a segment may use; the quadrants repeat every 90°.
/// The thesis fixes the frame's roll; any roll certifies a segment equally.
pub const ROLLS_DEG: [f64; 12] = [
    0.0, 7.5, 15.0, 22.5, 30.0, 37.5, 45.0, 52.5, 60.0, 67.5, 75.0, 82.5,
];

/// The longest certified length along `dir` from `origin` (up to
/// `length`) over the rolls, the quadrant that limits it (0 when none),
/// and the frame at that roll.
pub fn best_roll_length(
    demos: &[Vec<P3>],
    origin: P3,
    dir: P3,
    length: f64,
    buffer_mm: f64,
    zones: &Zones,
) -> (f64, usize, SegmentFrame) {
    let mut best: Option<(f64, usize, SegmentFrame)> = None;
    for roll in ROLLS_DEG {
        let frame = SegmentFrame::new(origin, dir, roll.to_radians());
        let (x, k) = valid_length(demos, &frame, length, buffer_mm, zones);
        if best.as_ref().is_none_or(|b| x > b.0) {
            best = Some((x, k, frame));
        }
        if k == 0 {
            break;
        }
    }
    best.unwrap_or((0.0, 1, SegmentFrame::new(origin, dir, 0.0)))
}

/// The quadrant's `(sign y, sign z)` (1–4, eq. AIII.5).
pub fn quadrant_signs(k: usize) -> (f64, f64) {
    QUADRANTS[(k.max(1) - 1).min(3)]
}
