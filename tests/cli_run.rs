//! `phd run` as a process: every signal that ends it (SIGINT, SIGTERM,
//! SIGHUP) is a safe stop whose final status is in the `--record`ed log,
//! over many runs; out-of-range rates are refused by the argument parser.
//! No robot answers (memq:// is in-process), so the run waits in its
//! startup grace when the signal comes.

use std::io::{BufRead, BufReader};
use std::process::{Command, Stdio};

use phd_runtime::bus::LogReader;
use phd_runtime::messages::{channels, Message, TaskState, TaskStatus};

fn phd() -> Command {
    let mut c = Command::new(env!("CARGO_BIN_EXE_phd"));
    c.env("LCM_DEFAULT_URL", "memq://");
    c
}

fn root(path: &str) -> String {
    format!("{}/{path}", env!("CARGO_MANIFEST_DIR"))
}

fn run_args(log: &std::path::Path) -> Vec<String> {
    vec![
        "run".into(),
        root("examples/tasks/corner.phd"),
        "--robot".into(),
        root("targets/robots/rv_m1.urdf"),
        "--lcm".into(),
        "memq://".into(),
        "--record".into(),
        log.display().to_string(),
    ]
}

#[test]
fn every_signal_is_a_safe_stop_with_the_final_status_recorded() {
    let dir = tempfile::tempdir().expect("tempdir");
    let signals = ["TERM", "HUP", "INT"];
    let runs = 12;
    for i in 0..runs {
        let signal = signals[i % signals.len()];
        let log = dir.path().join(format!("run_{i}.lcmlog"));
        let mut child = phd()
            .args(run_args(&log))
            .stderr(Stdio::piped())
            .spawn()
            .expect("phd run starts");
        // The handler is installed before the run announces itself.
        let mut stderr = BufReader::new(child.stderr.take().expect("stderr"));
        let mut text = String::new();
        while !text.contains("running task") {
            let mut line = String::new();
            if stderr.read_line(&mut line).expect("stderr") == 0 {
                break;
            }
            text.push_str(&line);
        }
        let kill = Command::new("kill")
            .arg(format!("-{signal}"))
            .arg(child.id().to_string())
            .status()
            .expect("kill");
        assert!(kill.success());
        let mut rest = String::new();
        std::io::Read::read_to_string(&mut stderr, &mut rest).expect("stderr");
        text.push_str(&rest);
        let status = child.wait().expect("phd run ends");
        assert_eq!(status.code(), Some(1), "SIG{signal}, run {i}: {text}");
        assert!(text.contains("safe stop: interrupted"), "{text}");
        let last = LogReader::open(&log)
            .expect("log")
            .filter(|e| e.channel == channels::TASK_STATUS)
            .last()
            .and_then(|e| TaskStatus::decode(&e.data).ok())
            .unwrap_or_else(|| panic!("SIG{signal}, run {i}: no status recorded"));
        assert_eq!(last.state, TaskState::SafeStop, "run {i}");
        assert!(last.reason.contains("interrupted"), "{}", last.reason);
    }
}

#[test]
fn control_rates_outside_1_hz_to_10_khz_are_refused() {
    let dir = tempfile::tempdir().expect("tempdir");
    for rate in ["1e9", "1e-9", "0", "nan", "inf"] {
        let out = phd()
            .args(run_args(&dir.path().join("never.lcmlog")))
            .args(["--rate-hz", rate])
            .output()
            .expect("phd run");
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "--rate-hz {rate}: {err}");
        assert!(err.contains("--rate-hz"), "{err}");
    }
    let out = phd()
        .args(run_args(&dir.path().join("never.lcmlog")))
        .args(["--workspace-mm", "0,0,0,-1,1,1"])
        .output()
        .expect("phd run");
    // An error (exit 2), before any bus is opened.
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("min < max"));
}
