//! A shorter 3D path than the quadrant method, in the same region (thesis
//! App. III names its 3D path "satisfactory but not the shortest").
//!
//! Starting from a certified path (the quadrant method's, or the chain
//! along the spine), vertices are dropped and pulled towards the chord of
//! their neighbours whenever every changed segment stays certified
//! ([`super::certify`]: the quadrants at any roll, or the octagon), so the
//! result is never longer than the path it starts from and keeps its
//! buffer.
//!
//! Why this and not a search over the whole region: the region in 3D is
//! defined only through cross-sections normal to the path (the thesis never
//! builds its boundary), so any path must be certified segment by segment
//! by the same exact test; string-pulling a certified path keeps every
//! accepted change certified, which makes "no longer than the baseline,
//! buffer kept" hold by construction rather than by sampling.
//!
//! The region, as measured: at a path point `p` heading `d`, the convex
//! hull of the crossings of the demonstrations with the plane through `p`
//! normal to `d` that lie within `LOCAL_RADIUS_MM` of `p` (Fig. AIII.3; a
//! plane also cuts far legs of the bundle, which are not its cross-section
//! here). Clearance is the distance from `p` to that hull's boundary. A
//! certified segment has, at every point, crossings within the radius in
//! every cone of a square or octagon of inradius `b`, so the hull holds the
//! disc of radius `b` and that distance is at least `b` (the tests
//! recompute it independently).

use super::certify::{segment_certified, RegionTest};
use super::geometry::{add3, dist3, dot3, norm3, polyline_length, scale3, sub3, P2, P3};
use super::quadrant::{SegmentFrame, Zones};

/// A relaxation pass that gains less than this ends the round.
const MIN_GAIN_MM: f64 = 0.05;
/// Vertices a shortcut may skip at once.
const SHORTCUT_LOOKAHEAD: usize = 16;

fn toward(p: P3, q: P3, alpha: f64) -> P3 {
    add3(p, scale3(sub3(q, p), alpha))
}

/// Projection of `p` on the segment `a b`.
fn project(p: P3, a: P3, b: P3) -> P3 {
    let ab = sub3(b, a);
    let l2 = dot3(ab, ab);
    if l2 == 0.0 {
        return a;
    }
    toward(a, b, (dot3(sub3(p, a), ab) / l2).clamp(0.0, 1.0))
}

/// Drops every vertex it can: from each kept vertex, the farthest later
/// vertex reachable by one certified segment.
fn shortcut(
    demos: &[Vec<P3>],
    path: &[P3],
    buffer_mm: f64,
    zones: &Zones,
    test: RegionTest,
) -> Vec<P3> {
    let mut out = vec![path[0]];
    let mut i = 0;
    while i + 1 < path.len() {
        let j = (i + 2..path.len().min(i + 1 + SHORTCUT_LOOKAHEAD))
            .rev()
            .find(|&j| segment_certified(demos, path[i], path[j], buffer_mm, zones, test))
            .unwrap_or(i + 1);
        out.push(path[j]);
        i = j;
    }
    out
}

/// Pulls each interior vertex towards the chord of its neighbours.
fn relax(
    demos: &[Vec<P3>],
    path: &mut [P3],
    buffer_mm: f64,
    zones: &Zones,
    test: RegionTest,
) -> f64 {
    let mut gained = 0.0;
    for k in 1..path.len().saturating_sub(1) {
        let (a, v, b) = (path[k - 1], path[k], path[k + 1]);
        let before = dist3(a, v) + dist3(v, b);
        let goal = project(v, a, b);
        for alpha in [1.0, 0.5, 0.25, 0.125, 0.0625] {
            let w = toward(v, goal, alpha);
            if dist3(a, w) + dist3(w, b) < before - 1e-9
                && segment_certified(demos, a, w, buffer_mm, zones, test)
                && segment_certified(demos, w, b, buffer_mm, zones, test)
            {
                path[k] = w;
                gained += before - dist3(a, w) - dist3(w, b);
                break;
            }
        }
    }
    gained
}

/// Splits every segment longer than `max_mm` in two, so vertices can move.
fn subdivide(path: &[P3], max_mm: f64) -> Vec<P3> {
    let mut out = vec![path[0]];
    for w in path.windows(2) {
        if dist3(w[0], w[1]) > max_mm {
            out.push(toward(w[0], w[1], 0.5));
        }
        out.push(w[1]);
    }
    out
}

/// A path no longer than `baseline` (a certified path, e.g. the quadrant
/// method's) and certified segment by segment.
pub fn shorter_path(
    demos: &[Vec<P3>],
    baseline: &[P3],
    buffer_mm: f64,
    zones: &Zones,
    test: RegionTest,
) -> Vec<P3> {
    if baseline.len() < 2 {
        return baseline.to_vec();
    }
    let mut path = shortcut(demos, baseline, buffer_mm, zones, test);
    let scale = polyline_length(baseline);
    for round in 0..4 {
        if round > 0 {
            path = subdivide(&path, scale / (8.0 * f64::from(round)));
        }
        for _ in 0..30 {
            if relax(demos, &mut path, buffer_mm, zones, test) < MIN_GAIN_MM {
                break;
            }
        }
        path = shortcut(demos, &path, buffer_mm, zones, test);
    }
    if polyline_length(&path) <= polyline_length(baseline) {
        path
    } else {
        baseline.to_vec()
    }
}

/// Crossings of the demonstrations with the plane through `frame.origin`
/// perpendicular to `frame.x`, in the plane's (y, z) coordinates.
pub fn cross_section(demos: &[Vec<P3>], frame: &SegmentFrame) -> Vec<P2> {
    let mut out = Vec::new();
    for demo in demos {
        for w in demo.windows(2) {
            let (p, q) = (frame.local(w[0]), frame.local(w[1]));
            if (p[0] <= 0.0) != (q[0] <= 0.0) {
                let t = p[0] / (p[0] - q[0]);
                let c = [p[1] + t * (q[1] - p[1]), p[2] + t * (q[2] - p[2])];
                if c[0].hypot(c[1]) <= super::quadrant::LOCAL_RADIUS_MM {
                    out.push(c);
                }
            }
        }
    }
    out
}

/// Convex hull, counter-clockwise (monotone chain).
pub fn convex_hull(mut pts: Vec<P2>) -> Vec<P2> {
    pts.sort_by(|a, b| a[0].total_cmp(&b[0]).then(a[1].total_cmp(&b[1])));
    pts.dedup();
    if pts.len() < 3 {
        return pts;
    }
    let cross = |o: P2, a: P2, b: P2| (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0]);
    let mut hull: Vec<P2> = Vec::with_capacity(pts.len() + 1);
    for pass in 0..2 {
        let start = hull.len();
        let iter: Box<dyn Iterator<Item = &P2>> = if pass == 0 {
            Box::new(pts.iter())
        } else {
            Box::new(pts.iter().rev())
        };
        for &p in iter {
            while hull.len() >= start + 2
                && cross(hull[hull.len() - 2], hull[hull.len() - 1], p) <= 0.0
            {
                hull.pop();
            }
            hull.push(p);
        }
        hull.pop();
    }
    hull
}

/// Signed distance from the origin to the hull boundary: positive inside.
pub fn hull_clearance(hull: &[P2]) -> f64 {
    if hull.len() < 3 {
        return f64::NEG_INFINITY;
    }
    let n = hull.len();
    (0..n)
        .map(|i| {
            let (a, b) = (hull[i], hull[(i + 1) % n]);
            let e = [b[0] - a[0], b[1] - a[1]];
            let len = e[0].hypot(e[1]);
            // Inside a counter-clockwise hull the origin is left of each edge.
            (e[0] * (-a[1]) - e[1] * (-a[0])) / len
        })
        .fold(f64::INFINITY, f64::min)
}

/// Smallest cross-section clearance along `path`, sampled every
/// `step_mm`, outside the zones.
pub fn clearance_mm(demos: &[Vec<P3>], path: &[P3], zones: &Zones, step_mm: f64) -> f64 {
    let mut best = f64::INFINITY;
    for w in path.windows(2) {
        let d = sub3(w[1], w[0]);
        let len = norm3(d);
        if len == 0.0 {
            continue;
        }
        let n = (len / step_mm).ceil().max(1.0) as usize;
        for k in 0..=n {
            let p = toward(w[0], w[1], k as f64 / n as f64);
            if zones.iter().any(|&(c, r)| dist3(p, c) < r) {
                continue;
            }
            let frame = SegmentFrame::new(p, d, 0.0);
            best = best.min(hull_clearance(&convex_hull(cross_section(demos, &frame))));
        }
    }
    best
}
