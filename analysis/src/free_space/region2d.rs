//! The 2D obstacle-free region (thesis §2.2.1–2.2.3): the union of the
//! regions enclosed between every pair of demonstrations, and the check that
//! the demonstrations pass what they avoid on the same side (assumption 5).
//!
//! A point lies between demonstrations `i` and `j` when the closed curve
//! `x_i` followed by `x_j` reversed has odd crossing parity around it (Jordan
//! curve, lemma 2). Parities add (`P_ij = P_i1 ⊕ P_1j`), so the union over
//! all pairs equals the union over the pairs `(1, i)`: n − 1 even-odd fills
//! and one union, which the polygon engine does robustly, instead of the
//! thesis's incremental left/right boundary walk.

use i_overlay::core::fill_rule::FillRule;

use super::error::FreeSpaceError;
use super::geometry::{
    distance_to_contour, point_in_polygon, point_segment_distance, signed_area, P2,
};
use super::polygons::simplify;

/// The obstacle-free region `R_F`: a counter-clockwise polygon and the
/// clockwise holes in it that no pair of demonstrations sweeps.
#[derive(Debug, Clone, PartialEq)]
pub struct ObstacleFreeRegion2d {
    pub boundary: Vec<P2>,
    pub holes: Vec<Vec<P2>>,
    pub start: P2,
    pub target: P2,
}

impl ObstacleFreeRegion2d {
    pub fn contains(&self, p: P2) -> bool {
        point_in_polygon(p, &self.boundary) && !self.holes.iter().any(|h| point_in_polygon(p, h))
    }

    /// Distance to the outer boundary or the nearest hole.
    pub fn distance_to_boundary(&self, p: P2) -> f64 {
        self.holes
            .iter()
            .map(|h| distance_to_contour(p, h))
            .fold(distance_to_contour(p, &self.boundary), f64::min)
    }

    /// The outer boundary followed by the holes.
    pub fn contours(&self) -> Vec<Vec<P2>> {
        let mut all = vec![self.boundary.clone()];
        all.extend(self.holes.iter().cloned());
        all
    }
}

/// Builds `R_F` from loop-free demonstrations that all start at `start` and
/// end at `target` (the appended segments of assumption 3); holes with a
/// clear radius up to `min_hole_radius_mm` are filled.
pub fn obstacle_free_region(
    demos: &[Vec<P2>],
    start: P2,
    target: P2,
    min_hole_radius_mm: f64,
) -> Result<ObstacleFreeRegion2d, FreeSpaceError> {
    if demos.len() < 2 {
        return Err(FreeSpaceError::TooFewDemonstrations { found: demos.len() });
    }
    let first = &demos[0];
    let mut pieces: Vec<Vec<P2>> = Vec::new();
    for other in &demos[1..] {
        // J = x_1 then x_i reversed: both share start and target, so drop
        // the repeated end points.
        let mut contour: Vec<P2> = first.clone();
        contour.extend(
            other
                .iter()
                .rev()
                .skip(1)
                .take(other.len().saturating_sub(2)),
        );
        if contour.len() < 3 {
            continue;
        }
        for shape in simplify(&[contour], FillRule::EvenOdd)? {
            pieces.extend(shape);
        }
    }
    // Fills come back with outer contours counter-clockwise and holes
    // clockwise, so a non-zero fill of all of them is their union.
    let union = simplify(&pieces, FillRule::NonZero)?;
    // Pieces that touch the rest only at a point (a lens between two
    // demonstrations that cross twice on the outside) are free space the
    // path cannot reach; keep the piece joining start and target.
    let touches = |p: P2, c: &Vec<P2>| point_in_polygon(p, c) || distance_to_contour(p, c) <= 1e-3;
    let Some(shape) = union
        .iter()
        .find(|s| touches(start, &s[0]) && touches(target, &s[0]))
    else {
        return Err(FreeSpaceError::RegionNotSimple {
            detail: if union.is_empty() {
                "the demonstrations enclose no area (they coincide)".into()
            } else {
                format!(
                    "start and target lie in different pieces of it ({} pieces, touching where all demonstrations \
                     cross at one point); record more demonstrations or vary them more",
                    union.len()
                )
            },
        });
    };
    // The thesis bounds R_F by its outermost left and right boundaries
    // (§2.2.3), which fills any hole the pairwise union leaves. Holes no
    // wider than the sensor noise come from demonstrations crossing within
    // it and are filled so; a wider one is an area no pair of
    // demonstrations sweeps, which the path must go round.
    let holes: Vec<Vec<P2>> = shape[1..]
        .iter()
        .filter(|h| clear_radius(h) > min_hole_radius_mm)
        .map(|h| {
            let mut h = without_spikes(h);
            if signed_area(&h) > 0.0 {
                h.reverse();
            }
            h
        })
        .filter(|h| h.len() >= 3)
        .collect();
    let mut boundary = without_spikes(&shape[0]);
    if signed_area(&boundary) < 0.0 {
        boundary.reverse();
    }
    // Start and target back exactly where the grid snapped them.
    for end in [start, target] {
        if let Some(v) = boundary.iter_mut().min_by(|a, b| {
            let da = (a[0] - end[0]).hypot(a[1] - end[1]);
            let db = (b[0] - end[0]).hypot(b[1] - end[1]);
            da.total_cmp(&db)
        }) {
            if (v[0] - end[0]).hypot(v[1] - end[1]) <= 1e-3 {
                *v = end;
            }
        }
    }
    Ok(ObstacleFreeRegion2d {
        boundary,
        holes,
        start,
        target,
    })
}

/// The contour without repeated vertices and zero-width spikes (a vertex
/// whose neighbours coincide), which the union leaves where a hole touched
/// the boundary at a point.
pub fn without_spikes(contour: &[P2]) -> Vec<P2> {
    let same = |a: P2, b: P2| (a[0] - b[0]).abs() <= 1e-9 && (a[1] - b[1]).abs() <= 1e-9;
    let mut out: Vec<P2> = Vec::with_capacity(contour.len());
    for &p in contour {
        out.push(p);
        loop {
            let n = out.len();
            if n >= 2 && same(out[n - 1], out[n - 2]) {
                out.pop();
            } else if n >= 3 && same(out[n - 1], out[n - 3]) {
                // a → b → a: drop the excursion to b.
                out.truncate(n - 2);
            } else {
                break;
            }
        }
    }
    // The same across the seam where the contour closes.
    loop {
        let n = out.len();
        if n >= 2 && same(out[0], out[n - 1]) {
            out.pop();
        } else if n >= 3 && same(out[1], out[n - 1]) {
            out.pop();
            out.remove(0);
        } else if n >= 3 && same(out[0], out[n - 2]) {
            out.pop();
        } else {
            break;
        }
    }
    out
}

/// Radius of the largest disc inside a contour, to a 1/40 of its size.
fn clear_radius(contour: &[P2]) -> f64 {
    let (mut lo, mut hi) = ([f64::INFINITY; 2], [f64::NEG_INFINITY; 2]);
    for p in contour {
        for k in 0..2 {
            lo[k] = lo[k].min(p[k]);
            hi[k] = hi[k].max(p[k]);
        }
    }
    let mut best: f64 = 0.0;
    for i in 0..=40 {
        for j in 0..=40 {
            let p = [
                lo[0] + (hi[0] - lo[0]) * i as f64 / 40.0,
                lo[1] + (hi[1] - lo[1]) * j as f64 / 40.0,
            ];
            if point_in_polygon(p, contour) {
                best = best.max(distance_to_contour(p, contour));
            }
        }
    }
    best
}

/// Parity of the crossings of a ray from `p` with polyline `demo`. Two
/// demonstrations pass `p` on the same side exactly when their parities
/// agree (eq. 2.5).
pub fn side_parity(p: P2, demo: &[P2]) -> bool {
    // A ray direction no real data lines up with.
    let dir = [0.923_879_532_511_286_7, 0.382_683_432_365_089_8];
    let far = [p[0] + dir[0] * 1e9, p[1] + dir[1] * 1e9];
    demo.windows(2)
        .filter(|w| super::geometry::segment_intersection(p, far, w[0], w[1]).is_some())
        .count()
        % 2
        == 1
}

/// Assumption 5 as far as data can tell: the region must not enclose a
/// clear disc wider than `max_unvisited_radius_mm` (searched on a grid)
/// that the demonstrations pass on different sides.
pub fn check_same_side(
    demos: &[Vec<P2>],
    names: &[String],
    region: &ObstacleFreeRegion2d,
    max_unvisited_radius_mm: f64,
) -> Result<(), FreeSpaceError> {
    let (mut lo, mut hi) = ([f64::INFINITY; 2], [f64::NEG_INFINITY; 2]);
    for p in &region.boundary {
        for k in 0..2 {
            lo[k] = lo[k].min(p[k]);
            hi[k] = hi[k].max(p[k]);
        }
    }
    // Grid spacing: fine enough to see a disc of the limiting radius, capped
    // at about 10^4 probes.
    let area = (hi[0] - lo[0]) * (hi[1] - lo[1]);
    let h = (max_unvisited_radius_mm / 2.0).max((area / 1e4).sqrt());
    if !(h.is_finite() && h > 0.0) {
        return Ok(());
    }
    let segments: Vec<(P2, P2)> = demos
        .iter()
        .flat_map(|d| d.windows(2).map(|w| (w[0], w[1])))
        .collect();
    let mut best: Option<(f64, P2)> = None;
    let mut y = lo[1] + h / 2.0;
    while y < hi[1] {
        let mut x = lo[0] + h / 2.0;
        while x < hi[0] {
            let p = [x, y];
            if region.contains(p) {
                let clear = segments
                    .iter()
                    .map(|&(a, b)| point_segment_distance(p, a, b))
                    .fold(f64::INFINITY, f64::min);
                if best.is_none_or(|(c, _)| clear > c) {
                    best = Some((clear, p));
                }
            }
            x += h;
        }
        y += h;
    }
    let Some((clear, at)) = best else {
        return Ok(());
    };
    if clear <= max_unvisited_radius_mm {
        return Ok(());
    }
    let reference = side_parity(at, &demos[0]);
    let (mut side_a, mut side_b) = (Vec::new(), Vec::new());
    for (demo, name) in demos.iter().zip(names) {
        if side_parity(at, demo) == reference {
            side_a.push(name.clone());
        } else {
            side_b.push(name.clone());
        }
    }
    if side_b.is_empty() {
        return Ok(());
    }
    Err(FreeSpaceError::DemonstrationsOnDifferentSides {
        at_mm: at,
        clear_radius_mm: clear,
        side_a,
        side_b,
    })
}
