//! The secondary segmentation (thesis §4.3, Fig. 4.7) on demonstrations
//! built from their geometry: a part lowered onto an edge (floor z = 0
//! against a wall on the −y side), slid along it in +x to its end at
//! x = 60, over the floor to a second wall at x = 100, and along that
//! wall-floor edge in +y. In most demonstrations the part turns onto the
//! floor (the floor state is detectable: v̂ changes, f̂_c stays −z); in
//! one it runs straight on, so that its edge and floor states are a single
//! straight segment (§4.2.2.1) that the secondary segmentation must split
//! where the floor begins.

use nalgebra::Vector3;
use phd_analysis::segmentation::{segment, SegmentationOptions};
use phd_demo::{Demonstration, Sample};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

const RATE_HZ: f64 = 37.0;
const SPEED_MM_PER_S: f64 = 30.0;
const PUSH_N: f64 = 6.0;
const MU: f64 = 0.3;

struct Builder {
    rng: ChaCha8Rng,
    samples: Vec<Sample>,
    t: f64,
}

impl Builder {
    fn gaussian(&mut self, sigma: f64) -> f64 {
        // Box–Muller from two uniforms.
        let u: f64 = self.rng.random_range(1e-12..1.0);
        let v: f64 = self.rng.random_range(0.0..1.0);
        sigma * (-2.0 * u.ln()).sqrt() * (std::f64::consts::TAU * v).cos()
    }

    fn push(&mut self, p: Vector3<f64>, f: Vector3<f64>) {
        let pos = [0, 1, 2].map(|i| p[i] + self.gaussian(0.5));
        let force = [0, 1, 2].map(|i| f[i] + self.gaussian(0.1));
        self.samples.push(Sample {
            t_s: self.t,
            position_mm: pos,
            force_n: force,
            grip_closed: true,
        });
        self.t += 1.0 / RATE_HZ;
    }

    /// Moves from `a` to `b` at constant speed; `force(p, v̂, t)`.
    fn travel(
        &mut self,
        a: Vector3<f64>,
        b: Vector3<f64>,
        force: impl Fn(Vector3<f64>, Vector3<f64>, f64) -> Vector3<f64>,
    ) {
        let d = b - a;
        let steps = (d.norm() / SPEED_MM_PER_S * RATE_HZ).round().max(1.0) as usize;
        let v = d.normalize();
        for k in 1..=steps {
            let p = a + d * (k as f64 / steps as f64);
            let f = force(p, v, self.t);
            self.push(p, f);
        }
    }

    fn hold(&mut self, p: Vector3<f64>, f: Vector3<f64>, seconds: f64) {
        for _ in 0..(seconds * RATE_HZ).round() as usize {
            self.push(p, f);
        }
    }
}

/// A push that swings inside the cone of two constraint normals (Fig.
/// 3.13), plus the friction along the motion.
fn edge_force(n1: Vector3<f64>, n2: Vector3<f64>, v: Vector3<f64>, t: f64) -> Vector3<f64> {
    let s = 0.5 + 0.4 * (std::f64::consts::TAU * t / 1.1).sin();
    let n = (n1 * s + n2 * (1.0 - s)).normalize();
    n * PUSH_N + v * (MU * PUSH_N)
}

/// One demonstration; `straight` runs the floor part straight on.
fn demonstration(name: &str, seed: u64, straight: bool) -> Demonstration {
    let mut b = Builder {
        rng: ChaCha8Rng::seed_from_u64(seed),
        samples: Vec::new(),
        t: 0.0,
    };
    let down = Vector3::new(0.0, 0.0, -1.0);
    let minus_y = Vector3::new(0.0, -1.0, 0.0);
    let plus_x = Vector3::new(1.0, 0.0, 0.0);
    let start = Vector3::new(0.0, 0.0, 40.0);
    let touch = Vector3::zeros();
    // Free motion down onto the edge, then a short hesitation.
    b.travel(start, touch, |_, _, _| Vector3::zeros());
    b.hold(touch, (down + minus_y).normalize() * PUSH_N, 0.3);
    // Along the edge to its end.
    let edge_end = Vector3::new(60.0, 0.0, 0.0);
    b.travel(touch, edge_end, |_, v, t| edge_force(down, minus_y, v, t));
    // Over the floor to the second wall at x = 100: straight on, or
    // turning a little to +y.
    let floor = |_: Vector3<f64>, v: Vector3<f64>, _: f64| down * PUSH_N + v * (MU * PUSH_N);
    let wall_at = Vector3::new(100.0, if straight { 0.0 } else { 30.0 }, 0.0);
    if straight {
        b.travel(edge_end, wall_at, floor);
    } else {
        // Off the edge the part turns onto the floor (37°) and bends.
        let bend = Vector3::new(80.0, 18.0, 0.0);
        b.travel(edge_end, bend, floor);
        b.travel(bend, wall_at, floor);
    }
    // The wall stops the part; the push turns into the wall-floor edge.
    b.hold(wall_at, (down + plus_x).normalize() * PUSH_N, 0.4);
    let end = wall_at + Vector3::new(0.0, 50.0, 0.0);
    b.travel(wall_at, end, |_, v, t| edge_force(down, plus_x, v, t));
    b.hold(end, (down + plus_x).normalize() * PUSH_N, 0.3);
    Demonstration {
        name: name.to_string(),
        samples: b.samples,
    }
}

#[test]
fn a_straight_run_over_an_undetected_transition_is_split_where_the_floor_begins() {
    let mut demos: Vec<Demonstration> = (0..5)
        .map(|i| demonstration(&format!("demo_{i:02}"), 10 + i as u64, false))
        .collect();
    demos.push(demonstration("demo_straight", 99, true));
    let seg = segment(&demos, &SegmentationOptions::default()).expect("corresponding subtasks");
    for (name, segments) in seg.demos.iter().zip(&seg.segments) {
        let kinds: Vec<bool> = segments.iter().map(|s| s.contact).collect();
        assert_eq!(kinds, vec![false, true, true, true], "{name}");
    }
    // The straight demonstration's edge ends at x = 60 (the floor begins):
    // the split lies within 0.3 s (9 mm) of the sample nearest that point.
    let straight = &demos[5];
    let segments = &seg.segments[5];
    let nearest = (0..straight.samples.len())
        .min_by(|&a, &b| {
            let d = |k: usize| {
                (Vector3::from(straight.samples[k].position_mm) - Vector3::new(60.0, 0.0, 0.0))
                    .norm()
            };
            d(a).total_cmp(&d(b))
        })
        .expect("samples");
    let split = segments[2].start;
    let off_s = (split as f64 - nearest as f64) / RATE_HZ;
    assert!(
        off_s.abs() <= 0.3,
        "split at {split}, edge end at {nearest} ({off_s:+.2} s)"
    );
    // Its second subtask is now the floor: constant f̂_c along −z.
    let floor = &segments[2];
    assert!(floor.force_constant, "{}", floor.describe());
    let f = floor.force_direction.expect("floor force");
    assert!(f.z < -0.99, "{f:?}");
}

#[test]
fn without_the_detectable_pair_a_skipped_state_is_an_error() {
    // Every demonstration straight but one: the reference is the straight
    // pattern (three subtasks), the turning one has a floor state more,
    // which merging cannot absorb (it lasts over a second).
    let mut demos: Vec<Demonstration> = (0..4)
        .map(|i| demonstration(&format!("demo_{i:02}"), 20 + i as u64, true))
        .collect();
    demos.push(demonstration("demo_turning", 98, false));
    let err = segment(&demos, &SegmentationOptions::default()).expect_err("sequences differ");
    assert!(err.to_string().contains("demo_turning"), "{err}");
}
