//! The buffer between robot path and region boundary (thesis §2.2.5): the
//! region shrunk by `b`, joined with two small zones around start and target
//! where the region narrows to zero width and the buffer is waived.
//!
//! The shrunk region is `R_F` minus a capsule of radius `b` around every
//! boundary edge. Each capsule is replaced by a polygon that contains it
//! (circumscribed caps), and the zone discs by inscribed polygons, so every
//! point of the buffered polygon outside the true zone discs is at least
//! `b` from the boundary of `R_F`, exactly and not only approximately.

use i_overlay::core::fill_rule::FillRule;
use i_overlay::core::overlay_rule::OverlayRule;
use i_overlay::float::simplify::SimplifyShape;
use i_overlay::float::single::SingleFloatOverlay;

use super::error::FreeSpaceError;
use super::geometry::{
    add2, dist2, distance_to_contour, dot2, point_in_polygon, scale2, segment_segment_distance,
    signed_area, sub2, P2,
};
use super::region2d::ObstacleFreeRegion2d;

/// Vertices of each capsule cap polygon (a multiple of 4).
const CAP_VERTICES: usize = 16;
/// Vertices of each zone disc polygon.
const ZONE_VERTICES: usize = 64;
/// Extra width added to the buffer so that float rounding in the polygon
/// engine never brings the buffered boundary closer than `b`.
pub const BUFFER_MARGIN_MM: f64 = 1e-6;

/// The region the robot path may use.
#[derive(Debug, Clone, PartialEq)]
pub struct BufferedRegion2d {
    /// Counter-clockwise simple polygon; start and target lie on it.
    pub polygon: Vec<P2>,
    pub buffer_mm: f64,
    /// Radius of the disc around the start where the buffer is waived.
    pub start_zone_mm: f64,
    /// Radius of the disc around the target where the buffer is waived.
    pub target_zone_mm: f64,
}

/// A polygon containing the capsule of radius `r` around segment `ab`.
fn capsule(a: P2, b: P2, r: f64) -> Vec<P2> {
    let dir = sub2(b, a)[1].atan2(sub2(b, a)[0]);
    let k = CAP_VERTICES;
    let step = std::f64::consts::TAU / k as f64;
    // Circumscribed k-gon: its edges are tangent to the circle of radius r.
    let rr = r / (step / 2.0).cos();
    let vertex = |j: usize| {
        let ang = dir - std::f64::consts::FRAC_PI_2 + step / 2.0 + step * j as f64;
        [rr * ang.cos(), rr * ang.sin()]
    };
    let mut out = Vec::with_capacity(k);
    for j in 0..k / 2 {
        out.push(add2(b, vertex(j)));
    }
    for j in k / 2..k {
        out.push(add2(a, vertex(j)));
    }
    out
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
        return Ok(BufferedRegion2d {
            polygon: region.boundary.clone(),
            buffer_mm: 0.0,
            start_zone_mm: 0.0,
            target_zone_mm: 0.0,
        });
    }
    let r = buffer_mm + BUFFER_MARGIN_MM;
    let n = region.boundary.len();
    let capsules: Vec<Vec<P2>> = (0..n)
        .map(|i| (region.boundary[i], region.boundary[(i + 1) % n]))
        .filter(|(a, b)| dist2(*a, *b) > 0.0)
        .map(|(a, b)| capsule(a, b, r))
        .collect();
    let subject = vec![region.boundary.clone()];
    let shrunk = subject.overlay_as::<i64>(&capsules, OverlayRule::Difference, FillRule::NonZero);
    let too_wide = |detail: String| FreeSpaceError::BufferTooWide { buffer_mm, detail };
    if shrunk.is_empty() {
        return Err(too_wide(
            "nothing of the region is that far from its boundary".into(),
        ));
    }
    // The piece nearest the start must also be the one nearest the target.
    let nearest = |p: P2| {
        shrunk
            .iter()
            .enumerate()
            .map(|(k, s)| (k, distance_to_contour(p, &s[0])))
            .min_by(|a, b| a.1.total_cmp(&b.1))
            .map(|(k, d)| (k, d))
    };
    let (ks, ds) = nearest(region.start).ok_or_else(|| too_wide("no piece".into()))?;
    let (kt, dt) = nearest(region.target).ok_or_else(|| too_wide("no piece".into()))?;
    if ks != kt {
        return Err(too_wide(format!(
            "the region narrows below {:.2} mm between start and target, splitting the buffered region into {} pieces",
            2.0 * buffer_mm,
            shrunk.len()
        )));
    }
    let start_zone_mm = zone_mm.unwrap_or(ds + buffer_mm);
    let target_zone_mm = zone_mm.unwrap_or(dt + buffer_mm);
    let discs = vec![
        inscribed_disc(region.start, start_zone_mm),
        inscribed_disc(region.target, target_zone_mm),
    ];
    let zones = discs.overlay_as::<i64>(&subject, OverlayRule::Intersect, FillRule::NonZero);
    let mut contours: Vec<Vec<P2>> = shrunk[ks].clone();
    for z in zones {
        contours.extend(z);
    }
    let joined = contours.simplify_shape_as::<i64>(FillRule::NonZero);
    let on = |p: P2, c: &Vec<P2>| point_in_polygon(p, c) || distance_to_contour(p, c) <= 1e-6;
    let shape = joined
        .iter()
        .find(|s| on(region.start, &s[0]) && on(region.target, &s[0]))
        .ok_or_else(|| {
            too_wide(format!(
                "start and target zones ({start_zone_mm:.2} and {target_zone_mm:.2} mm) do not join the buffered region"
            ))
        })?;
    if shape.len() > 1 {
        return Err(FreeSpaceError::RegionNotSimple {
            detail: "the buffered region encloses a hole".into(),
        });
    }
    let mut polygon = shape[0].clone();
    if signed_area(&polygon) < 0.0 {
        polygon.reverse();
    }
    Ok(BufferedRegion2d {
        polygon,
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
    let n = region.boundary.len();
    let mut best = f64::INFINITY;
    for w in path.windows(2) {
        for (a, b) in outside_discs(w[0], w[1], zones) {
            for i in 0..n {
                let d = segment_segment_distance(
                    a,
                    b,
                    region.boundary[i],
                    region.boundary[(i + 1) % n],
                );
                best = best.min(d);
            }
        }
    }
    best
}
