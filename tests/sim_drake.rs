//! `phd sim --engine drake`: the Monte Carlo on the Drake peer
//! (runtime/peers/drake_iiwa.py, one peer per trial in lock-step over a
//! pipe), one trial of a generated lid_on_box script and its replay
//! baseline. Checked against Drake's own measurements of the same run: the
//! runtime's goal distance (forward kinematics of the measured joints)
//! against Drake's plant state, and the sensor-rate constraint force the
//! success is judged by (the wrench the driver estimates from
//! `joint_torque_external`) against Drake's ContactResults on the tool,
//! which bound it from above. A copy of the script whose f_max evidence is
//! below what the run presses with must fail the same trial. The report is
//! `phd sim`'s: `phd report` draws it.
//!
//! Needs the Drake venv (runtime/peers/setup_drake.sh; scripts/bootstrap
//! runs it); skipped, saying so, without it. No network: the peer talks
//! over its standard input and output.

use std::path::{Path, PathBuf};
use std::process::Command;
use std::sync::OnceLock;

use phd_eval::{Method, SimReport, TrialRecord};

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn drake_venv() -> bool {
    let python = root().join("target/drake-venv/bin/python");
    if !python.exists() {
        eprintln!(
            "SKIPPED: no Drake venv at {}; run runtime/peers/setup_drake.sh (scripts/bootstrap does)",
            python.display()
        );
    }
    python.exists()
}

fn phd(args: &[&str]) -> std::process::Output {
    let out = Command::new(env!("CARGO_BIN_EXE_phd"))
        .args(args)
        .env("LCM_DEFAULT_URL", "memq://")
        .output()
        .expect("phd runs");
    assert!(
        out.status.success(),
        "phd {args:?}: {}{}",
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
    out
}

/// An artefact folder (demos/, task.phd) of lid_on_box analysed for the
/// peer's iiwa model, shared by the tests.
fn folder() -> &'static Path {
    static DIR: OnceLock<tempfile::TempDir> = OnceLock::new();
    DIR.get_or_init(|| {
        let dir = tempfile::tempdir().expect("tempdir");
        let s = |p: PathBuf| p.display().to_string();
        let demos = s(dir.path().join("demos"));
        phd(&[
            "demonstrate",
            "--world",
            "lid_on_box",
            "--count",
            "10",
            "--seed",
            "1000",
            "--out",
            &demos,
        ]);
        let urdf = s(root().join("runtime/peers/models/kuka_iiwa_primitive.urdf"));
        let script = s(dir.path().join("task.phd"));
        phd(&["analyze", &demos, "--robot", &urdf, "-o", &script]);
        dir
    })
    .path()
}

/// `phd sim --engine drake` of `script` (trial seed 1000), its report.
fn drake_sim(script: &Path, json: &Path, baseline: bool) -> SimReport {
    let demos = folder().join("demos").display().to_string();
    let (script, json_arg) = (script.display().to_string(), json.display().to_string());
    let mut args = vec![
        "sim",
        &script,
        "--world",
        "lid_on_box",
        "--engine",
        "drake",
        "--trials",
        "1",
        "--seed",
        "1000",
        "--demos",
        &demos,
        "--json",
        &json_arg,
    ];
    if baseline {
        args.extend(["--baseline", "replay"]);
    }
    let out = phd(&args);
    eprintln!("{}", String::from_utf8_lossy(&out.stdout));
    let text = std::fs::read_to_string(json).expect("the report");
    SimReport::from_json(&text, &json_arg).expect("a phd sim report")
}

fn trial(report: &SimReport, method: Method) -> &TrialRecord {
    &report.method(method).expect("the method ran").trials[0]
}

#[test]
fn a_drake_trial_is_judged_on_the_drivers_states_and_agrees_with_drake() {
    if !drake_venv() {
        return;
    }
    let dir = folder();
    let report = drake_sim(&dir.join("task.phd"), &dir.join("sim.json"), true);
    assert!(report
        .engine
        .as_deref()
        .unwrap_or("")
        .contains("drake iiwa"));
    let task = trial(&report, Method::Task);
    let replay = trial(&report, Method::Replay);
    assert_eq!(task.misalignment, replay.misalignment, "the same workpiece");
    assert_eq!(task.outcome, "done", "{task:?}");
    for t in [task, replay] {
        let engine = t.engine.as_ref().expect("Drake's own figures");
        // The script does not let go before the end, so the part ends at
        // the tool: FK of the measured joints against Drake's plant state.
        assert!(
            (t.goal_error_mm - engine.goal_error_mm).abs() < 0.5,
            "{}: runtime {} mm, Drake {} mm",
            t.outcome,
            t.goal_error_mm,
            engine.goal_error_mm
        );
        // The estimate (10 ms filter, sensor-rate samples, 5-sample mean)
        // never exceeds the true peak by more than the wrench estimate's
        // 5 % or 0.3 N.
        let bound = engine.peak_contact_force_n * 1.05 + 0.3;
        assert!(t.peak_force_n <= bound, "{t:?}");
        assert!(t.peak_constraint_force_n <= bound, "{t:?}");
        assert!(engine.steps as f64 >= t.cycles as f64 - 1.0, "{t:?}");
    }
    assert!(
        task.peak_constraint_force_n > 3.0,
        "the task presses: {task:?}"
    );
    let f_max = report.f_max_n.expect("f_max evidence");
    assert_eq!(
        task.success,
        task.goal_error_mm <= report.goal_tolerance_mm && task.peak_constraint_force_n <= f_max
    );
    let html = dir.join("report.html").display().to_string();
    phd(&["report", &dir.display().to_string(), "--out", &html]);
}

/// The same trial under f_max evidence of 1 N: the same run (lock-step is
/// deterministic), judged a failure by the force criterion.
#[test]
fn a_script_whose_f_max_is_too_low_fails_on_drake() {
    if !drake_venv() {
        return;
    }
    let dir = folder();
    let text = std::fs::read_to_string(dir.join("task.phd")).expect("script");
    let mut lowered = String::new();
    for line in text.lines() {
        match line.trim_start().strip_prefix("f_max ") {
            Some(_) => lowered.push_str(&line.replace(line.trim_start(), "f_max 1 N,")),
            None => lowered.push_str(line),
        }
        lowered.push('\n');
    }
    assert_ne!(lowered, text, "the script has f_max evidence");
    let script = dir.join("low_f_max.phd");
    std::fs::write(&script, lowered).expect("write");
    let report = drake_sim(&script, &dir.join("low.json"), false);
    assert_eq!(report.f_max_n, Some(1.0));
    let task = trial(&report, Method::Task);
    assert_eq!(task.outcome, "done", "{task:?}");
    assert!(!task.success, "{task:?}");
}
