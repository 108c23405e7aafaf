//! The buffer between robot path and region boundary (thesis §2.2.5): the
//! region shrunk by `b`, joined with two small zones around start and target
//! where the region narrows to zero width and the buffer is waived.
//!
//! The shrunk region is `R_F` offset inwards by `b`: edges move in by `b`
//! and the region's reflex corners become arcs of radius `b`. The arcs are
//! approximated by chords lying outside the true arcs, and the zone discs
//! by inscribed polygons, so every point of the buffered polygon outside
//! the true zone discs is at least `b` from the boundary of `R_F`, exactly
//! and not only approximately (the clearance tests measure it).

use i_overlay::core::fill_rule::FillRule;
use i_overlay::core::overlay_rule::OverlayRule;

use super::error::FreeSpaceError;
use i_overlay::mesh::float::outline::offset::OutlineOffset;
use i_overlay::mesh::float::style::{LineJoin, OutlineStyle};

use super::geometry::{
    add2, dist2, distance_to_contour, dot2, point_in_polygon, scale2, segment_segment_distance,
    signed_area, sub2, P2,
};
use super::polygons::{overlay, simplify, Shapes};
use super::region2d::ObstacleFreeRegion2d;

/// Angle subtended by each chord of a rounded corner of the shrunk region.
const ARC_STEP_RAD: f64 = 0.1;
/// Vertices of each zone disc polygon.
const ZONE_VERTICES: usize = 64;
/// Extra width added to the buffer so that snapping to the polygon grid
/// (0.1 µm, `polygons`) never brings the buffered boundary closer than `b`.
pub const BUFFER_MARGIN_MM: f64 = 1e-3;

/// The region the robot path may use.
#[derive(Debug, Clone, PartialEq)]
pub struct BufferedRegion2d {
    /// Counter-clockwise outer contour; start and target lie on it.
    pub polygon: Vec<P2>,
    /// Clockwise contours the path must go round: parts of the region
    /// nearer its boundary than the buffer that the buffered region
    /// encloses (empty in a simple region).
    pub holes: Vec<Vec<P2>>,
    pub buffer_mm: f64,
    /// Radius of the disc around the start where the buffer is waived.
    pub start_zone_mm: f64,
    /// Radius of the disc around the target where the buffer is waived.
    pub target_zone_mm: f64,
}

/// Distance within which grid snapping may move a point.
const SNAP_MM: f64 = 1e-3;

/// Puts start and target back exactly on the polygon vertex the grid
/// snapped them to, so the path's ends are vertices of it.
fn pin_ends(polygon: &mut [P2], region: &ObstacleFreeRegion2d) {
    for end in [region.start, region.target] {
        if let Some(v) = polygon
            .iter_mut()
            .filter(|v| dist2(**v, end) <= SNAP_MM)
            .min_by(|a, b| dist2(**a, end).total_cmp(&dist2(**b, end)))
        {
            *v = end;
        }
    }
}

/// A regular polygon inscribed in the disc of radius `r` around `c`.
fn inscribed_disc(c: P2, r: f64) -> Vec<P2> {
    let step = std::f64::consts::TAU / ZONE_VERTICES as f64;
    (0..ZONE_VERTICES)
        .map(|j| {
            let ang = step * j as f64;
            [c[0] + r * ang.cos(), c[1] + r * ang.sin()]
        })
        .collect()
}

/// Shrinks `region` by `buffer_mm` and adds the start and target zones.
/// `zone_mm` overrides the zone radii; by default each is the distance
/// from start (target) to the shrunk region plus one buffer, the least that
/// joins them.
pub fn buffered_region(
    region: &ObstacleFreeRegion2d,
    buffer_mm: f64,
    zone_mm: Option<f64>,
) -> Result<BufferedRegion2d, FreeSpaceError> {
    if buffer_mm <= 0.0 {
        let mut polygon = region.boundary.clone();
        pin_ends(&mut polygon, region);
        return Ok(BufferedRegion2d {
            polygon,
            holes: region.holes.clone(),
            buffer_mm: 0.0,
            start_zone_mm: 0.0,
            target_zone_mm: 0.0,
        });
    }
    // Round joins approximate each arc by chords with vertices on it; a
    // radius enlarged by 1/cos(δ/2) keeps every chord at least b + margin
    // from the corner, so the shrunk polygon lies inside the true shrunk
    // region.
    let step = ARC_STEP_RAD;
    let r = (buffer_mm + BUFFER_MARGIN_MM) / (step / 2.0).cos();
    // Shrinking the region grows its holes by the same buffer.
    let subject = region.contours();
    let style = OutlineStyle::new(-r).line_join(LineJoin::Round(step));
    let shrunk: Shapes = subject.outline(&style);
    let too_wide = |detail: String| FreeSpaceError::BufferTooWide { buffer_mm, detail };
    if shrunk.is_empty() {
        return Err(too_wide(
            "nothing of the region is that far from its boundary".into(),
        ));
    }
    // The piece the path uses: nearest to start and target together (small
    // pieces in the fan round the start can lie nearer the start alone).
    let dist_to = |p: P2, k: usize| distance_to_contour(p, &shrunk[k][0]);
    let ks = (0..shrunk.len())
        .min_by(|&a, &b| {
            (dist_to(region.start, a) + dist_to(region.target, a))
                .total_cmp(&(dist_to(region.start, b) + dist_to(region.target, b)))
        })
        .ok_or_else(|| too_wide("no piece".into()))?;
    let (ds, dt) = (dist_to(region.start, ks), dist_to(region.target, ks));
    let (mut start_zone_mm, mut target_zone_mm) = (
        zone_mm.unwrap_or(ds + buffer_mm),
        zone_mm.unwrap_or(dt + buffer_mm),
    );
    let on = |p: P2, c: &Vec<P2>| point_in_polygon(p, c) || distance_to_contour(p, c) <= SNAP_MM;
    // The least zones that join start and target to the shrunk piece:
    // widen them until one shape holds both (a fixed `zone_mm` gets one try).
    let mut attempts = if zone_mm.is_some() { 1 } else { 12 };
    let shape = loop {
        let discs = vec![
            inscribed_disc(region.start, start_zone_mm),
            inscribed_disc(region.target, target_zone_mm),
        ];
        let zones = overlay(&discs, &subject, OverlayRule::Intersect, FillRule::NonZero)?;
        let mut contours: Vec<Vec<P2>> = shrunk[ks].clone();
        for z in zones {
            contours.extend(z);
        }
        let joined = simplify(&contours, FillRule::NonZero)?;
        if let Some(shape) = joined
            .into_iter()
            .find(|s| on(region.start, &s[0]) && on(region.target, &s[0]))
        {
            break shape;
        }
        attempts -= 1;
        if attempts == 0 {
            return Err(too_wide(format!(
                "start and target zones ({start_zone_mm:.2} and {target_zone_mm:.2} mm) do not join the buffered region"
            )));
        }
        start_zone_mm *= 1.5;
        target_zone_mm *= 1.5;
    };
    let mut polygon = super::region2d::without_spikes(&shape[0]);
    if signed_area(&polygon) < 0.0 {
        polygon.reverse();
    }
    pin_ends(&mut polygon, region);
    let holes = shape[1..]
        .iter()
        .map(|h| {
            let mut h = super::region2d::without_spikes(h);
            if signed_area(&h) > 0.0 {
                h.reverse();
            }
            h
        })
        .collect();
    Ok(BufferedRegion2d {
        polygon,
        holes,
        buffer_mm,
        start_zone_mm,
        target_zone_mm,
    })
}

/// The parts of segment `ab` outside the discs `(centre, radius)`.
pub fn outside_discs(a: P2, b: P2, discs: &[(P2, f64)]) -> Vec<(P2, P2)> {
    // Intervals of the parameter t in [0, 1] inside any disc.
    let d = sub2(b, a);
    let dd = dot2(d, d);
    let mut inside: Vec<(f64, f64)> = Vec::new();
    for &(c, r) in discs {
        if r <= 0.0 {
            continue;
        }
        if dd == 0.0 {
            if dist2(a, c) < r {
                inside.push((0.0, 1.0));
            }
            continue;
        }
        // |a + t d − c|² = r²
        let f = sub2(a, c);
        let bq = 2.0 * dot2(f, d);
        let cq = dot2(f, f) - r * r;
        let disc = bq * bq - 4.0 * dd * cq;
        if disc <= 0.0 {
            continue;
        }
        let sq = disc.sqrt();
        let t0 = ((-bq - sq) / (2.0 * dd)).max(0.0);
        let t1 = ((-bq + sq) / (2.0 * dd)).min(1.0);
        if t0 < t1 {
            inside.push((t0, t1));
        }
    }
    inside.sort_by(|x, y| x.0.total_cmp(&y.0));
    let mut out = Vec::new();
    let mut t = 0.0;
    for (t0, t1) in inside {
        if t0 > t {
            out.push((add2(a, scale2(d, t)), add2(a, scale2(d, t0))));
        }
        t = t.max(t1);
    }
    if t < 1.0 {
        out.push((add2(a, scale2(d, t)), b));
    }
    out
}

/// Smallest distance from `path` to the boundary of `region`, ignoring the
/// parts of the path inside the start and target zones (∞ if none is left).
pub fn clearance_mm(path: &[P2], region: &ObstacleFreeRegion2d, zones: &[(P2, f64)]) -> f64 {
    let mut best = f64::INFINITY;
    let rings = region.contours();
    for w in path.windows(2) {
        for (a, b) in outside_discs(w[0], w[1], zones) {
            for ring in &rings {
                let n = ring.len();
                for i in 0..n {
                    let d = segment_segment_distance(a, b, ring[i], ring[(i + 1) % n]);
                    best = best.min(d);
                }
            }
        }
    }
    best
}
