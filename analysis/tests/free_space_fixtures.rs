//! Hand-built demonstration fixtures for the free-motion tests and the
//! benchmark, until the simulator's demonstrations exist: a 2D obstacle
//! course with known rectangular obstacles, and a 3D task of passing over
//! one box. Demonstrations are noisy (uniform ±2 mm, the thesis's sensor)
//! samples of known polylines with human-like wiggles, some with loops.
//!
//! Included by the free_space test files with `#[path]`; it also checks
//! itself: the true demonstrations keep clear of the obstacles.

#![allow(dead_code)]

use phd_demo::{Demonstration, Sample};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

pub type P2 = [f64; 2];
pub type P3 = [f64; 3];

/// An axis-aligned box obstacle, `lo` to `hi`, mm.
#[derive(Debug, Clone, Copy)]
pub struct Box3 {
    pub lo: P3,
    pub hi: P3,
}

/// The 2D course: start near (0, 0), target near (420, 0); obstacle O1 is
/// passed above, O2 below (z is ignored).
pub const OBSTACLES_2D: [Box3; 2] = [
    Box3 {
        lo: [100.0, -80.0, -1e3],
        hi: [160.0, 25.0, 1e3],
    },
    Box3 {
        lo: [230.0, -25.0, -1e3],
        hi: [290.0, 80.0, 1e3],
    },
];

/// The 3D task: a box passed over the top.
pub const OBSTACLE_3D: Box3 = Box3 {
    lo: [150.0, -60.0, 0.0],
    hi: [250.0, 60.0, 100.0],
};

/// True (noise-free) demonstrations and the recorded ones.
pub struct Fixture {
    pub truth: Vec<Vec<P3>>,
    pub demos: Vec<Demonstration>,
}

fn lerp3(a: P3, b: P3, t: f64) -> P3 {
    [
        a[0] + t * (b[0] - a[0]),
        a[1] + t * (b[1] - a[1]),
        a[2] + t * (b[2] - a[2]),
    ]
}

fn dist3(a: P3, b: P3) -> f64 {
    ((a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2) + (a[2] - b[2]).powi(2)).sqrt()
}

/// Points every `step` mm along a polyline.
fn densify(way: &[P3], step: f64) -> Vec<P3> {
    let mut out = vec![way[0]];
    for w in way.windows(2) {
        let n = (dist3(w[0], w[1]) / step).ceil().max(1.0) as usize;
        for k in 1..=n {
            out.push(lerp3(w[0], w[1], k as f64 / n as f64));
        }
    }
    out
}

/// A prolate-cycloid loop (it crosses itself) starting at `q`, heading +x,
/// bulging towards +y·`side`.
fn cycloid_loop(q: P3, side: f64) -> Vec<P3> {
    let (a, r) = (3.0, 15.0);
    (1..=60)
        .map(|k| {
            let th = std::f64::consts::TAU * k as f64 / 60.0;
            [
                q[0] + a * th - r * th.sin(),
                q[1] + side * r * (1.0 - th.cos()),
                q[2],
            ]
        })
        .collect()
}

/// Low-frequency sideways wiggle added to a dense truth polyline.
fn wiggle(points: &mut [P3], rng: &mut ChaCha8Rng, amplitude: f64, planar: bool) {
    let (f1, f2) = (rng.random_range(0.01..0.03), rng.random_range(0.01..0.03));
    let (p1, p2) = (rng.random_range(0.0..6.3), rng.random_range(0.0..6.3));
    let n = points.len();
    for (k, p) in points.iter_mut().enumerate() {
        // Taper to zero at both ends so start and target stay put.
        let taper = ((k as f64 / n as f64) * std::f64::consts::PI).sin();
        let s = k as f64;
        p[1] += taper * amplitude * (f1 * s + p1).sin();
        if !planar {
            p[2] += taper * amplitude * (f2 * s + p2).sin();
        }
    }
}

/// Samples `truth` to `samples` records with uniform ±`noise` mm noise.
fn record(
    name: String,
    truth: &[P3],
    samples: usize,
    noise: f64,
    rng: &mut ChaCha8Rng,
) -> Demonstration {
    let mut s_at = vec![0.0];
    for w in truth.windows(2) {
        let last = s_at[s_at.len() - 1];
        s_at.push(last + dist3(w[0], w[1]));
    }
    let total = s_at[s_at.len() - 1];
    let mut k = 0;
    let samples = (0..samples)
        .map(|i| {
            let s = total * i as f64 / (samples - 1) as f64;
            while k + 2 < s_at.len() && s_at[k + 1] < s {
                k += 1;
            }
            let span = (s_at[k + 1] - s_at[k]).max(1e-12);
            let p = lerp3(
                truth[k],
                truth[k + 1],
                ((s - s_at[k]) / span).clamp(0.0, 1.0),
            );
            Sample {
                t_s: i as f64 * 0.05,
                position_mm: [
                    p[0] + rng.random_range(-noise..=noise),
                    p[1] + rng.random_range(-noise..=noise),
                    p[2] + rng.random_range(-noise..=noise),
                ],
                force_n: [0.0; 3],
                grip_closed: true,
            }
        })
        .collect();
    Demonstration { name, samples }
}

/// Waypoints of one 2D demonstration; `below_o1` makes it pass O1 on the
/// other side (the inconsistent demonstrator).
fn course_2d(rng: &mut ChaCha8Rng, below_o1: bool) -> Vec<P3> {
    let mut r = |lo: f64, hi: f64| rng.random_range(lo..hi);
    let z = 50.0;
    let mut way = vec![[r(-3.0, 3.0), r(-3.0, 3.0), z]];
    if below_o1 {
        way.extend([
            [60.0 + r(-5.0, 5.0), -60.0, z],
            [100.0 + r(-5.0, 0.0), -100.0 + r(-5.0, 0.0), z],
            [160.0 + r(0.0, 5.0), -100.0 + r(-5.0, 0.0), z],
        ]);
    } else {
        way.extend([
            [50.0 + r(-5.0, 5.0), 20.0 + r(-5.0, 10.0), z],
            [100.0 + r(-8.0, 0.0), 40.0 + r(0.0, 30.0), z],
            [160.0 + r(0.0, 8.0), 40.0 + r(0.0, 30.0), z],
        ]);
    }
    way.extend([
        [230.0 + r(-8.0, 0.0), -40.0 - r(0.0, 30.0), z],
        [290.0 + r(0.0, 8.0), -40.0 - r(0.0, 30.0), z],
        [360.0 + r(-5.0, 5.0), -15.0 + r(-8.0, 8.0), z],
        [420.0 + r(-3.0, 3.0), r(-3.0, 3.0), z],
    ]);
    way
}

/// `n` demonstrations of the 2D course, `samples` records each; those in
/// `loops` get a loop near x = 380 mm, those in `below` pass O1 below.
pub fn fixture_2d(
    n: usize,
    samples: usize,
    seed: u64,
    loops: &[usize],
    below: &[usize],
) -> Fixture {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let (mut truth, mut demos) = (Vec::new(), Vec::new());
    for i in 0..n {
        let way = course_2d(&mut rng, below.contains(&i));
        let mut dense = densify(&way, 1.0);
        wiggle(&mut dense, &mut rng, 3.0, true);
        if loops.contains(&i) {
            // Splice a loop in where the demonstration passes x = 380 mm.
            if let Some(k) = dense.iter().position(|p| p[0] >= 380.0) {
                let lp = cycloid_loop(dense[k], 1.0);
                let end = lp[lp.len() - 1];
                let rest: Vec<P3> = dense[k + 1..]
                    .iter()
                    .filter(|p| p[0] > end[0])
                    .copied()
                    .collect();
                dense.truncate(k + 1);
                dense.extend(lp);
                dense.extend(rest);
            }
        }
        demos.push(record(
            format!("demo_{:02}", i + 1),
            &dense,
            samples,
            2.0,
            &mut rng,
        ));
        truth.push(dense);
    }
    Fixture { truth, demos }
}

/// `n` demonstrations of passing over the 3D box.
pub fn fixture_3d(n: usize, samples: usize, seed: u64) -> Fixture {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let (mut truth, mut demos) = (Vec::new(), Vec::new());
    for i in 0..n {
        let mut r = |lo: f64, hi: f64| rng.random_range(lo..hi);
        let way = vec![
            [r(-4.0, 4.0), r(-4.0, 4.0), r(-4.0, 4.0)],
            [80.0 + r(-10.0, 10.0), r(-25.0, 25.0), 60.0 + r(0.0, 40.0)],
            [150.0 + r(-10.0, 0.0), r(-30.0, 30.0), 112.0 + r(0.0, 35.0)],
            [250.0 + r(0.0, 10.0), r(-30.0, 30.0), 112.0 + r(0.0, 35.0)],
            [320.0 + r(-10.0, 10.0), r(-25.0, 25.0), 60.0 + r(0.0, 40.0)],
            [400.0 + r(-4.0, 4.0), r(-4.0, 4.0), r(-4.0, 4.0)],
        ];
        let mut dense = densify(&way, 1.0);
        wiggle(&mut dense, &mut rng, 3.0, false);
        demos.push(record(
            format!("demo_{:02}", i + 1),
            &dense,
            samples,
            2.0,
            &mut rng,
        ));
        truth.push(dense);
    }
    Fixture { truth, demos }
}

/// Distance from a point to a box (0 inside); `planar` ignores z.
pub fn box_distance(p: P3, b: &Box3, planar: bool) -> f64 {
    let dims = if planar { 2 } else { 3 };
    (0..dims)
        .map(|k| (b.lo[k] - p[k]).max(p[k] - b.hi[k]).max(0.0).powi(2))
        .sum::<f64>()
        .sqrt()
}

/// Smallest distance of a segment to a box, by dense sampling (0.05 mm).
pub fn segment_box_distance(a: P3, b: P3, bx: &Box3, planar: bool) -> f64 {
    let n = (dist3(a, b) / 0.05).ceil().max(1.0) as usize;
    (0..=n)
        .map(|k| box_distance(lerp3(a, b, k as f64 / n as f64), bx, planar))
        .fold(f64::INFINITY, f64::min)
}

pub fn length3(points: &[P3]) -> f64 {
    points.windows(2).map(|w| dist3(w[0], w[1])).sum()
}

#[test]
fn true_demonstrations_keep_clear_of_the_obstacles() {
    let f = fixture_2d(10, 600, 7, &[2, 5], &[]);
    for truth in &f.truth {
        for p in truth {
            for o in &OBSTACLES_2D {
                assert!(
                    box_distance(*p, o, true) >= 6.0,
                    "2D fixture point {p:?} too near {o:?}"
                );
            }
        }
    }
    let f = fixture_3d(15, 200, 11);
    for truth in &f.truth {
        for p in truth {
            assert!(
                box_distance(*p, &OBSTACLE_3D, false) >= 6.0,
                "3D fixture point {p:?} too near"
            );
        }
    }
}
