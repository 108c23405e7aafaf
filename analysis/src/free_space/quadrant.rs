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

use super::geometry::{add3, cross3, dist3, dot3, norm3, scale3, sub3, P2, P3};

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

/// A cone of the cross-section plane, `{c : c·n₀ ≥ b, c·n₁ ≥ b}` for two
/// unit normals in the frame's (y, z): the part of the plane beyond one
/// corner of a polygon of inradius `b` round the line.
pub type Cone = [P2; 2];

/// The four buffered quadrants of eq. AIII.5 as cones (beyond the corners
/// of the square of half-side `b`).
pub fn quadrant_cones() -> Vec<Cone> {
    QUADRANTS
        .iter()
        .map(|&(sy, sz)| [[sy, 0.0], [0.0, sz]])
        .collect()
}

/// The demonstration segments that can bound a proposed line, in the
/// line's frame at roll 0: those spanning some x of `[0, length]` within
/// the local radius of the line (both independent of the roll), with the
/// parameter range that lies within the radius; and the x ranges where the
/// line is inside a zone.
#[derive(Debug, Clone)]
pub struct NearSegments {
    segments: Vec<(P3, P3, (f64, f64))>,
    zone_x: Vec<(f64, f64)>,
}

impl NearSegments {
    pub fn new(demos: &[Vec<P3>], frame: &SegmentFrame, length: f64, zones: &Zones) -> Self {
        // Inside the zones the buffer is waived (§2.2.5): there a
        // demonstration on the right side of the line at all counts.
        let mut zone_x: Vec<(f64, f64)> = Vec::new();
        for &(c, r) in zones {
            let lc = frame.local(c);
            let perp2 = lc[1] * lc[1] + lc[2] * lc[2];
            if r * r > perp2 {
                let h = (r * r - perp2).sqrt();
                zone_x.push((lc[0] - h, lc[0] + h));
            }
        }
        let mut segments = Vec::new();
        for demo in demos {
            let mut prev: Option<P3> = None;
            for &v in demo {
                let q = frame.local(v);
                if let Some(p) = prev {
                    // Only crossings near the line bound it: a
                    // cross-section plane also cuts far legs of every
                    // demonstration (a steep line's near-horizontal plane
                    // cuts the approach and departure), which would
                    // certify lines straight through the obstacle.
                    if p[0].max(q[0]) >= 0.0 && p[0].min(q[0]) <= length {
                        if let Some(near) = clip_cylinder(p, q, LOCAL_RADIUS_MM) {
                            segments.push((p, q, near));
                        }
                    }
                }
                prev = Some(q);
            }
        }
        NearSegments { segments, zone_x }
    }

    /// Per cone, the x intervals where a demonstration crosses the
    /// cross-section plane inside that cone beyond the buffer (or anywhere
    /// in it, inside the zones), in the frame turned by `roll_rad`.
    pub fn cover(&self, roll_rad: f64, buffer_mm: f64, cones: &[Cone]) -> Vec<Vec<(f64, f64)>> {
        let (s, c) = roll_rad.sin_cos();
        let turn = |v: P3| [c * v[1] + s * v[2], -s * v[1] + c * v[2]];
        let mut covered: Vec<Vec<(f64, f64)>> = vec![Vec::new(); cones.len()];
        for &(p, q, near) in &self.segments {
            let (pt, qt) = (turn(p), turn(q));
            for (k, [n0, n1]) in cones.iter().enumerate() {
                let along = |n: &P2, v: P2| n[0] * v[0] + n[1] * v[1];
                let piece = |b: f64| {
                    clip_half(along(n0, pt), along(n0, qt), b, near)
                        .and_then(|t| clip_half(along(n1, pt), along(n1, qt), b, t))
                        .map(|(t0, t1)| {
                            let x0 = p[0] + t0 * (q[0] - p[0]);
                            let x1 = p[0] + t1 * (q[0] - p[0]);
                            (x0.min(x1), x0.max(x1))
                        })
                };
                if let Some(iv) = piece(buffer_mm) {
                    covered[k].push(iv);
                }
                if !self.zone_x.is_empty() {
                    if let Some((a, b)) = piece(0.0) {
                        for &(za, zb) in &self.zone_x {
                            let (lo, hi) = (a.max(za), b.min(zb));
                            if lo <= hi {
                                covered[k].push((lo, hi));
                            }
                        }
                    }
                }
            }
        }
        covered
    }
}

/// Sorted, disjoint union of intervals.
pub fn merged(mut intervals: Vec<(f64, f64)>) -> Vec<(f64, f64)> {
    intervals.sort_by(|a, b| a.0.total_cmp(&b.0));
    let mut out: Vec<(f64, f64)> = Vec::with_capacity(intervals.len());
    for (a, b) in intervals {
        match out.last_mut() {
            Some(last) if a <= last.1 + 1e-12 => last.1 = last.1.max(b),
            _ => out.push((a, b)),
        }
    }
    out
}

/// Intersection of two sorted, disjoint unions of intervals.
pub fn intersected(a: &[(f64, f64)], b: &[(f64, f64)]) -> Vec<(f64, f64)> {
    let (mut i, mut j, mut out) = (0, 0, Vec::new());
    while i < a.len() && j < b.len() {
        let (lo, hi) = (a[i].0.max(b[j].0), a[i].1.min(b[j].1));
        if lo <= hi {
            out.push((lo, hi));
        }
        if a[i].1 < b[j].1 {
            i += 1;
        } else {
            j += 1;
        }
    }
    out
}

/// How far from 0 a sorted, disjoint union of intervals reaches without a
/// gap (0 when it does not contain 0).
pub fn reach_from_zero(intervals: &[(f64, f64)], length: f64) -> f64 {
    match intervals.iter().find(|iv| iv.1 >= 0.0) {
        Some(&(a, b)) if a <= 1e-12 => b.min(length),
        _ => 0.0,
    }
}

/// How far along `frame.x` (up to `length`) every quadrant stays covered
/// (eq. AIII.4), and the quadrant (1–4) that runs out first (0 when all
/// reach `length`).
pub fn valid_length(
    demos: &[Vec<P3>],
    frame: &SegmentFrame,
    length: f64,
    buffer_mm: f64,
    zones: &Zones,
) -> (f64, usize) {
    let base = SegmentFrame::new(frame.origin, frame.x, 0.0);
    let roll = (-dot3(frame.z, base.y)).atan2(dot3(frame.y, base.y));
    let covered =
        NearSegments::new(demos, &base, length, zones).cover(roll, buffer_mm, &quadrant_cones());
    let mut best = (length, 0);
    for (k, intervals) in covered.into_iter().enumerate() {
        let x = reach_from_zero(&merged(intervals), length);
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

/// The quadrant's `(sign y, sign z)` (1–4, eq. AIII.5).
pub fn quadrant_signs(k: usize) -> (f64, f64) {
    QUADRANTS[(k.max(1) - 1).min(3)]
}
