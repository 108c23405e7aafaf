//! `phd sim` from the command line: the table, and the JSON report whose
//! numbers are checked against the Wilson interval's closed form and the
//! world (a free-motion course: no workpiece, so no misalignment).

use std::process::Command;

fn phd() -> Command {
    let mut c = Command::new(env!("CARGO_BIN_EXE_phd"));
    c.current_dir(env!("CARGO_MANIFEST_DIR"));
    c
}

#[test]
fn sim_reports_task_and_replay_as_json_and_table() {
    let tmp = tempfile::tempdir().expect("tempdir");
    let json_path = tmp.path().join("sim.json");
    let out = phd()
        .args([
            "sim",
            "examples/tasks/obstacles3d.phd",
            "--world",
            "obstacles3d",
            "--trials",
            "3",
            "--seed",
            "4",
            "--baseline",
            "replay",
            "--demos",
            "examples/demos/obstacles3d",
            "--robot",
            "targets/robots/rv_m1.urdf",
            "--json",
        ])
        .arg(&json_path)
        .output()
        .expect("phd runs");
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(
        out.status.success(),
        "{stdout}{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(
        stdout.contains("task ") && stdout.contains("replay demo_"),
        "{stdout}"
    );
    let text = std::fs::read_to_string(&json_path).expect("the JSON report");
    let report: serde_json::Value = serde_json::from_str(&text).expect("JSON");
    assert_eq!(report["world"], "obstacles3d");
    assert_eq!(report["trials"], 3);
    let methods = report["methods"].as_array().expect("methods");
    assert_eq!(methods.len(), 2);
    let z2 = 1.959_963_984_540_054_f64.powi(2);
    for m in methods {
        let s = &m["summary"];
        assert_eq!(s["successes"], 3, "{m}");
        // 3 of 3: the Wilson interval is [3 / (3 + z²), 1].
        let lo = s["success_ci95"][0].as_f64().expect("a number");
        assert!((lo - 3.0 / (3.0 + z2)).abs() < 1e-9, "{lo}");
        let trials = m["trials"].as_array().expect("trials");
        let seeds: Vec<u64> = trials.iter().filter_map(|t| t["seed"].as_u64()).collect();
        assert_eq!(seeds, [4, 5, 6]);
        for t in trials {
            assert_eq!(t["translation_norm_mm"], 0.0);
            assert!(t["goal_error_mm"].as_f64().expect("a number") <= 15.0);
        }
    }
    assert_eq!(methods[1]["demonstration"]["demonstrations"], 15);
}

#[test]
fn sim_refuses_a_missing_demo_directory_and_a_bad_rate() {
    let out = phd()
        .args([
            "sim",
            "examples/tasks/obstacles3d.phd",
            "--world",
            "obstacles3d",
            "--trials",
            "1",
            "--baseline",
            "replay",
            "--demos",
            "no/such/dir",
        ])
        .output()
        .expect("phd runs");
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("no/such/dir"));
    let out = phd()
        .args([
            "sim",
            "examples/tasks/obstacles3d.phd",
            "--world",
            "obstacles3d",
            "--rate-hz",
            "0",
        ])
        .output()
        .expect("phd runs");
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("--rate-hz"));
}

/// `phd sim` on obstacles2d with its replay baseline, 5 trials, into `json`.
fn sim_run(json: &std::path::Path, shard: Option<&str>) {
    let mut c = phd();
    c.args([
        "sim",
        "examples/tasks/obstacles2d.phd",
        "--world",
        "obstacles2d",
        "--trials",
        "5",
        "--seed",
        "1200",
        "--rate-hz",
        "250",
        "--baseline",
        "replay",
        "--demos",
        "examples/demos/obstacles2d",
        "--json",
    ])
    .arg(json);
    if let Some(s) = shard {
        c.args(["--shard", s]);
    }
    let out = c.output().expect("phd runs");
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
}

fn merge(reports: &[&std::path::Path]) -> std::process::Output {
    phd()
        .arg("sim-merge")
        .args(reports)
        .output()
        .expect("phd runs")
}

#[test]
fn two_sim_shards_merged_are_the_one_run_byte_for_byte() {
    let tmp = tempfile::tempdir().expect("tempdir");
    let [all, a, b] = ["all", "a", "b"].map(|n| tmp.path().join(format!("{n}.json")));
    sim_run(&all, None);
    sim_run(&a, Some("1/2"));
    sim_run(&b, Some("2/2"));
    let out = merge(&[&b, &a]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let one = std::fs::read(&all).expect("one run's report");
    assert!(out.stdout == one, "the merged shards differ from one run");

    // Shard 1/2 holds trials 0, 2 and 4 of both methods, and says so.
    let value: serde_json::Value =
        serde_json::from_slice(&std::fs::read(&a).expect("shard")).expect("json");
    assert_eq!(value["shard"], "1/2");
    assert_eq!(value["trials"], 5);
    for m in value["methods"].as_array().expect("methods") {
        let held: Vec<u64> = m["trials"]
            .as_array()
            .expect("trials")
            .iter()
            .filter_map(|t| t["index"].as_u64())
            .collect();
        assert_eq!(held, [0, 2, 4]);
    }

    // A shard twice would count its trials twice; a missing one would
    // leave them out.
    let twice = merge(&[&a, &a, &b]);
    assert!(!twice.status.success());
    assert!(
        String::from_utf8_lossy(&twice.stderr).contains("counted twice"),
        "{}",
        String::from_utf8_lossy(&twice.stderr)
    );
    let missing = merge(&[&a]);
    assert!(!missing.status.success());
    assert!(
        String::from_utf8_lossy(&missing.stderr).contains("shard 2/2 is missing"),
        "{}",
        String::from_utf8_lossy(&missing.stderr)
    );
}
