//! The start and target zones of the spatial analysis (thesis §2.2.5): the
//! demonstrations all leave one start and reach one target, so the region
//! they bound narrows to a point there and cannot hold the buffer `b`. The
//! buffer is waived inside a ball round each end, and the ball is the least
//! that lets the buffered region begin: its radius is the distance from the
//! end to the first cross-section of the bundle that holds the buffer by the
//! quadrant test, plus one buffer (the 2D rule of `buffer.rs`: distance to
//! the shrunk region plus one buffer).
//!
//! The bundle is walked along its mean curve (the demonstrations resampled
//! at equal fractions of their length and averaged). At each station the
//! cross-section plane is normal to the mean curve; its crossings with the
//! demonstrations are the points of Fig. AIII.3, and the section's margin is
//! the largest buffer that some point of it keeps in all four quadrants
//! (eq. AIII.5) at some roll of the quadrant frame.

use super::error::FreeSpaceError;
use super::geometry::{add3, dist3, norm3, polyline_length, scale3, sub3, P2, P3};
use super::quadrant::SegmentFrame;
use super::region3d::cross_section;

/// Spacing of the stations along the mean curve.
const STATION_MM: f64 = 2.5;
/// Half-width and step of the grid of candidate points in a section.
const GRID_HALF_MM: f64 = 10.0;
const COARSE_STEP_MM: f64 = 1.0;
const FINE_STEP_MM: f64 = 0.25;
/// Rolls of the quadrant frame tried (the quadrants repeat every 90°).
const ROLL_STEP_DEG: f64 = 7.5;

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
pub fn section_margin(demos: &[Vec<P3>], centre: P3, normal: P3) -> SectionMargin {
    let frame = SegmentFrame::new(centre, normal, 0.0);
    let points = cross_section(demos, &frame);
    let mut best = SectionMargin {
        margin_mm: f64::NEG_INFINITY,
        point: centre,
    };
    if points.len() < 4 {
        return best;
    }
    let rolls: Vec<(f64, f64)> = (0..(90.0 / ROLL_STEP_DEG) as usize)
        .map(|k| (k as f64 * ROLL_STEP_DEG).to_radians().sin_cos())
        .collect();
    let margin_at = |q: P2| {
        let mut top = f64::NEG_INFINITY;
        for &(s, c) in &rolls {
            // Per quadrant (I..IV of eq. AIII.5) the deepest crossing.
            let mut deepest = [f64::NEG_INFINITY; 4];
            for p in &points {
                let (dy, dz) = (p[0] - q[0], p[1] - q[1]);
                let (y, z) = (c * dy + s * dz, -s * dy + c * dz);
                deepest[0] = deepest[0].max((-y).min(z));
                deepest[1] = deepest[1].max(y.min(z));
                deepest[2] = deepest[2].max(y.min(-z));
                deepest[3] = deepest[3].max((-y).min(-z));
            }
            top = top.max(deepest.iter().copied().fold(f64::INFINITY, f64::min));
        }
        top
    };
    // A coarse grid, then a fine one round its best point.
    let mut q_best = [0.0, 0.0];
    for (half, step, centre_q) in [
        (GRID_HALF_MM, COARSE_STEP_MM, [0.0, 0.0]),
        (COARSE_STEP_MM, FINE_STEP_MM, [f64::NAN; 2]),
    ] {
        let origin = if centre_q[0].is_nan() {
            q_best
        } else {
            centre_q
        };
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

/// Section margins along the mean curve: `(station point, margin)`.
pub fn margin_profile(demos: &[Vec<P3>]) -> Vec<(P3, SectionMargin)> {
    let mean_len =
        demos.iter().map(|d| polyline_length(d)).sum::<f64>() / demos.len().max(1) as f64;
    let stations = ((mean_len / STATION_MM).ceil() as usize).clamp(8, 400);
    let curve = mean_curve(demos, stations);
    (1..curve.len() - 1)
        .map(|k| {
            let normal = sub3(curve[k + 1], curve[k - 1]);
            let margin = if norm3(normal) > 0.0 {
                section_margin(demos, curve[k], normal)
            } else {
                SectionMargin {
                    margin_mm: f64::NEG_INFINITY,
                    point: curve[k],
                }
            };
            (curve[k], margin)
        })
        .collect()
}

/// Radii of the start and target zones: from each end, the distance to the
/// first station whose section holds the buffer, plus one buffer; never
/// less than the spread of the demonstrations' own ends plus one buffer
/// (`end_spread_mm`, where the appended segments meet).
pub fn zone_radii(
    profile: &[(P3, SectionMargin)],
    start: P3,
    target: P3,
    buffer_mm: f64,
    end_spread_mm: [f64; 2],
) -> Result<[f64; 2], FreeSpaceError> {
    let holds = |&&(_, m): &&(P3, SectionMargin)| m.margin_mm >= buffer_mm;
    let first = profile.iter().find(holds);
    let last = profile.iter().rev().find(holds);
    match (first, last) {
        (Some(&(a, _)), Some(&(z, _))) => Ok([
            (dist3(a, start) + buffer_mm).max(end_spread_mm[0] + buffer_mm),
            (dist3(z, target) + buffer_mm).max(end_spread_mm[1] + buffer_mm),
        ]),
        _ => {
            let widest = profile
                .iter()
                .map(|&(_, m)| m.margin_mm)
                .fold(f64::NEG_INFINITY, f64::max);
            Err(FreeSpaceError::BufferTooWide {
                buffer_mm,
                detail: format!(
                    "no cross-section of the demonstrations keeps a demonstration in all four \
                     quadrants beyond the buffer (the widest keeps {widest:.2} mm)"
                ),
            })
        }
    }
}
