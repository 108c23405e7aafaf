//! The fuzz harness (phd::fuzz) at CI size: mutated scripts through check
//! (RV-M1 model, both targets), the Movemaster build and its emulator, diff
//! and fmt, with no panic, no broken invariant, no case near a hang (10 s)
//! and bounded memory. The long run is
//! `cargo run --release --example fuzz_pipeline -- 1000000`.

use phd::fuzz::{peak_memory_bytes, seed_scripts, Harness};
use std::path::Path;

#[test]
fn mutated_scripts_break_no_stage() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let urdf = std::fs::read_to_string(root.join("targets/robots/rv_m1.urdf")).expect("urdf");
    let harness = Harness::new(&urdf, seed_scripts(root).expect("seed scripts"));
    // Campaign seed 1000 (the tuning range); 300 cases run in seconds.
    let report = harness.run(1000, 300, |_| {});
    eprintln!(
        "{} cases in {:.1} s ({:.0}/s), slowest {:.3} s (case {}), reached {:?}, peak {} MiB",
        report.cases,
        report.elapsed_s,
        report.cases_per_s(),
        report.slowest_case_s,
        report.slowest_case,
        report.reached,
        peak_memory_bytes() >> 20
    );
    for f in report.failures.iter().take(3) {
        eprintln!("case {}: {}\n{}", f.case, f.what, f.text);
    }
    assert!(
        report.failures.is_empty(),
        "{} failures",
        report.failures.len()
    );
    assert!(report.slowest_case_s < 10.0);
    assert!(peak_memory_bytes() < 2 << 30);
    // The mutations reach past the parser, not only its error paths.
    assert!(report.reached.parsed_clean > 30, "{:?}", report.reached);
    assert!(report.reached.built > 10, "{:?}", report.reached);
}
