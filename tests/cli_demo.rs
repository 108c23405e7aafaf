//! `phd demo` end to end in a temporary folder: every artefact is
//! checked here on its own terms, not by trusting the demo's summary: the
//! script parses, is in canonical layout and passes the checks against the
//! RV-M1 URDF; the Movemaster file is accepted by the emulator's loader; the
//! LCM event log holds the run, and its last task status says done.

use phd_runtime::bus::LogReader;
use phd_runtime::messages::{channels, Message, TaskState, TaskStatus};
use std::path::Path;
use std::process::Command;

fn demo(world: &str, out: &Path, trials: usize) -> (bool, String) {
    let o = Command::new(env!("CARGO_BIN_EXE_phd"))
        .args([
            "demo",
            "--world",
            world,
            "--trials",
            &trials.to_string(),
            "--out",
        ])
        .arg(out)
        .env("LCM_DEFAULT_URL", "memq://")
        .output()
        .expect("run phd demo");
    (
        o.status.success(),
        format!(
            "{}{}",
            String::from_utf8_lossy(&o.stdout),
            String::from_utf8_lossy(&o.stderr)
        ),
    )
}

fn check_script(out: &Path) {
    let text = std::fs::read_to_string(out.join("task.phd")).expect("task.phd");
    let parsed = phd_compiler::parse(&text);
    assert!(parsed.diagnostics.is_empty(), "{:?}", parsed.diagnostics);
    assert_eq!(
        phd_compiler::printer::print(&parsed.file),
        text,
        "not canonical"
    );
    let urdf = std::fs::read_to_string(
        Path::new(env!("CARGO_MANIFEST_DIR")).join("targets/robots/rv_m1.urdf"),
    )
    .expect("urdf");
    let caps = phd_targets::Target::lcm().capabilities();
    let against = phd_compiler::check::Against {
        urdf: Some((&urdf, "rv_m1.urdf", None, None)),
        target: Some(&caps),
    };
    let diagnostics = phd_compiler::check::check_all(&text, &against);
    assert!(
        !phd_compiler::diagnostics::has_errors(&diagnostics),
        "{diagnostics:#?}"
    );
}

/// The task statuses in the log, in order.
fn statuses(log: &Path) -> Vec<TaskStatus> {
    LogReader::open(log)
        .expect("a readable LCM event log")
        .filter(|e| e.channel == channels::TASK_STATUS)
        .map(|e| TaskStatus::decode(&e.data).expect("a task status"))
        .collect()
}

#[test]
fn demo_of_the_2d_obstacle_course_produces_every_artefact() {
    let tmp = tempfile::tempdir().expect("tempdir");
    let out = tmp.path().join("out");
    let (ok, output) = demo("obstacles2d", &out, 5);
    assert!(ok, "{output}");
    assert_eq!(
        std::fs::read_dir(out.join("demos"))
            .expect("demos")
            .filter(|e| e
                .as_ref()
                .is_ok_and(|e| e.path().extension().is_some_and(|x| x == "csv")))
            .count(),
        10
    );
    check_script(&out);
    let mvm = std::fs::read_to_string(out.join("task.mvm")).expect("task.mvm");
    let profile = phd_targets::Profile::rv_m1();
    phd_targets::movemaster::emulator::load(&mvm, &profile, None)
        .unwrap_or_else(|r| panic!("emulator rejects task.mvm: {r:?}"));
    let statuses = statuses(&out.join("run.lcmlog"));
    let last = statuses.last().expect("task statuses in the log");
    assert_eq!(last.state, TaskState::Done, "{last:?}");
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).expect("summary"))
            .expect("json");
    for step in summary["steps"].as_array().expect("steps") {
        assert_eq!(step["status"], "ok", "{step}");
    }
    // The Monte Carlo record: as many trials as asked, per method.
    let sim: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("sim.json")).expect("sim.json"))
            .expect("json");
    let methods = sim["methods"].as_array().expect("methods");
    assert_eq!(methods.len(), 2, "task and replay");
    for m in methods {
        assert_eq!(m["trials"].as_array().expect("trials").len(), 5);
    }
    let html = std::fs::read_to_string(out.join("report.html")).expect("report.html");
    assert!(html.contains("<svg") && html.trim_end().ends_with("</html>"));
}

#[test]
fn demo_of_the_corner_task_analyses_and_checks_six_states() {
    // The default world. Whether its run succeeds is measured by `phd sim`;
    // here: the pipeline runs to the end and writes a checked script with
    // the six contact states of thesis Fig. 4.10.
    let tmp = tempfile::tempdir().expect("tempdir");
    let out = tmp.path().join("out");
    let (_, output) = demo("corner", &out, 2);
    check_script(&out);
    let text = std::fs::read_to_string(out.join("task.phd")).expect("task.phd");
    assert_eq!(text.matches("guarded ").count(), 6, "{output}\n{text}");
    assert!(out.join("run.lcmlog").is_file(), "{output}");
    assert!(!statuses(&out.join("run.lcmlog")).is_empty());
}
