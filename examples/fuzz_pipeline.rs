//! The long fuzz run of phd::fuzz:
//! `fuzz_pipeline [--family scripts|urdf|csv] [--seed S] [--first N] CASES`
//! (every family by default, CASES each; seed 70000). Prints progress,
//! then per family cases/s, the slowest case, the peak memory and every
//! failure; writes each failing (or hanging) case's files to
//! target/fuzz-failures/FAMILY-SEED-CASE/. Run it under a memory limit:
//! `cargo build --release --example fuzz_pipeline &&
//! (ulimit -v 2000000; target/release/examples/fuzz_pipeline 1000000)`.

use phd::fuzz::csv::DemoSets;
use phd::fuzz::urdf::Urdfs;
use phd::fuzz::{
    address_space_limit_bytes, files_in, peak_memory_bytes, run, seed_scripts, Family, Harness,
    Input, Limits,
};
use std::path::{Path, PathBuf};
use std::time::Duration;

struct Args {
    families: Vec<String>,
    seed: u64,
    first: u64,
    cases: u64,
}

fn args() -> Args {
    let mut a = Args {
        families: Vec::new(),
        seed: 70_000,
        first: 0,
        cases: 100_000,
    };
    let mut it = std::env::args().skip(1);
    while let Some(arg) = it.next() {
        let mut value = || it.next().unwrap_or_default();
        match arg.as_str() {
            "--family" => a.families.push(value()),
            "--seed" => a.seed = value().parse().expect("--seed N"),
            "--first" => a.first = value().parse().expect("--first N"),
            n => a.cases = n.parse().expect("CASES"),
        }
    }
    if a.families.is_empty() {
        a.families = vec!["scripts".into(), "urdf".into(), "csv".into()];
    }
    a
}

fn root() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
}

fn read_all(paths: &[PathBuf]) -> Vec<String> {
    paths
        .iter()
        .map(|p| std::fs::read_to_string(p).expect("seed file"))
        .collect()
}

fn family(name: &str, tmp: &Path) -> Box<dyn Family> {
    match name {
        "scripts" => {
            let urdf = std::fs::read_to_string(root().join("targets/robots/rv_m1.urdf"));
            Box::new(Harness::new(
                &urdf.expect("urdf"),
                seed_scripts(root()).expect("seed scripts"),
            ))
        }
        "urdf" => {
            let urdfs =
                read_all(&files_in(&root().join("targets/robots"), "urdf").expect("robots"));
            let mut scripts = files_in(&root().join("examples/tasks"), "phd").expect("tasks");
            scripts.extend(files_in(&root().join("tests/arm"), "phd").expect("arm"));
            Box::new(Urdfs::new(&urdfs, read_all(&scripts)))
        }
        "csv" => {
            let sets = DemoSets::read_sets(&root().join("examples/demos")).expect("demo sets");
            Box::new(DemoSets::new(sets, tmp))
        }
        other => panic!("no family {other:?} (scripts, urdf, csv)"),
    }
}

fn save(family: &str, seed: u64, case: u64, input: &Input) {
    let dir = root().join(format!("target/fuzz-failures/{family}-{seed}-{case}"));
    let _ = std::fs::create_dir_all(&dir);
    for (name, text) in input {
        let _ = std::fs::write(dir.join(name), text);
    }
}

fn main() {
    let a = args();
    eprintln!(
        "address-space limit: {}",
        address_space_limit_bytes().map_or("none".into(), |b| format!("{} MiB", b >> 20))
    );
    // A panic is a finding, reported below: keep the default hook quiet.
    std::panic::set_hook(Box::new(|_| {}));
    let tmp = tempfile::tempdir().expect("tempdir");
    for name in &a.families {
        let f = family(name, tmp.path());
        let (fam, seed) = (f.name(), a.seed);
        let hang = move |case: u64, input: &Input| {
            println!("{fam} case {case} (seed {seed}): runs past 10 s; files saved");
            save(fam, seed, case, input);
        };
        let limits = Limits {
            hang: Duration::from_secs(10),
            on_hang: &hang,
            progress_every: if fam == "csv" { 100 } else { 10_000 },
        };
        let report = run(&*f, seed, a.first..a.first + a.cases, &limits, |r| {
            eprintln!(
                "{fam}: {} cases, {:.1}/s, {} failures, slowest {:.3} s (case {})",
                r.cases,
                r.cases_per_s(),
                r.failures.len(),
                r.slowest_case_s,
                r.slowest_case
            )
        });
        println!(
            "{fam}: {} cases (seed {seed}, from {}) in {:.1} s: {:.1} cases/s; slowest {:.3} s (case {}; processor {:.2} s); peak memory {} MiB; reached {:?}; {} failures",
            report.cases,
            a.first,
            report.elapsed_s,
            report.cases_per_s(),
            report.slowest_case_s,
            report.slowest_case,
            report.slowest_cpu_s,
            peak_memory_bytes() >> 20,
            report.reached,
            report.failures.len()
        );
        for f in &report.failures {
            println!("{fam} case {}: {}", f.case, f.what);
            save(fam, seed, f.case, &f.input);
        }
    }
}
