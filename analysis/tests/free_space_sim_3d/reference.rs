//! The independent measure of the 3D region for the tests: the convex hull
//! of the demonstrations' crossings with the plane normal to the path
//! (Fig. AIII.3) by gift wrapping, and the distance from the path point to
//! its boundary. Written apart from the analysis (which certifies segments
//! by cones, never by hulls).

// Shared by two test binaries; each uses part of it.
#![allow(dead_code)]

use phd_analysis::free_space::SpatialAnalysis;

pub type P3 = [f64; 3];

/// Crossings farther than this from the path point do not bound its
/// cross-section (the region's locality, as documented in region3d.rs).
pub const LOCAL_RADIUS_MM: f64 = 60.0;

pub fn sub(a: P3, b: P3) -> P3 {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}
pub fn dot(a: P3, b: P3) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}
pub fn crs(a: P3, b: P3) -> P3 {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}
pub fn unit(a: P3) -> P3 {
    let n = dot(a, a).sqrt();
    [a[0] / n, a[1] / n, a[2] / n]
}
pub fn length(p: &[P3]) -> f64 {
    p.windows(2)
        .map(|w| dot(sub(w[1], w[0]), sub(w[1], w[0])).sqrt())
        .sum()
}

/// Clearance at `p` for a path heading `d`: the crossings of the
/// demonstrations with the plane through `p` normal to `d` within the local
/// radius, their convex hull by gift wrapping, the distance from `p` to the
/// hull boundary (negative outside).
pub fn cross_section_clearance(demos: &[Vec<P3>], p: P3, d: P3) -> f64 {
    let n = unit(d);
    let helper = if n[0].abs() < 0.9 {
        [1.0, 0.0, 0.0]
    } else {
        [0.0, 1.0, 0.0]
    };
    let e1 = unit(crs(n, helper));
    let e2 = crs(n, e1);
    let mut pts: Vec<[f64; 2]> = Vec::new();
    for demo in demos {
        for w in demo.windows(2) {
            let (sa, sb) = (dot(sub(w[0], p), n), dot(sub(w[1], p), n));
            if (sa <= 0.0) != (sb <= 0.0) {
                let t = sa / (sa - sb);
                let q = sub(
                    [
                        w[0][0] + t * (w[1][0] - w[0][0]),
                        w[0][1] + t * (w[1][1] - w[0][1]),
                        w[0][2] + t * (w[1][2] - w[0][2]),
                    ],
                    p,
                );
                let c = [dot(q, e1), dot(q, e2)];
                if c[0].hypot(c[1]) <= LOCAL_RADIUS_MM {
                    pts.push(c);
                }
            }
        }
    }
    if pts.len() < 3 {
        return f64::NEG_INFINITY;
    }
    let start = (0..pts.len())
        .min_by(|&a, &b| {
            pts[a][0]
                .total_cmp(&pts[b][0])
                .then(pts[a][1].total_cmp(&pts[b][1]))
        })
        .unwrap_or(0);
    let cr = |o: [f64; 2], a: [f64; 2], b: [f64; 2]| {
        (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0])
    };
    let mut hull = vec![start];
    loop {
        let cur = hull[hull.len() - 1];
        let mut next = (cur + 1) % pts.len();
        for k in 0..pts.len() {
            if cr(pts[cur], pts[next], pts[k]) < 0.0 {
                next = k;
            }
        }
        if next == start || hull.len() > pts.len() {
            break;
        }
        hull.push(next);
    }
    let m = hull.len();
    if m < 3 {
        return f64::NEG_INFINITY;
    }
    (0..m)
        .map(|i| {
            let (a, b) = (pts[hull[i]], pts[hull[(i + 1) % m]]);
            let e = [b[0] - a[0], b[1] - a[1]];
            (e[0] * (-a[1]) - e[1] * (-a[0])) / e[0].hypot(e[1])
        })
        .fold(f64::INFINITY, f64::min)
}

/// The least clearance along `path`, sampled every 0.25 mm, outside the
/// analysis's start and target zones (where the buffer is waived, §2.2.5).
pub fn min_clearance(a: &SpatialAnalysis, path: &[P3]) -> f64 {
    let mut least = f64::INFINITY;
    for w in path.windows(2) {
        let d = sub(w[1], w[0]);
        let n = (dot(d, d).sqrt() / 0.25).ceil().max(1.0) as usize;
        for k in 0..=n {
            let t = k as f64 / n as f64;
            let p = [w[0][0] + t * d[0], w[0][1] + t * d[1], w[0][2] + t * d[2]];
            if a.zones
                .iter()
                .any(|&(c, r)| dot(sub(p, c), sub(p, c)).sqrt() < r)
            {
                continue;
            }
            least = least.min(cross_section_clearance(&a.loop_free, p, d));
        }
    }
    least
}
