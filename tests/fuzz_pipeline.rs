//! The fuzz harness (phd::fuzz) at CI size, each family under a 2 GB
//! address-space limit (`ulimit -v`, the test runs itself again under it)
//! and the harness's 10 s hang watchdog: mutated scripts through check
//! (RV-M1 model, both targets), the Movemaster build and its emulator, diff
//! and fmt; mutated URDFs through check and build; mutated demonstration
//! sets through analyze, whose script must pass its own checks. No panic,
//! no broken invariant, bounded time and memory. The long run is
//! examples/fuzz_pipeline.rs.

use phd::fuzz::csv::DemoSets;
use phd::fuzz::urdf::Urdfs;
use phd::fuzz::{
    address_space_limit_bytes, files_in, peak_memory_bytes, run, seed_scripts, Family, Harness,
    Input, Limits, Report,
};
use std::path::Path;
use std::time::Duration;

const LIMIT_KB: u64 = 2_000_000;

fn root() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
}

/// False in the test as cargo runs it: it runs itself again under the
/// memory limit, and passes when that run passes. True in that run.
fn under_memory_limit(test: &str) -> bool {
    if std::env::var_os("PHD_FUZZ_LIMITED").is_some() {
        let limit = address_space_limit_bytes().expect("an address-space limit");
        assert!(limit <= LIMIT_KB * 1024, "{limit}");
        return true;
    }
    let exe = std::env::current_exe().expect("test binary");
    let out = std::process::Command::new("sh")
        .arg("-c")
        .arg(format!("ulimit -v {LIMIT_KB} && exec \"$0\" \"$@\""))
        .arg(exe)
        .args([test, "--exact", "--nocapture", "--test-threads=1"])
        .env("PHD_FUZZ_LIMITED", "1")
        .output()
        .expect("sh");
    eprintln!("{}", String::from_utf8_lossy(&out.stderr));
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stdout)
    );
    false
}

fn on_hang(case: u64, input: &Input) {
    eprintln!(
        "case {case} runs past 10 s of processor time: {:?}",
        input.iter().map(|f| &f.0).collect::<Vec<_>>()
    );
}

/// `cases` cases of campaign seed 1000 (the tuning range), checked.
fn campaign(family: &dyn Family, cases: u64) -> Report {
    let limits = Limits {
        hang: Duration::from_secs(10),
        on_hang: &on_hang,
        progress_every: u64::MAX,
    };
    let report = run(family, 1000, 0..cases, &limits, |_| {});
    eprintln!(
        "{}: {} cases in {:.1} s ({:.0}/s), slowest {:.3} s (case {}; processor {:.2} s), reached {:?}, peak {} MiB",
        report.family,
        report.cases,
        report.elapsed_s,
        report.cases_per_s(),
        report.slowest_case_s,
        report.slowest_case,
        report.slowest_cpu_s,
        report.reached,
        peak_memory_bytes() >> 20
    );
    for f in report.failures.iter().take(3) {
        eprintln!("case {}: {}\n{:?}", f.case, f.what, f.input.first());
    }
    assert!(
        report.failures.is_empty(),
        "{} failures",
        report.failures.len()
    );
    assert!(report.slowest_cpu_s < 10.0);
    assert!(peak_memory_bytes() < 2 << 30);
    report
}

#[test]
fn mutated_scripts_break_no_stage() {
    if !under_memory_limit("mutated_scripts_break_no_stage") {
        return;
    }
    let urdf = std::fs::read_to_string(root().join("targets/robots/rv_m1.urdf")).expect("urdf");
    let harness = Harness::new(&urdf, seed_scripts(root()).expect("seed scripts"));
    let report = campaign(&harness, 300);
    // The mutations reach past the parser, not only its error paths.
    assert!(report.reached("parsed clean") > 30, "{:?}", report.reached);
    assert!(report.reached("built") > 10, "{:?}", report.reached);
}

fn urdfs() -> Urdfs {
    let texts: Vec<String> = files_in(&root().join("targets/robots"), "urdf")
        .expect("robots")
        .iter()
        .map(|p| std::fs::read_to_string(p).expect("urdf"))
        .collect();
    let mut scripts = files_in(&root().join("examples/tasks"), "phd").expect("tasks");
    scripts.extend(files_in(&root().join("tests/arm"), "phd").expect("arm scripts"));
    let scripts = scripts
        .iter()
        .map(|p| std::fs::read_to_string(p).expect("script"))
        .collect();
    Urdfs::new(&texts, scripts)
}

#[test]
fn mutated_urdfs_break_no_stage() {
    if !under_memory_limit("mutated_urdfs_break_no_stage") {
        return;
    }
    let urdfs = urdfs();
    // Every shipped URDF is a seed (each loads as it is).
    assert_eq!(urdfs.seeds(), 7);
    let report = campaign(&urdfs, 100);
    assert!(report.reached("model loaded") > 20, "{:?}", report.reached);
    assert!(report.reached("checked clean") > 5, "{:?}", report.reached);
}

#[test]
fn mutated_demonstration_sets_break_no_stage() {
    if !under_memory_limit("mutated_demonstration_sets_break_no_stage") {
        return;
    }
    let sets = DemoSets::read_sets(&root().join("examples/demos")).expect("demo sets");
    let dir = tempfile::tempdir().expect("tempdir");
    let report = campaign(&DemoSets::new(sets, dir.path()), 24);
    // Some mutated sets still analyse, others are refused.
    assert!(report.reached("analysed") > 2, "{:?}", report.reached);
    assert!(report.reached("refused") > 2, "{:?}", report.reached);
}
