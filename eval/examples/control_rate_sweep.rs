//! The cost of a trial and what a coarser simulated control rate changes:
//! per rate (1000, 500, 250 Hz), trials per second and the task's outcomes
//! on the same misalignments. A report, not a test.
//!
//!     SWEEP_TASKS=corner,lid_on_box SWEEP_TRIALS=4 \
//!       cargo run -p phd-eval --release --example control_rate_sweep

use phd_compiler::plan::Plan;
use phd_eval::statistics::Summary;
use phd_eval::{run_trials, task_trial, Cell, Criteria, TrialConfig, TrialRecord};

fn read(path: &str) -> String {
    let path = format!("{}/../{path}", env!("CARGO_MANIFEST_DIR"));
    std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{path}: {e}"))
}

fn lower(src: &str) -> Plan {
    let parsed = phd_compiler::parse(src);
    phd_compiler::plan::lower(&parsed.file, src).unwrap_or_else(|e| panic!("does not lower: {e}"))
}

fn cell(name: &str) -> Cell {
    Cell::of(phd_sim::worlds::builtin(name).unwrap_or_else(|e| panic!("{e}")))
}

fn evaluate(plan: &Plan, cell: &Cell, trials: usize, rate_hz: f64) -> Vec<TrialRecord> {
    let criteria = Criteria::of(plan, cell);
    let config = TrialConfig { rate_hz, seed: 7 };
    run_trials(
        cell,
        trials,
        config.seed,
        2,
        &|i, m| task_trial(plan, cell, &criteria, &config, i, m),
        &|| {},
    )
}

/// The cost of a trial and what a coarser simulated control rate changes:
/// per rate, trials per second and the task's outcomes on the same
/// misalignments (`-- --ignored --nocapture`, SWEEP_TASKS=corner,... SWEEP_TRIALS=n).
fn main() {
    let tasks: Vec<String> = std::env::var("SWEEP_TASKS")
        .unwrap_or_else(|_| "corner".into())
        .split(',')
        .map(str::to_string)
        .collect();
    let trials: usize = std::env::var("SWEEP_TRIALS")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(4);
    for task in &tasks {
        let plan = lower(&read(&format!("examples/tasks/{task}.phd")));
        let cell = cell(task);
        for rate_hz in [1000.0, 500.0, 250.0] {
            let started = std::time::Instant::now();
            let records = evaluate(&plan, &cell, trials, rate_hz);
            let wall_s = started.elapsed().as_secs_f64();
            let s = Summary::of(&records).expect("records");
            let cycles: u64 = records.iter().map(|r| r.cycles).sum();
            eprintln!(
                "{task} at {rate_hz} Hz: {}/{} ok, peak median {:.2} max {:.2} N, f_c max {:.2} N, time {:.2} s; {:.2} trials/s, {:.1} µs/cycle (2 threads)",
                s.successes,
                s.trials,
                s.peak_force_median_n,
                s.peak_force_max_n,
                s.peak_constraint_force_max_n,
                s.time_median_s,
                trials as f64 / wall_s,
                2.0 * wall_s * 1e6 / cycles as f64
            );
            for r in &records {
                eprintln!(
                    "   {} {} err {:.1} mm, |f| {:.2} N, |f_c| {:.2} N in {}",
                    r.success,
                    r.outcome,
                    r.goal_error_mm,
                    r.peak_force_n,
                    r.peak_constraint_force_n,
                    r.peak_during
                );
            }
        }
    }
}
