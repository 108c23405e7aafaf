//! Demonstration sets nobody tuned the analysis to: 20 fresh sets per
//! world, each analysed with all 10 of its demonstrations and with its
//! first 5 (as few as pbdlib's examples bring). Every one must analyse,
//! and what it writes must be in canonical layout (parse then print gives
//! the same bytes) and pass the checks `phd check --robot rv_m1.urdf
//! --target lcm` runs, read back from the file as `phd check` reads it.
//!
//! The seeds are the test's own (1100–1119), apart from those the
//! analysis was tuned on and those its figures are reported on. Sets run
//! on two threads; in the test profile the whole takes about two minutes
//! on two cores.

use phd::pipeline::analyze::{analyze, AnalyzeOptions};
use phd::pipeline::check::{check_file_with, text_problems, LoadedRobot};
use phd::pipeline::demonstrate::write_demonstrations;
use phd::pipeline::files::write_atomically;
use std::path::Path;
use std::sync::Mutex;

const WORLDS: [&str; 4] = ["corner", "lid_on_box", "obstacles2d", "obstacles3d"];
const SEEDS: std::ops::Range<u64> = 1100..1120;
const FEWER: usize = 5;

/// A folder with the world and the first `count` demonstrations of `from`.
fn first_demos(from: &Path, count: usize, to: &Path) -> std::io::Result<()> {
    std::fs::create_dir_all(to)?;
    std::fs::copy(from.join("world.toml"), to.join("world.toml"))?;
    for i in 0..count {
        for ext in ["csv", "truth.json"] {
            let name = format!("demo_{i:02}.{ext}");
            std::fs::copy(from.join(&name), to.join(&name))?;
        }
    }
    Ok(())
}

/// Analyses `dir` and checks what it wrote; the problems found.
fn analyse_and_check(dir: &Path, label: &str, loaded: &LoadedRobot) -> Vec<String> {
    let analyzed = match analyze(&AnalyzeOptions::new(dir.to_path_buf()), false) {
        Ok(a) => a,
        Err(e) => return vec![format!("{label}: does not analyse: {e:#}")],
    };
    let script = dir.join("task.phd");
    if let Err(e) = write_atomically(&script, &analyzed.script) {
        return vec![format!("{label}: {e:#}")];
    }
    let checked = match check_file_with(&script, loaded) {
        Ok(c) => c,
        Err(e) => return vec![format!("{label}: {e:#}")],
    };
    let mut problems = text_problems(label, &checked.source, loaded);
    if !checked.passes() {
        problems.push(format!("{label}: phd check refuses it"));
    }
    problems
}

/// One set: its demonstrations simulated, then analysed whole and cut to
/// [`FEWER`].
fn one_set(world: &str, seed: u64, tmp: &Path, loaded: &LoadedRobot) -> Vec<String> {
    let (w, text) = phd::pipeline::world::resolve(world).expect("a shipped world");
    let all = tmp.join(format!("{world}_{seed}"));
    if let Err(e) = write_demonstrations(&w, &text, 10, seed, &all) {
        return vec![format!("{world} seed {seed}: not simulated: {e:#}")];
    }
    let few = tmp.join(format!("{world}_{seed}_{FEWER}"));
    let mut problems = analyse_and_check(&all, &format!("{world} seed {seed}, 10 demos"), loaded);
    match first_demos(&all, FEWER, &few) {
        Ok(()) => problems.extend(analyse_and_check(
            &few,
            &format!("{world} seed {seed}, {FEWER} demos"),
            loaded,
        )),
        Err(e) => problems.push(format!("{world} seed {seed}: {e}")),
    }
    problems
}

#[test]
fn every_fresh_set_analyses_to_a_canonical_script_that_checks() {
    std::env::set_var("LCM_DEFAULT_URL", "memq://");
    let tmp = tempfile::tempdir().expect("tempdir");
    let loaded = LoadedRobot::shipped_rv_m1();
    let jobs: Mutex<Vec<(&str, u64)>> = Mutex::new(
        WORLDS
            .iter()
            .flat_map(|w| SEEDS.map(move |s| (*w, s)))
            .collect(),
    );
    let problems = Mutex::new(Vec::new());
    std::thread::scope(|scope| {
        for _ in 0..2 {
            scope.spawn(|| loop {
                let Some((world, seed)) = jobs.lock().expect("jobs").pop() else {
                    break;
                };
                let found = one_set(world, seed, tmp.path(), &loaded);
                problems.lock().expect("problems").extend(found);
            });
        }
    });
    let mut problems = problems.into_inner().expect("problems");
    problems.sort();
    assert!(
        problems.is_empty(),
        "{} of {} analyses fail:\n{}",
        problems.len(),
        2 * WORLDS.len() * SEEDS.count(),
        problems.join("\n")
    );
}
