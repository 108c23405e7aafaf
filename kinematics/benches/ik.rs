//! Inverse kinematics per point on the RV-M1 (targets/robots/rv_m1.urdf):
//! position-only targets (what a path point of a task script asks), full
//! poses, and an unreachable point (the solver's worst case: every restart).

use std::hint::black_box;

use criterion::{criterion_group, criterion_main, Criterion};
use nalgebra::{Point3, Vector3};
use phd_kinematics::{Chain, IkOptions, IkTarget, RobotModel};

fn rv_m1() -> Chain {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../targets/robots/rv_m1.urdf");
    let text = std::fs::read_to_string(path).expect("targets/robots/rv_m1.urdf");
    RobotModel::from_urdf_str(&text, None, None)
        .expect("rv_m1.urdf loads")
        .with_tool_offset_mm(Vector3::new(0.0, 0.0, 105.0))
}

/// Tool poses of seeded joint vectors within limits (a fixed LCG).
fn poses(chain: &Chain, n: usize) -> Vec<nalgebra::Isometry3<f64>> {
    let mut state = 0x1234_5678_u64;
    let mut unit = move || {
        state = state
            .wrapping_mul(6_364_136_223_846_793_005)
            .wrapping_add(1_442_695_040_888_963_407);
        (state >> 11) as f64 / (1u64 << 53) as f64
    };
    (0..n)
        .map(|_| {
            let q: Vec<f64> = chain
                .joints()
                .iter()
                .map(|j| j.lower + (j.upper - j.lower) * unit())
                .collect();
            chain.tool_pose_mm(&q)
        })
        .collect()
}

fn bench(c: &mut Criterion) {
    let chain = rv_m1();
    let options = IkOptions::default();
    let targets = poses(&chain, 256);
    let mut i = 0;
    c.bench_function("rv_m1 ik position", |b| {
        b.iter(|| {
            i = (i + 1) % targets.len();
            let p = Point3::from(targets[i].translation.vector);
            black_box(chain.inverse_kinematics(&IkTarget::position_mm(p), &options))
        })
    });
    c.bench_function("rv_m1 ik pose", |b| {
        b.iter(|| {
            i = (i + 1) % targets.len();
            black_box(chain.inverse_kinematics(&IkTarget::pose_mm(&targets[i]), &options))
        })
    });
    let far = IkTarget::position_mm(Point3::new(0.0, 900.0, 300.0));
    c.bench_function("rv_m1 ik beyond reach", |b| {
        b.iter(|| black_box(chain.inverse_kinematics(&far, &options)))
    });
    // Behind the robot (waist 170°, limit 150°): every restart runs.
    let q: Vec<f64> = [170.0f64, 30.0, -60.0, -60.0, 0.0]
        .iter()
        .map(|d| d.to_radians())
        .collect();
    let behind = IkTarget::position_mm(chain.tool_position_mm(&q));
    c.bench_function("rv_m1 ik joint limit", |b| {
        b.iter(|| black_box(chain.inverse_kinematics(&behind, &options)))
    });
    // A 200 mm straight move sampled every 1 mm (201 seeded solves).
    let (from, to) = (
        Point3::new(200.0, -100.0, 150.0),
        Point3::new(300.0, 73.2, 150.0),
    );
    c.bench_function("rv_m1 straight move 200 mm / 1 mm", |b| {
        b.iter(|| black_box(chain.straight_move(from, to, None, 1.0, &options)))
    });
}

criterion_group!(benches, bench);
criterion_main!(benches);
