//! Bad scripts for the Movemaster (tests/cases/diagnostics), each named
//! after the code it must get (`<CODE>[-what].phd`; a `// profile:
//! key=value` line adjusts the RV-M1 profile), built as `phd build` builds
//! them: the compiler's checks against the RV-M1 URDF and the profile's
//! capabilities, then the backend. Each is reported with that code alone
//! and a help line; the rendered report is snapshotted beside the script.
//! Every backend code (M00xx) has a case here; the cases named after
//! compiler codes are the backend's reports of them.

mod common;

use phd_compiler::diagnostics::{retired, Code, CODES};
use std::path::PathBuf;

fn cases() -> Vec<PathBuf> {
    let dir = common::root().join("targets/tests/cases/diagnostics");
    let mut files: Vec<PathBuf> = std::fs::read_dir(dir)
        .expect("cases folder")
        .map(|e| e.expect("entry").path())
        .filter(|p| p.extension().is_some_and(|e| e == "phd"))
        .collect();
    files.sort();
    files
}

fn stem(path: &std::path::Path) -> String {
    path.file_stem()
        .and_then(|s| s.to_str())
        .unwrap_or_default()
        .to_string()
}

fn code_of(path: &std::path::Path) -> String {
    stem(path).split('-').next().unwrap_or_default().to_string()
}

#[test]
fn every_backend_code_has_a_case_and_no_case_a_retired_id() {
    let covered: Vec<String> = cases().iter().map(|p| code_of(p)).collect();
    for info in CODES.iter().filter(|c| c.code.is_backend()) {
        assert!(
            covered.iter().any(|c| c == info.id),
            "no tests/cases/diagnostics/{}.phd for `{}`",
            info.id,
            info.title
        );
    }
    for id in &covered {
        assert!(retired(id).is_none(), "a case is named after retired {id}");
        assert!(
            Code::from_id(id).is_some(),
            "a case is named after unknown {id}"
        );
    }
}

#[test]
fn each_bad_script_gets_its_code() {
    for path in cases() {
        let name = format!("{}.phd", stem(&path));
        let text = std::fs::read_to_string(&path).expect("readable case");
        let code = Code::from_id(&code_of(&path)).expect("a known code");
        let toml =
            common::tweaks::tweaked_profile(&common::read("targets/profiles/rv_m1.toml"), &text);
        let profile = phd_targets::Profile::from_toml_str(&toml, &name).expect("tweaked profile");
        let ds = common::build_text(&name, &text, &profile).expect_err(&name);
        // Warnings aside (a case's stiffness has no evidence: E0314).
        assert!(
            ds.iter()
                .filter(|d| d.severity == phd_compiler::diagnostics::Severity::Error)
                .all(|d| d.code == code),
            "{name}: {:?}",
            ds.iter().map(|d| d.code.id()).collect::<Vec<_>>()
        );
        assert!(
            ds.iter().all(|d| d.help.is_some()),
            "{name}: a report without a help line"
        );
        let rendered = common::rendered(&name, &text, &ds);
        insta::assert_snapshot!(stem(&path), format!("{text}\n---\n{rendered}"));
    }
}

/// A warning is not a reason to refuse: `after` on a contact input is
/// E0501 as a warning (the bit is tested from the move's start), and the
/// file is built, with the warning, as `phd check` reports it. (The fuzz
/// run found build refusing this with no error: the lowering counted the
/// warning as a failed subtask.)
#[test]
fn a_warning_alone_does_not_stop_the_build() {
    let text = "task gated {\n  supervise {\n    force < 14 N\n    speed < 120 mm/s\n  }\n\n  \
                guarded land {\n    path [[0, 0, 0], [0, 0, 10], [30, 0, 10]] mm in start buffer 1 mm\n    \
                speed 20 mm/s\n    until force along [0, 0, -1] >= 2.5 N after 40 mm\n  }\n}\n";
    let built = common::built_text("gated.phd", text, &common::profile()).unwrap_or_else(|ds| {
        panic!(
            "refused: {:?}",
            ds.iter().map(|d| d.code.id()).collect::<Vec<_>>()
        )
    });
    let warnings: Vec<_> = built
        .warnings
        .iter()
        .map(|d| (d.code, d.severity))
        .collect();
    assert_eq!(
        warnings,
        [(
            Code::TargetCannotSense,
            phd_compiler::diagnostics::Severity::Warning
        )]
    );
    // The guarded move's bit test is in the file.
    let tests_bit = |l: &str| l.split_whitespace().nth(1) == Some("TB");
    assert!(built.file.lines().any(tests_bit), "{}", built.file);
}
