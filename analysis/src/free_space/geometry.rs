//! Small plane and space geometry for the free-motion analysis: vectors as
//! `[f64; 2]` / `[f64; 3]` in millimetres, segment intersection and distance,
//! polyline length, point in polygon.

pub type P2 = [f64; 2];
pub type P3 = [f64; 3];

pub fn sub2(a: P2, b: P2) -> P2 {
    [a[0] - b[0], a[1] - b[1]]
}

pub fn add2(a: P2, b: P2) -> P2 {
    [a[0] + b[0], a[1] + b[1]]
}

pub fn scale2(a: P2, k: f64) -> P2 {
    [a[0] * k, a[1] * k]
}

pub fn dot2(a: P2, b: P2) -> f64 {
    a[0] * b[0] + a[1] * b[1]
}

/// z component of the cross product: > 0 when `b` is counter-clockwise of `a`.
pub fn cross2(a: P2, b: P2) -> f64 {
    a[0] * b[1] - a[1] * b[0]
}

pub fn dist2(a: P2, b: P2) -> f64 {
    (a[0] - b[0]).hypot(a[1] - b[1])
}

pub fn sub3(a: P3, b: P3) -> P3 {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}

pub fn add3(a: P3, b: P3) -> P3 {
    [a[0] + b[0], a[1] + b[1], a[2] + b[2]]
}

pub fn scale3(a: P3, k: f64) -> P3 {
    [a[0] * k, a[1] * k, a[2] * k]
}

pub fn dot3(a: P3, b: P3) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

pub fn cross3(a: P3, b: P3) -> P3 {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

pub fn norm3(a: P3) -> f64 {
    dot3(a, a).sqrt()
}

pub fn dist3(a: P3, b: P3) -> f64 {
    norm3(sub3(a, b))
}

/// Length of a polyline, any dimension.
pub fn polyline_length<const D: usize>(points: &[[f64; D]]) -> f64 {
    points
        .windows(2)
        .map(|w| {
            (0..D)
                .map(|k| (w[1][k] - w[0][k]).powi(2))
                .sum::<f64>()
                .sqrt()
        })
        .sum()
}

/// Proper or touching intersection of segments `a0a1` and `b0b1`: the
/// parameters `(t, u)` along each, both in [0, 1]. Parallel segments give
/// `None` (a collinear overlap is not a crossing for loop or side tests).
pub fn segment_intersection(a0: P2, a1: P2, b0: P2, b1: P2) -> Option<(f64, f64)> {
    let r = sub2(a1, a0);
    let s = sub2(b1, b0);
    let denom = cross2(r, s);
    if denom.abs() <= 1e-12 * (dot2(r, r) * dot2(s, s)).sqrt().max(1e-300) {
        return None;
    }
    let qp = sub2(b0, a0);
    let t = cross2(qp, s) / denom;
    let u = cross2(qp, r) / denom;
    ((0.0..=1.0).contains(&t) && (0.0..=1.0).contains(&u)).then_some((t, u))
}

/// Distance from `p` to segment `a b`.
pub fn point_segment_distance(p: P2, a: P2, b: P2) -> f64 {
    let ab = sub2(b, a);
    let len2 = dot2(ab, ab);
    let t = if len2 > 0.0 {
        (dot2(sub2(p, a), ab) / len2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    dist2(p, add2(a, scale2(ab, t)))
}

/// Distance between segments `a0a1` and `b0b1` (zero when they cross).
pub fn segment_segment_distance(a0: P2, a1: P2, b0: P2, b1: P2) -> f64 {
    if segment_intersection(a0, a1, b0, b1).is_some() {
        return 0.0;
    }
    point_segment_distance(a0, b0, b1)
        .min(point_segment_distance(a1, b0, b1))
        .min(point_segment_distance(b0, a0, a1))
        .min(point_segment_distance(b1, a0, a1))
}

/// Even-odd point in polygon (closed contour, last vertex joins the first).
pub fn point_in_polygon(p: P2, polygon: &[P2]) -> bool {
    let mut inside = false;
    let n = polygon.len();
    for i in 0..n {
        let a = polygon[i];
        let b = polygon[(i + 1) % n];
        if (a[1] > p[1]) != (b[1] > p[1]) {
            let x = a[0] + (p[1] - a[1]) / (b[1] - a[1]) * (b[0] - a[0]);
            if x > p[0] {
                inside = !inside;
            }
        }
    }
    inside
}

/// Signed area of a closed contour: > 0 when counter-clockwise.
pub fn signed_area(polygon: &[P2]) -> f64 {
    let n = polygon.len();
    (0..n)
        .map(|i| cross2(polygon[i], polygon[(i + 1) % n]))
        .sum::<f64>()
        / 2.0
}

/// Distance from `p` to the boundary of a closed contour.
pub fn distance_to_contour(p: P2, polygon: &[P2]) -> f64 {
    let n = polygon.len();
    (0..n)
        .map(|i| point_segment_distance(p, polygon[i], polygon[(i + 1) % n]))
        .fold(f64::INFINITY, f64::min)
}
