//! The start and target zones of the spatial analysis (thesis §2.2.5): the
//! demonstrations all leave one start and reach one target, so the region
//! they bound narrows to a point there and cannot hold the buffer `b`. The
//! buffer is waived inside a ball round each end, and the ball is the least
//! that lets the buffered region begin: its radius is the distance from the
//! end to the first cross-section of the bundle from which 25 mm of
//! sections hold the buffer by the quadrant test, plus one buffer (the 2D
//! rule of `buffer.rs`: distance to the shrunk region plus one buffer).
//!
//! The bundle is walked along its mean curve (the demonstrations resampled
//! at equal fractions of their length and averaged). At each station the
//! cross-section plane is normal to the mean curve; its crossings with the
//! demonstrations are the points of Fig. AIII.3, and the section's margin is
//! the largest buffer that some point of it keeps in all four quadrants
//! (eq. AIII.5) at some roll of the quadrant frame, or with
//! `RegionTest::Polygons` in all cones of the square or the octagon.

use super::certify::{octagon_cones, RegionTest, OCTAGON_ROLLS_DEG};
use super::error::FreeSpaceError;
use super::geometry::{add3, dist3, norm3, polyline_length, scale3, sub3, P2, P3};
use super::quadrant::{quadrant_cones, Cone, SegmentFrame, ROLLS_DEG};
use super::region3d::cross_section;

/// Spacing of the stations along the mean curve.
const STATION_MM: f64 = 2.5;
/// Length of the stretch of sections that must hold the buffer where a
/// zone ends.
const SUSTAIN_MM: f64 = 25.0;
/// Grids of candidate points in a section, coarse to fine: (half-width,
/// step), each round the best point of the one before.
const GRIDS_MM: [(f64, f64); 3] = [(10.0, 2.0), (2.0, 0.5), (0.5, 0.125)];

/// The point at fraction `f` of the length of `poly`.
fn point_at_fraction(poly: &[P3], lengths: &[f64], f: f64) -> P3 {
    let total = lengths.last().copied().unwrap_or(0.0);
    let s = f * total;
    let k = lengths.partition_point(|&l| l < s).clamp(1, poly.len() - 1);
    let (l0, l1) = (lengths[k - 1], lengths[k]);
    let t = if l1 > l0 { (s - l0) / (l1 - l0) } else { 0.0 };
    add3(poly[k - 1], scale3(sub3(poly[k], poly[k - 1]), t))
}

/// The mean of the demonstrations at `stations + 1` equal fractions of
/// their lengths.
pub fn mean_curve(demos: &[Vec<P3>], stations: usize) -> Vec<P3> {
    let cumulative: Vec<Vec<f64>> = demos
        .iter()
        .map(|d| {
            let mut acc = vec![0.0];
            for w in d.windows(2) {
                acc.push(acc[acc.len() - 1] + dist3(w[0], w[1]));
            }
            acc
        })
        .collect();
    let usable: Vec<usize> = (0..demos.len()).filter(|&i| demos[i].len() >= 2).collect();
    (0..=stations)
        .map(|k| {
            let f = k as f64 / stations.max(1) as f64;
            let mut sum = [0.0; 3];
            for &i in &usable {
                sum = add3(sum, point_at_fraction(&demos[i], &cumulative[i], f));
            }
            scale3(sum, 1.0 / usable.len().max(1) as f64)
        })
        .collect()
}

/// The deepest point of a cross-section by the quadrant test.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SectionMargin {
    /// The largest buffer kept in all four quadrants (eq. AIII.5).
    pub margin_mm: f64,
    /// The point of the section that keeps it.
    pub point: P3,
}

/// The largest buffer that a point of the section through `centre` normal
/// to `normal` keeps by the quadrant test (within the candidate grid), and
/// that point.
pub fn section_margin(
    demos: &[Vec<P3>],
    centre: P3,
    normal: P3,
    test: RegionTest,
) -> SectionMargin {
    deepest_point(demos, centre, normal, true, test == RegionTest::Polygons)
}

/// The deepest point of the section by the square's cones (`square`), the
/// octagon's (`octagon`), or either.
fn deepest_point(
    demos: &[Vec<P3>],
    centre: P3,
    normal: P3,
    square: bool,
    octagon: bool,
) -> SectionMargin {
    let frame = SegmentFrame::new(centre, normal, 0.0);
    let points = cross_section(demos, &frame);
    let mut best = SectionMargin {
        margin_mm: f64::NEG_INFINITY,
        point: centre,
    };
    if points.len() < 4 {
        return best;
    }
    // Per roll and cone, the crossings' projections on its two normals
    // (the frame turned by the roll): a point q of the section keeps
    // `max_i min(a_i − n₀·Rq, b_i − n₁·Rq)` in that cone.
    let mut frames: Vec<(f64, f64)> = Vec::new();
    if square {
        frames.extend(ROLLS_DEG.iter().map(|r| r.to_radians().sin_cos()));
    }
    let quadrant_count = frames.len();
    if octagon {
        frames.extend(OCTAGON_ROLLS_DEG.iter().map(|r| r.to_radians().sin_cos()));
    }
    let (quadrants, octagon) = (quadrant_cones(), octagon_cones());
    let turn = |(s, c): (f64, f64), v: P2| [c * v[0] + s * v[1], -s * v[0] + c * v[1]];
    let dot = |n: P2, v: P2| n[0] * v[0] + n[1] * v[1];
    // (sin, cos), cone normals, projections (a_i, b_i) per crossing.
    type Projected = ((f64, f64), Vec<(Cone, Vec<(f64, f64)>)>);
    let projected: Vec<Projected> = frames
        .iter()
        .enumerate()
        .map(|(f, &sc)| {
            let cones = if f < quadrant_count {
                &quadrants
            } else {
                &octagon
            };
            let turned: Vec<P2> = points.iter().map(|&p| turn(sc, p)).collect();
            let per_cone = cones
                .iter()
                .map(|&[n0, n1]| {
                    (
                        [n0, n1],
                        turned.iter().map(|&v| (dot(n0, v), dot(n1, v))).collect(),
                    )
                })
                .collect();
            (sc, per_cone)
        })
        .collect();
    let margin_at = |q: P2| {
        let mut top = f64::NEG_INFINITY;
        for (sc, per_cone) in &projected {
            let tq = turn(*sc, q);
            let mut least = f64::INFINITY;
            for ([n0, n1], ab) in per_cone {
                let (q0, q1) = (dot(*n0, tq), dot(*n1, tq));
                let deepest = ab
                    .iter()
                    .map(|&(a, b)| (a - q0).min(b - q1))
                    .fold(f64::NEG_INFINITY, f64::max);
                least = least.min(deepest);
                if least <= top {
                    break;
                }
            }
            top = top.max(least);
        }
        top
    };
    // Coarse to fine grids, each round the best point so far.
    let mut q_best = [0.0, 0.0];
    for (half, step) in GRIDS_MM {
        let origin = q_best;
        let n = (half / step).round() as i32;
        for i in -n..=n {
            for j in -n..=n {
                let q = [
                    origin[0] + f64::from(i) * step,
                    origin[1] + f64::from(j) * step,
                ];
                let m = margin_at(q);
                if m > best.margin_mm {
                    best.margin_mm = m;
                    q_best = q;
                }
            }
        }
    }
    best.point = add3(
        centre,
        add3(scale3(frame.y, q_best[0]), scale3(frame.z, q_best[1])),
    );
    best
}

/// Section margins along the mean curve, `(station point, margin)`, by the
/// quadrant test and by the quadrant-or-octagon test (the better of the
/// two searches, since the wider test passes where either polygon does).
pub fn margin_profiles(demos: &[Vec<P3>]) -> [Vec<(P3, SectionMargin)>; 2] {
    let mean_len =
        demos.iter().map(|d| polyline_length(d)).sum::<f64>() / demos.len().max(1) as f64;
    let stations = ((mean_len / STATION_MM).ceil() as usize).clamp(8, 400);
    let curve = mean_curve(demos, stations);
    let mut quadrants = Vec::with_capacity(curve.len());
    let mut polygons = Vec::with_capacity(curve.len());
    for k in 1..curve.len() - 1 {
        let normal = sub3(curve[k + 1], curve[k - 1]);
        let none = SectionMargin {
            margin_mm: f64::NEG_INFINITY,
            point: curve[k],
        };
        let (q, o) = if norm3(normal) > 0.0 {
            (
                deepest_point(demos, curve[k], normal, true, false),
                deepest_point(demos, curve[k], normal, false, true),
            )
        } else {
            (none, none)
        };
        quadrants.push((curve[k], q));
        polygons.push((curve[k], if o.margin_mm > q.margin_mm { o } else { q }));
    }
    [quadrants, polygons]
}

/// Radii of the start and target zones: from each end, the distance to the
/// first station from which the sections hold the buffer for a sustained
/// stretch (`SUSTAIN_MM`, so that a lone wide section near an end does not
/// end the zone), plus one buffer. Never less than the spread of the
/// demonstrations' own ends plus one buffer (`end_spread_mm`, where the
/// appended segments meet). A thin place further in is not swallowed by a
/// zone: the path synthesis refuses it and says where.
pub fn zone_radii(
    profile: &[(P3, SectionMargin)],
    start: P3,
    target: P3,
    buffer_mm: f64,
    end_spread_mm: [f64; 2],
) -> Result<[f64; 2], FreeSpaceError> {
    let n = profile.len();
    let run = ((SUSTAIN_MM / STATION_MM).round() as usize).clamp(1, n.max(1));
    let holds = |k: usize| profile[k].1.margin_mm >= buffer_mm;
    let sustained = |k: usize, step: isize| {
        (0..run as isize).all(|j| {
            let i = k as isize + j * step;
            i >= 0 && (i as usize) < n && holds(i as usize)
        })
    };
    let first = (0..n).find(|&k| sustained(k, 1));
    let last = (0..n).rev().find(|&k| sustained(k, -1));
    match (first, last) {
        (Some(a), Some(z)) if a <= z => Ok([
            (dist3(profile[a].0, start) + buffer_mm).max(end_spread_mm[0] + buffer_mm),
            (dist3(profile[z].0, target) + buffer_mm).max(end_spread_mm[1] + buffer_mm),
        ]),
        _ => {
            let widest = profile
                .iter()
                .map(|&(_, m)| m.margin_mm)
                .fold(f64::NEG_INFINITY, f64::max);
            Err(FreeSpaceError::BufferTooWide {
                buffer_mm,
                detail: format!(
                    "no stretch of {SUSTAIN_MM} mm of cross-sections of the demonstrations keeps a \
                     demonstration in all four quadrants beyond the buffer (the widest section \
                     keeps {widest:.2} mm)"
                ),
            })
        }
    }
}
