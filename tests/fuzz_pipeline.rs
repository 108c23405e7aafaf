//! The fuzz harness (phd::fuzz) at CI size: mutated scripts through check
//! (RV-M1 model, both targets), the Movemaster build and its emulator, diff
//! and fmt, with no panic, no broken invariant, no case near a hang (10 s)
//! and bounded memory. The long run is
//! `cargo run --release --example fuzz_pipeline -- 1000000`.

#[allow(unused_imports)] // the long-run example includes this file for `seeds` only
use phd::fuzz::{peak_memory_bytes, Harness};
use std::path::Path;

/// The scripts mutations start from: the examples, the arm scripts and
/// every checker case file.
pub fn seeds(root: &Path) -> Vec<String> {
    let mut files = Vec::new();
    for dir in ["examples/tasks", "tests/arm", "compiler/tests/cases/check"] {
        let mut found: Vec<_> = std::fs::read_dir(root.join(dir))
            .expect("seed folder")
            .filter_map(Result::ok)
            .map(|e| e.path())
            .filter(|p| p.extension().is_some_and(|e| e == "phd"))
            .collect();
        found.sort();
        files.extend(found);
    }
    files
        .iter()
        .map(|p| std::fs::read_to_string(p).expect("seed"))
        .collect()
}

#[test]
fn mutated_scripts_break_no_stage() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let urdf = std::fs::read_to_string(root.join("targets/robots/rv_m1.urdf")).expect("urdf");
    let harness = Harness::new(&urdf, seeds(root));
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
