//! Plane geometry the 2D free-space tests check the analysis with, written
//! apart from the analysis's own (an independent reference).

/// A point of the plane, mm.
pub type P2 = [f64; 2];

/// The distance between two points.
pub fn d(a: P2, b: P2) -> f64 {
    (a[0] - b[0]).hypot(a[1] - b[1])
}

/// The length of a polyline.
pub fn length(p: &[P2]) -> f64 {
    p.windows(2).map(|w| d(w[0], w[1])).sum()
}

/// The distance from `p` to the segment `a`–`b`.
pub fn seg_point(p: P2, a: P2, b: P2) -> f64 {
    let ab = [b[0] - a[0], b[1] - a[1]];
    let l2 = ab[0] * ab[0] + ab[1] * ab[1];
    let t = if l2 > 0.0 {
        (((p[0] - a[0]) * ab[0] + (p[1] - a[1]) * ab[1]) / l2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    d(p, [a[0] + t * ab[0], a[1] + t * ab[1]])
}
