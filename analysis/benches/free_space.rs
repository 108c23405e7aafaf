//! End-to-end free-motion analysis, planar (fit, loops, region, buffer,
//! shortest path) and spatial (fit, loops, zones, spine, quadrant method,
//! shorter path, clearance): 10 demonstrations of 2,000 / 20,000 / 200,000
//! samples (the target: 20,000 samples under 0.5 s, cost linear in samples).

#[path = "../tests/free_space_fixtures.rs"]
mod fixtures;

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion};
use phd_analysis::free_space::{plan_free_motion, FreeMotionConfig};

fn end_to_end(c: &mut Criterion) {
    let mut group = c.benchmark_group("free_space_2d");
    group.sample_size(10);
    for samples in [2_000usize, 20_000, 200_000] {
        let f = fixtures::fixture_2d(10, samples, 7, &[2, 5], &[]);
        let config = FreeMotionConfig::default();
        group.bench_with_input(
            BenchmarkId::new("10_demos", samples),
            &f.demos,
            |b, demos| {
                b.iter(|| plan_free_motion(demos, &config).map(|p| p.evidence.path_length_mm))
            },
        );
    }
    group.finish();
    let mut group = c.benchmark_group("free_space_3d");
    group.sample_size(10);
    for samples in [2_000usize, 20_000, 200_000] {
        let f = fixtures::fixture_3d(10, samples, 11);
        let config = FreeMotionConfig {
            buffer_mm: 2.0,
            ..FreeMotionConfig::default()
        };
        group.bench_with_input(
            BenchmarkId::new("10_demos", samples),
            &f.demos,
            |b, demos| {
                b.iter(|| plan_free_motion(demos, &config).map(|p| p.evidence.path_length_mm))
            },
        );
    }
    group.finish();
}

criterion_group!(benches, end_to_end);
criterion_main!(benches);
