//! App. III synthesis of a 3D path by the quadrant method, the baseline the
//! shorter path must beat: from the current point, a direction is guessed,
//! evaluated by the quadrant test ([`super::quadrant::valid_length`]), and
//! stepped diagonally away from the quadrant that ran out first, the step
//! halved on a repeat, until the step is below the accuracy threshold; the
//! segment runs along the converged direction, and the next one starts at
//! its end.
//!
//! Where the thesis leaves a choice, this takes the one that keeps the
//! method from stalling on a thin region (App. III: "the convergence of an
//! obstacle free robot trajectory becomes numerically impractical"):
//! - the initial guess (step 2) is the direction to the farthest point of
//!   the bundle's spine ([`super::spine`]) that a certified segment reaches,
//!   not the direction to the target, which leaves the region at once where
//!   the demonstrations climb over an obstacle;
//! - the quadrant frame may turn about the segment from one cross-section to
//!   the next ([`super::certify::valid_length_turning`]): the thesis fixes
//!   one frame per segment, but any roll leaves a square of half-side `b`
//!   inside every cross-section's hull, which is what the buffer needs;
//! - a segment stops at 80 % of its certified length, inside the region,
//!   so the next segment's turned cross-section still finds every
//!   quadrant;
//! - a converged segment that leads nowhere (no progress along the spine,
//!   or no certified segment onwards from its end) is replaced by the
//!   segment to the guessed spine point, and counted (`guided_segments`);
//! - at a dead end it steps back once and takes the guided segment from the
//!   point before.
//!
//! Where the quadrant test itself cannot hold the buffer (a thin place of
//! the bundle), it still fails, with the place named.

use std::collections::HashSet;

use super::certify::{segment_certified, valid_length_turning, RegionTest};
use super::error::FreeSpaceError;
use super::geometry::{add3, dist3, dot3, norm3, scale3, sub3, P3};
use super::quadrant::{quadrant_signs, Zones};
use super::spine::{farthest_visible, next_on_spine};

const MAX_SEGMENTS: usize = 500;
/// Slope accuracy threshold of the convergence.
const MIN_STEP: f64 = 1e-3;
/// Fraction of the certified length a segment takes.
const SEGMENT_FRACTION: f64 = 0.8;

/// The quadrant-method path and how it was found.
#[derive(Debug, Clone, PartialEq)]
pub struct QuadrantPath {
    pub points: Vec<P3>,
    /// Segments that took the spine guess instead of the converged
    /// direction.
    pub guided_segments: usize,
}

/// Distance along the spine polyline of the point of it nearest `p`.
fn spine_progress(spine: &[P3], arc: &[f64], p: P3) -> f64 {
    let mut best = (f64::INFINITY, 0.0);
    for (k, w) in spine.windows(2).enumerate() {
        let ab = sub3(w[1], w[0]);
        let l2 = dot3(ab, ab);
        let t = if l2 > 0.0 {
            (dot3(sub3(p, w[0]), ab) / l2).clamp(0.0, 1.0)
        } else {
            0.0
        };
        let d = dist3(p, add3(w[0], scale3(ab, t)));
        if d < best.0 {
            best = (d, arc[k] + t * (arc[k + 1] - arc[k]));
        }
    }
    best.1
}

/// Steps 3–6 of the synthesis from `p`, starting at `guess`: the direction
/// the diagonal steps converge on, or the best one tried if that goes
/// further, and its certified length.
fn converge(
    demos: &[Vec<P3>],
    p: P3,
    guess: P3,
    length: f64,
    buffer_mm: f64,
    zones: &Zones,
) -> (P3, f64) {
    let base = super::quadrant::SegmentFrame::new(p, guess, 0.0);
    let direction = |u: f64, v: f64| add3(base.x, add3(scale3(base.y, u), scale3(base.z, v)));
    let eval = |u: f64, v: f64| {
        valid_length_turning(
            demos,
            p,
            direction(u, v),
            length,
            buffer_mm,
            zones,
            RegionTest::Quadrants,
        )
    };
    let key = |u: f64, v: f64| ((u / MIN_STEP).round() as i64, (v / MIN_STEP).round() as i64);
    let (mut u, mut v) = (0.0f64, 0.0f64);
    let mut tried: HashSet<(i64, i64)> = HashSet::from([key(u, v)]);
    let mut last = eval(u, v);
    let mut best = (last.0, u, v);
    let mut step = 0.25;
    let mut guard = 0;
    while step >= MIN_STEP && last.1 != 0 && guard < 2_000 {
        guard += 1;
        // Towards the quadrant opposite the one that ran out (I → III,
        // II → IV, …), in the guess's frame, snapped to the eight
        // diagonal and axis steps.
        let (sy, sz) = quadrant_signs(last.1);
        let away = add3(scale3(last.2.y, -sy), scale3(last.2.z, -sz));
        let (du, dv) = (dot3(away, base.y), dot3(away, base.z));
        let big = du.abs().max(dv.abs());
        let snap = |c: f64| if c.abs() < 0.4 * big { 0.0 } else { c.signum() };
        let (nu, nv) = (u + snap(du) * step, v + snap(dv) * step);
        if !tried.insert(key(nu, nv)) {
            step /= 2.0;
            continue;
        }
        (u, v) = (nu, nv);
        last = eval(u, v);
        if last.0 > best.0 {
            best = (last.0, u, v);
        }
    }
    if last.0 >= best.0 {
        (direction(u, v), last.0)
    } else {
        (direction(best.1, best.2), best.0)
    }
}

/// App. III synthesis of a 3D path from `start` to `target`, guided by the
/// `spine` (start first, target last).
pub fn quadrant_path(
    demos: &[Vec<P3>],
    spine: &[P3],
    buffer_mm: f64,
    zones: &Zones,
) -> Result<QuadrantPath, FreeSpaceError> {
    let (start, target) = (spine[0], spine[spine.len() - 1]);
    let mut arc = vec![0.0];
    for w in spine.windows(2) {
        arc.push(arc[arc.len() - 1] + dist3(w[0], w[1]));
    }
    let mut points = vec![start];
    let mut guided_segments = 0;
    let mut p = start;
    let mut next = 1;
    // The spine index before each step, for stepping back.
    let mut nexts: Vec<usize> = Vec::new();
    // Where (path length) the converged segment is refused after a dead end.
    let mut forced_guide: Option<usize> = None;
    for _ in 0..MAX_SEGMENTS {
        if segment_certified(demos, p, target, buffer_mm, zones, RegionTest::Quadrants) {
            points.push(target);
            return Ok(QuadrantPath {
                points,
                guided_segments,
            });
        }
        let guide = farthest_visible(
            demos,
            p,
            spine,
            next,
            buffer_mm,
            zones,
            RegionTest::Quadrants,
        );
        let guess = sub3(guide.map_or(target, |j| spine[j]), p);
        let dist = dist3(p, target);
        let (d, x) = converge(demos, p, guess, 2.0 * dist, buffer_mm, zones);
        let end = add3(p, scale3(d, SEGMENT_FRACTION * x / norm3(d)));
        let here = spine_progress(spine, &arc, p);
        // The spine index to continue from after reaching `e`.
        let next_after = |e: P3| {
            let progress = spine_progress(spine, &arc, e);
            next.max(arc.partition_point(|&a| a <= progress))
                .min(spine.len() - 1)
        };
        let onwards = |e: P3| {
            segment_certified(demos, e, target, buffer_mm, zones, RegionTest::Quadrants)
                || farthest_visible(
                    demos,
                    e,
                    spine,
                    next_after(e),
                    buffer_mm,
                    zones,
                    RegionTest::Quadrants,
                )
                .is_some()
        };
        let converged = x >= 1.0
            && forced_guide != Some(points.len())
            && spine_progress(spine, &arc, end) > here + 0.5
            && onwards(end);
        let step = if converged {
            end
        } else {
            let Some((e, _)) = next_on_spine(
                demos,
                p,
                spine,
                next,
                buffer_mm,
                zones,
                RegionTest::Quadrants,
            ) else {
                // A dead end: step back once and take the guided segment
                // from the previous point instead of the converged one.
                if forced_guide.is_none_or(|k| k < points.len() - 1) && points.len() >= 2 {
                    points.pop();
                    p = points[points.len() - 1];
                    forced_guide = Some(points.len());
                    next = nexts.pop().unwrap_or(1);
                    continue;
                }
                return Err(FreeSpaceError::NoPath {
                    detail: format!(
                        "the quadrant method cannot advance from ({:.1}, {:.1}, {:.1}) mm: no \
                         direction keeps a demonstration in all four quadrants beyond the \
                         {buffer_mm} mm buffer (after {} segments)",
                        p[0],
                        p[1],
                        p[2],
                        points.len() - 1,
                    ),
                });
            };
            guided_segments += 1;
            e
        };
        nexts.push(next);
        next = next_after(step);
        p = step;
        points.push(p);
    }
    Err(FreeSpaceError::NoPath {
        detail: format!("the quadrant method did not reach the target in {MAX_SEGMENTS} segments"),
    })
}
