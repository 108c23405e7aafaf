//! `phd check --target movemaster` runs every check `phd build --target
//! movemaster` runs: on every example (examples/tasks), every compiler case
//! (compiler/tests/cases/**) and every target case (targets/tests/cases/**),
//! with the same URDF and profile, check reports errors exactly when build
//! refuses the file, and both print the same codes in the same order.

#[path = "../targets/tests/common/tweaks.rs"]
mod tweaks;

use std::path::{Path, PathBuf};
use std::process::Command;

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn scripts_under(dir: &Path, out: &mut Vec<PathBuf>) {
    for entry in std::fs::read_dir(dir).unwrap_or_else(|e| panic!("{}: {e}", dir.display())) {
        let path = entry.expect("entry").path();
        if path.is_dir() {
            scripts_under(&path, out);
        } else if path.extension().is_some_and(|e| e == "phd") {
            out.push(path);
        }
    }
}

/// What one command said: whether it succeeded and the codes it printed.
#[derive(Debug, PartialEq)]
struct Outcome {
    ok: bool,
    codes: Vec<String>,
}

fn codes(stderr: &str) -> Vec<String> {
    stderr
        .lines()
        .filter_map(|l| {
            let rest = l
                .strip_prefix("Error: [")
                .or_else(|| l.strip_prefix("Warning: ["))?;
            rest.split(']').next().map(str::to_string)
        })
        .collect()
}

fn run(args: &[&std::ffi::OsStr]) -> (Outcome, String) {
    let o = Command::new(env!("CARGO_BIN_EXE_phd"))
        .args(args)
        .output()
        .expect("run phd");
    let stderr = String::from_utf8_lossy(&o.stderr).into_owned();
    let outcome = Outcome {
        ok: o.status.success(),
        codes: codes(&stderr),
    };
    (outcome, stderr)
}

/// Checks and builds one script; panics when they disagree.
fn agree(script: &Path, tmp: &Path, n: usize) -> Outcome {
    let text = std::fs::read_to_string(script).expect("script");
    let own = script.with_extension("urdf");
    let urdf = if own.exists() {
        own
    } else {
        root().join("targets/robots/rv_m1.urdf")
    };
    let mut common: Vec<std::ffi::OsString> = vec![
        script.into(),
        "--robot".into(),
        urdf.into(),
        "--target".into(),
        "movemaster".into(),
    ];
    if tweaks::has_tweaks(&text) {
        let base =
            std::fs::read_to_string(root().join("targets/profiles/rv_m1.toml")).expect("profile");
        let profile = tmp.join(format!("profile{n}.toml"));
        std::fs::write(&profile, tweaks::tweaked_profile(&base, &text)).expect("write profile");
        common.extend(["--profile".into(), profile.into()]);
    }
    let out = tmp.join(format!("out{n}.mvm"));
    let with = |cmd: &str, extra: &[std::ffi::OsString]| {
        let mut args: Vec<&std::ffi::OsStr> = vec![cmd.as_ref()];
        args.extend(common.iter().map(|a| a.as_os_str()));
        args.extend(extra.iter().map(|a| a.as_os_str()));
        run(&args)
    };
    let (check, check_err) = with("check", &[]);
    let (build, build_err) = with("build", &["-o".into(), out.clone().into()]);
    let name = script.strip_prefix(root()).unwrap_or(script).display();
    assert_eq!(
        check, build,
        "{name}: check and build disagree\n--- check:\n{check_err}\n--- build:\n{build_err}"
    );
    assert_eq!(build.ok, out.is_file(), "{name}: {build_err}");
    // The source map beside it, with the program's name and `.map`.
    let map = tmp.join(format!("out{n}.mvm.map"));
    assert_eq!(build.ok, map.is_file(), "{name}: source map");
    assert!(
        build.ok || !build.codes.is_empty(),
        "{name}: refused without a diagnostic: {build_err}"
    );
    build
}

#[test]
fn check_passes_exactly_when_build_builds_with_the_same_codes() {
    let mut examples = Vec::new();
    scripts_under(&root().join("examples/tasks"), &mut examples);
    let mut compiler = Vec::new();
    scripts_under(&root().join("compiler/tests/cases"), &mut compiler);
    let mut targets = Vec::new();
    scripts_under(&root().join("targets/tests/cases"), &mut targets);
    // Not vacuous: the folders hold what their harnesses say.
    assert!(examples.len() >= 4 && compiler.len() >= 30 && targets.len() >= 11);
    let all: Vec<PathBuf> = examples
        .iter()
        .chain(&compiler)
        .chain(&targets)
        .cloned()
        .collect();
    let tmp = tempfile::tempdir().expect("tempdir");
    let outcomes: Vec<(PathBuf, Outcome)> = std::thread::scope(|s| {
        let chunks: Vec<_> = all
            .chunks(all.len().div_ceil(2))
            .enumerate()
            .map(|(c, chunk)| {
                let tmp = tmp.path();
                s.spawn(move || {
                    chunk
                        .iter()
                        .enumerate()
                        .map(|(i, p)| (p.clone(), agree(p, tmp, c * 1000 + i)))
                        .collect::<Vec<_>>()
                })
            })
            .collect();
        chunks
            .into_iter()
            .flat_map(|h| h.join().expect("no disagreement"))
            .collect()
    });
    let outcome = |name: &str| {
        outcomes
            .iter()
            .find(|(p, _)| p.ends_with(name))
            .map(|(_, o)| o)
            .unwrap_or_else(|| panic!("{name} not run"))
    };
    // targets/README.md: the RV-M1 builds these examples; corner's
    // stiffness bounds exclude its 1.5 N/mm wrist (M0003).
    for doable in ["lid_on_box.phd", "obstacles2d.phd", "obstacles3d.phd"] {
        assert!(outcome(doable).ok, "{doable}");
    }
    let corner = outcome("examples/tasks/corner.phd");
    assert!(
        !corner.ok && corner.codes.iter().any(|c| c == "M0003"),
        "{corner:?}"
    );
    // Every target case is a bad script named after its code.
    for case in &targets {
        let o = &outcomes.iter().find(|(p, _)| p == case).expect("run").1;
        let stem = case
            .file_stem()
            .and_then(|s| s.to_str())
            .unwrap_or_default();
        let code = stem.split('-').next().unwrap_or_default();
        assert!(!o.ok && o.codes.iter().any(|c| c == code), "{stem}: {o:?}");
    }
    eprintln!(
        "check and build agree on {} scripts ({} examples, {} compiler cases, {} target cases)",
        all.len(),
        examples.len(),
        compiler.len(),
        targets.len()
    );
}
