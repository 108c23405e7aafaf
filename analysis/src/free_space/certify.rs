//! Certifying a straight segment inside the 3D obstacle-free region: how far
//! along it every cross-section keeps the buffer `b`.
//!
//! The region's cross-section at a path point is the convex hull of the
//! demonstrations' crossings with the plane normal to the path (Fig.
//! AIII.3); the buffer holds where that hull contains the disc of radius
//! `b` round the point. The tests here are exact sufficient conditions for
//! that, computed on the demonstration polylines as x intervals:
//!
//! - [`RegionTest::Quadrants`], the thesis's test (eq. AIII.5): a crossing
//!   beyond `b` in each of the four quadrants, so the hull holds the square
//!   of half-side `b`. The frame may turn about the segment from one
//!   cross-section to the next (the thesis fixes one frame per segment; any
//!   roll leaves a square of half-side `b` in the hull, which is all the
//!   buffer needs).
//! - [`RegionTest::Polygons`] adds the same test on the regular octagon of
//!   inradius `b`: a crossing in each of the eight cones beyond its corners
//!   (`{c·n_j ≥ b, c·n_{j+1} ≥ b}` for consecutive edge normals). Then the
//!   hull holds the octagon: were a point of the octagon outside the hull,
//!   a direction `u` would separate them, with the octagon's support in `u`
//!   at some corner `v_j`, `u` a non-negative mix of `n_j` and `n_{j+1}`;
//!   the crossing `c_j` of that corner's cone has `(c_j − v_j)·u ≥ 0`, so
//!   the hull reaches as far as the octagon in `u`, a contradiction (the
//!   same argument proves the square). The octagon's corners lie at 1.08 `b`
//!   against the square's 1.41 `b`, so it certifies where the bundle is
//!   round and thin, which the square misses. A cross-section passes if
//!   either polygon, at any roll, passes.
//!
//! The quadrant method (the baseline) uses only the quadrants; the shorter
//! path may use both, which is why it can be shorter than the quadrant path
//! and still keep the buffer.

use super::geometry::{dist3, sub3, P3};
use super::quadrant::{
    intersected, merged, quadrant_cones, reach_from_zero, Cone, NearSegments, SegmentFrame, Zones,
    ROLLS_DEG,
};

/// Which sufficient condition certifies a cross-section.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum RegionTest {
    /// The thesis's four quadrants (eq. AIII.5), turning with the segment.
    Quadrants,
    /// The quadrants or the eight cones of the octagon.
    Polygons,
}

/// Rolls of the octagon tried; its cones repeat every 45°.
pub const OCTAGON_ROLLS_DEG: [f64; 6] = [0.0, 7.5, 15.0, 22.5, 30.0, 37.5];

/// The eight cones beyond the corners of the regular octagon of inradius
/// `b` (edge normals every 45°).
pub fn octagon_cones() -> Vec<Cone> {
    let normal = |k: usize| {
        let a = (45.0 * k as f64).to_radians();
        [a.cos(), a.sin()]
    };
    (0..8).map(|k| [normal(k), normal((k + 1) % 8)]).collect()
}

/// The x intervals where every cone of `cones` is covered in `frame`, and
/// how far the cones reach from 0 on their own with the cone that runs out
/// first (1-based; 0 when all reach `length`).
fn all_cones(
    near: &NearSegments,
    roll_deg: f64,
    length: f64,
    buffer_mm: f64,
    cones: &[Cone],
) -> (Vec<(f64, f64)>, (f64, usize)) {
    let covered = near.cover(roll_deg.to_radians(), buffer_mm, cones);
    let mut both: Option<Vec<(f64, f64)>> = None;
    let mut limit = (length, 0);
    for (k, intervals) in covered.into_iter().enumerate() {
        let m = merged(intervals);
        let x = reach_from_zero(&m, length);
        if x < limit.0 {
            limit = (x, k + 1);
        }
        both = Some(match both {
            None => m,
            Some(prev) => intersected(&prev, &m),
        });
    }
    (both.unwrap_or_default(), limit)
}

/// How far along `dir` from `origin` (up to `length`) every cross-section
/// passes `test`; also the limiting quadrant and the frame of the quadrant
/// roll that reaches furthest on its own (for the diagonal steps of the
/// synthesis).
pub fn valid_length_turning(
    demos: &[Vec<P3>],
    origin: P3,
    dir: P3,
    length: f64,
    buffer_mm: f64,
    zones: &Zones,
    test: RegionTest,
) -> (f64, usize, SegmentFrame) {
    let base = SegmentFrame::new(origin, dir, 0.0);
    let near = NearSegments::new(demos, &base, length, zones);
    let mut all: Vec<(f64, f64)> = Vec::new();
    let mut single: Option<(f64, usize, f64)> = None;
    let quadrants = quadrant_cones();
    for roll in ROLLS_DEG {
        let (both, limit) = all_cones(&near, roll, length, buffer_mm, &quadrants);
        all.extend(both);
        if single.is_none_or(|s| limit.0 > s.0) {
            single = Some((limit.0, limit.1, roll));
        }
        if limit.1 == 0 {
            break;
        }
    }
    let (x1, k, roll) = single.unwrap_or((0.0, 1, 0.0));
    let frame = SegmentFrame::new(origin, dir, roll.to_radians());
    if k == 0 {
        return (length, 0, frame);
    }
    all = merged(all);
    if test == RegionTest::Polygons && reach_from_zero(&all, length) < length {
        let octagon = octagon_cones();
        for roll in OCTAGON_ROLLS_DEG {
            all.extend(all_cones(&near, roll, length, buffer_mm, &octagon).0);
        }
        all = merged(all);
    }
    let reach = reach_from_zero(&all, length);
    if reach >= length {
        (length, 0, frame)
    } else {
        (reach.max(x1), k, frame)
    }
}

/// Whether `a → b` is certified by `test` at every cross-section.
pub fn segment_certified(
    demos: &[Vec<P3>],
    a: P3,
    b: P3,
    buffer_mm: f64,
    zones: &Zones,
    test: RegionTest,
) -> bool {
    let len = dist3(a, b);
    len == 0.0 || valid_length_turning(demos, a, sub3(b, a), len, buffer_mm, zones, test).1 == 0
}
