//! `phd fmt` and `phd check` as a user runs them.

use std::process::Command;

fn phd() -> Command {
    Command::new(env!("CARGO_BIN_EXE_phd"))
}

const MESSY: &str = "task t {\n    robot rv_m1   // the arm\n  guarded a { move along [0, 0, -1.00]\n speed 20 mm/s }\n}\n";
const TIDY: &str = "task t {\n  robot rv_m1 // the arm\n\n  guarded a {\n    move along [0, 0, -1]\n    speed 20 mm/s\n  }\n}\n";

#[test]
fn fmt_check_reports_a_diff_and_changes_nothing() {
    let dir = tempfile::tempdir().expect("tempdir");
    let file = dir.path().join("t.phd");
    std::fs::write(&file, MESSY).expect("write");
    let out = phd()
        .args(["fmt", "--check"])
        .arg(&file)
        .output()
        .expect("run phd");
    assert_eq!(out.status.code(), Some(1));
    let diff = String::from_utf8_lossy(&out.stdout);
    assert!(
        diff.contains("-    robot rv_m1   // the arm")
            && diff.contains("+  robot rv_m1 // the arm"),
        "{diff}"
    );
    assert_eq!(std::fs::read_to_string(&file).expect("read"), MESSY);
}

#[test]
fn fmt_rewrites_in_place_and_is_then_clean() {
    let dir = tempfile::tempdir().expect("tempdir");
    let file = dir.path().join("t.phd");
    std::fs::write(&file, MESSY).expect("write");
    assert!(phd().arg("fmt").arg(&file).status().expect("run").success());
    assert_eq!(std::fs::read_to_string(&file).expect("read"), TIDY);
    assert_eq!(
        phd()
            .args(["fmt", "--check"])
            .arg(&file)
            .status()
            .expect("run")
            .code(),
        Some(0)
    );
    // Nothing else was left in the folder (the rewrite is by rename).
    assert_eq!(std::fs::read_dir(dir.path()).expect("dir").count(), 1);
}

#[test]
fn fmt_refuses_a_file_with_syntax_errors_and_leaves_it() {
    let dir = tempfile::tempdir().expect("tempdir");
    let file = dir.path().join("bad.phd");
    std::fs::write(&file, "task t {\n  guarded a { speed 20 mm/s;\n}\n").expect("write");
    let out = phd().arg("fmt").arg(&file).output().expect("run");
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("[E0003]") && err.contains("bad.phd:2:"),
        "{err}"
    );
    assert_eq!(
        std::fs::read_to_string(&file).expect("read"),
        "task t {\n  guarded a { speed 20 mm/s;\n}\n"
    );
}

#[test]
fn check_names_the_file_line_and_code() {
    let dir = tempfile::tempdir().expect("tempdir");
    let file = dir.path().join("units.phd");
    std::fs::write(
        &file,
        "task t {\n  guarded a {\n    move along z\n    speed 20 mm\n  }\n}\n",
    )
    .expect("write");
    let out = phd().arg("check").arg(&file).output().expect("run");
    assert_eq!(out.status.code(), Some(1));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("[E0203]") && err.contains("units.phd:4:14"),
        "{err}"
    );
    assert!(err.contains("Help:"), "{err}");
}

#[test]
fn explain_gives_the_code_table_entry() {
    let out = phd().args(["explain", "e0302"]).output().expect("run");
    assert!(out.status.success());
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(text.starts_with("E0302: empty stiffness range"), "{text}");
    assert_eq!(
        phd()
            .args(["explain", "E9999"])
            .status()
            .expect("run")
            .code(),
        Some(2)
    );
}

#[test]
fn explain_knows_the_movemaster_codes_and_the_retired_ones() {
    let explain = |args: &[&str]| {
        let out = phd().arg("explain").args(args).output().expect("run");
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
        String::from_utf8_lossy(&out.stdout).into_owned()
    };
    assert!(explain(&["M0003"]).starts_with("M0003: passive wrist stiffness"));
    // Merged into E0405 (a script for another robot): the answer says so.
    let retired = explain(&["M0001"]);
    assert!(retired.starts_with("M0001: retired"), "{retired}");
    assert!(
        retired.contains("\nE0405: script written for another robot"),
        "{retired}"
    );
    let list = explain(&[]);
    assert!(list.lines().any(|l| l.starts_with("M0010  ")), "{list}");
    assert!(
        list.lines().any(|l| l.starts_with("M0011  now E0401")),
        "{list}"
    );
}

/// phd-demo's file errors, phd-record's recording errors and the pipeline's D0017 are in the one table: every code it reports
/// has an entry `phd explain` prints, and the table has no D code it lacks.
#[test]
fn explain_knows_every_demonstration_file_code() {
    let ids: Vec<&str> = phd_demo::ErrorCode::ALL
        .iter()
        .map(|c| c.code())
        .chain(phd_record::RecordCode::ALL.iter().map(|c| c.code()))
        // The pipeline's own: a missing ground-truth sidecar.
        .chain(["D0017"])
        .collect();
    let table: Vec<&str> = phd_compiler::diagnostics::CODES
        .iter()
        .map(|c| c.id)
        .filter(|id| id.starts_with('D'))
        .collect();
    assert_eq!(ids, table);
    let out = phd().args(["explain", "D0009"]).output().expect("run");
    assert!(out.status.success());
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(
        text.starts_with("D0009: demonstration file: bad metadata"),
        "{text}"
    );
}
