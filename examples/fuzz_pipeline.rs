//! The long fuzz run of phd::fuzz: `cargo run --release --example
//! fuzz_pipeline -- CASES [SEED]` (SEED default 70000). Prints progress
//! every 10 000 cases, then cases/s, the slowest case, the peak memory and
//! every failure; writes each failing script to target/fuzz-failures/.
//! Under a memory limit: `cargo build --release --example fuzz_pipeline &&
//! (ulimit -v 2000000; target/release/examples/fuzz_pipeline 1000000)`.

use phd::fuzz::{peak_memory_bytes, seed_scripts, Harness};
use std::path::Path;

fn main() {
    let mut args = std::env::args().skip(1);
    let cases: u64 = args.next().and_then(|a| a.parse().ok()).unwrap_or(100_000);
    let seed: u64 = args.next().and_then(|a| a.parse().ok()).unwrap_or(70_000);
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let urdf = std::fs::read_to_string(root.join("targets/robots/rv_m1.urdf")).expect("urdf");
    let harness = Harness::new(&urdf, seed_scripts(root).expect("seed scripts"));
    // A panic is a finding, reported below: keep the default hook quiet.
    std::panic::set_hook(Box::new(|_| {}));
    let report = harness.run(seed, cases, |r| {
        eprintln!(
            "{} cases, {:.0}/s, {} failures, slowest {:.3} s",
            r.cases,
            r.cases_per_s(),
            r.failures.len(),
            r.slowest_case_s
        )
    });
    println!(
        "{} cases (seed {seed}) in {:.1} s: {:.0} cases/s; slowest {:.3} s (case {}); peak memory {} MiB; reached {:?}; {} failures",
        report.cases,
        report.elapsed_s,
        report.cases_per_s(),
        report.slowest_case_s,
        report.slowest_case,
        peak_memory_bytes() >> 20,
        report.reached,
        report.failures.len()
    );
    let dir = root.join("target/fuzz-failures");
    for f in &report.failures {
        println!("case {}: {}", f.case, f.what);
        let _ = std::fs::create_dir_all(&dir);
        let _ = std::fs::write(dir.join(format!("case-{seed}-{}.phd", f.case)), &f.text);
    }
}
