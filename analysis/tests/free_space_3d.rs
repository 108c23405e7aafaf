//! The spatial free-motion analysis (App. III) on the hand-built box task:
//! the shorter path is no longer than the quadrant-method path on the same
//! data, both keep the buffer (checked by an independent cross-section
//! hull computation), and neither touches the true obstacle.

#[path = "free_space_fixtures.rs"]
mod fixtures;

use fixtures::{fixture_3d, length3, segment_box_distance, OBSTACLE_3D};
use phd_analysis::free_space::{analyse_spatial, FreeMotionConfig, NoiseModel, SpatialAnalysis};

type P3 = [f64; 3];

fn analysis() -> (fixtures::Fixture, SpatialAnalysis) {
    let f = fixture_3d(15, 200, 11);
    let config = FreeMotionConfig {
        buffer_mm: 2.0,
        noise: NoiseModel::Uniform { half_width_mm: 2.0 },
        // Zones from the data (zones.rs): where the bundle first holds the
        // buffer, plus one buffer.
        zone_mm: None,
        ..FreeMotionConfig::default()
    };
    let a = analyse_spatial(&f.demos, &config).expect("the fixture is consistent");
    (f, a)
}

fn sub(a: P3, b: P3) -> P3 {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}
fn dot(a: P3, b: P3) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}
fn crs(a: P3, b: P3) -> P3 {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}
fn unit(a: P3) -> P3 {
    let n = dot(a, a).sqrt();
    [a[0] / n, a[1] / n, a[2] / n]
}

/// Independent clearance at `p` for a path heading `d`: crossings of the
/// demonstrations with the plane through `p` normal to `d`, their convex
/// hull by gift wrapping, and the distance from `p` to the hull boundary
/// (negative outside).
fn cross_section_clearance(demos: &[Vec<P3>], p: P3, d: P3) -> f64 {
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
                let q = [
                    w[0][0] + t * (w[1][0] - w[0][0]) - p[0],
                    w[0][1] + t * (w[1][1] - w[0][1]) - p[1],
                    w[0][2] + t * (w[1][2] - w[0][2]) - p[2],
                ];
                pts.push([dot(q, e1), dot(q, e2)]);
            }
        }
    }
    if pts.len() < 3 {
        return f64::NEG_INFINITY;
    }
    // Gift wrapping from the lowest-leftmost point, counter-clockwise.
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
    (0..m)
        .map(|i| {
            let (a, b) = (pts[hull[i]], pts[hull[(i + 1) % m]]);
            let e = [b[0] - a[0], b[1] - a[1]];
            (e[0] * (-a[1]) - e[1] * (-a[0])) / e[0].hypot(e[1])
        })
        .fold(f64::INFINITY, f64::min)
}

fn min_clearance(a: &SpatialAnalysis, path: &[P3]) -> f64 {
    let mut least = f64::INFINITY;
    for w in path.windows(2) {
        let d = sub(w[1], w[0]);
        let len = dot(d, d).sqrt();
        let n = (len / 0.5).ceil() as usize;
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

#[test]
fn shorter_path_beats_the_quadrant_method_and_keeps_the_buffer() {
    let (f, a) = analysis();
    let quadrant_path = a
        .quadrant_path
        .as_ref()
        .expect("the quadrant method works on the fixture");
    let quadrant = length3(quadrant_path);
    let path = length3(&a.path);
    assert!(
        path <= quadrant + 1e-9,
        "path {path} mm > quadrant path {quadrant} mm"
    );
    let c_path = min_clearance(&a, &a.path);
    let c_quadrant = min_clearance(&a, quadrant_path);
    assert!(c_path >= 2.0 - 1e-9, "path clearance {c_path} mm");
    assert!(
        c_quadrant >= 2.0 - 1e-9,
        "quadrant clearance {c_quadrant} mm"
    );
    let shortest_truth = f
        .truth
        .iter()
        .map(|t| length3(t))
        .fold(f64::INFINITY, f64::min);
    eprintln!(
        "3D table: mean demo {:.0} mm, shortest demo {:.0} mm (true shortest {:.0}), quadrant path {:.0} mm, robot path {:.0} mm \
         (buffer 2 mm, 15 demos, zones {:.1}/{:.1} mm, clearance {:.2} mm)",
        a.plan.evidence.mean_demo_mm,
        a.plan.evidence.shortest_demo_mm,
        shortest_truth,
        quadrant,
        path,
        a.zones[0].1,
        a.zones[1].1,
        c_path
    );
    assert!(
        path < a.plan.evidence.shortest_demo_mm,
        "path {path} not shorter than every demonstration"
    );
}

#[test]
fn paths_avoid_the_true_obstacle() {
    let (_, a) = analysis();
    for path in [Some(&a.path), a.quadrant_path.as_ref()]
        .into_iter()
        .flatten()
    {
        for w in path.windows(2) {
            let d = segment_box_distance(w[0], w[1], &OBSTACLE_3D, false);
            assert!(d > 1.0, "segment {w:?} within {d} mm of the box");
        }
    }
}

#[test]
fn paths_join_start_and_target() {
    let (_, a) = analysis();
    for path in [Some(&a.path), a.quadrant_path.as_ref()]
        .into_iter()
        .flatten()
    {
        assert_eq!(path.first(), a.loop_free[0].first());
        assert_eq!(path.last(), a.loop_free[0].last());
    }
    assert!(!a.plan.planar);
    assert_eq!(a.plan.evidence.demos, 15);
}
