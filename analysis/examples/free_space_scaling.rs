//! Report: where the spatial free-motion analysis spends its time at 2,000 /
//! 20,000 / 200,000 samples per demonstration (10 demonstrations of the
//! benchmark's 3D fixture, seed 11): fit and loops, the whole analysis
//! (thread CPU time), and the number of fitted vertices.
//! `cargo run --release -p phd-analysis --example free_space_scaling [-- SEED]`

#[path = "../tests/free_space_fixtures.rs"]
mod fixtures;

use phd_analysis::free_space::{analyse_spatial, prepare_spatial, FreeMotionConfig};

/// This thread's CPU time, ms (the machine is shared: wall time would
/// count the other processes' share).
fn cpu_ms() -> f64 {
    std::fs::read_to_string("/proc/thread-self/schedstat")
        .ok()
        .and_then(|s| s.split_whitespace().next()?.parse::<f64>().ok())
        .map_or(f64::NAN, |ns| ns * 1e-6)
}

fn main() {
    let seed = std::env::args()
        .nth(1)
        .and_then(|a| a.parse().ok())
        .unwrap_or(11);
    let config = FreeMotionConfig {
        buffer_mm: 2.0,
        ..FreeMotionConfig::default()
    };
    for samples in [2_000usize, 20_000, 200_000] {
        let f = fixtures::fixture_3d(10, samples, seed);
        let t = cpu_ms();
        let prepared = prepare_spatial(&f.demos, &config).expect("prepared");
        let prepare_ms = cpu_ms() - t;
        let t = cpu_ms();
        let analysis = analyse_spatial(&f.demos, &config);
        let total_ms = cpu_ms() - t;
        let fitted: usize = prepared.fitted.iter().map(Vec::len).sum();
        let loop_free: usize = prepared.loop_free.iter().map(Vec::len).sum();
        let length = analysis
            .as_ref()
            .map(|a| a.plan.evidence.path_length_mm)
            .unwrap_or(f64::NAN);
        println!(
            "{samples:>7} samples: fit+loops {prepare_ms:8.1} ms, total {total_ms:8.1} ms, \
             {fitted} fitted vertices, {loop_free} loop-free, {} loops, path {length:.3} mm",
            prepared.loops_removed
        );
    }
}
