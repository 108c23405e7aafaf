//! Teaching on Drake's arm, recorded live, through the `phd` binary: the
//! simulated human (phd-sim's model) guides a gravity-compensated iiwa at
//! zero stiffness in Drake (`phd demonstrate --engine drake`, which starts
//! runtime/peers/drake_teacher.py) while `phd record --lcm` records the
//! arm's IIWA_STATUS and SCHUNK_WSG_STATUS (four demonstrations: the fewest of which
//! phd-sim's lid_on_box sets also analyse for the iiwa); three processes over udpm in a
//! network namespace the test creates and deletes. The recording must
//! analyse (`phd analyze --robot` the iiwa's URDF) into a script that
//! `phd check` passes against the same URDF, with lid_on_box's four
//! contact states in every demonstration and ≥ 95 % of its subtask
//! boundaries within 50 ms of the human model's own state changes: where
//! the contact of each change of its `.truth.json` labels began or ended
//! (its per-sample contact count, Drake's contacts as the hand felt them;
//! phd::pipeline::taught), tied to the recording by the arm's clock. The
//! truth is logged by the human's side, the recording made from the arm's
//! torques by forward kinematics and (Jᵀ)⁺: independent paths.
//!
//! Seeds: 1100 (the CI range). Needs root (the namespace) and the Drake
//! venv; skipped, saying so, without the venv.

#[path = "../runtime/tests/peer_support/netns.rs"]
mod netns;

use std::path::{Path, PathBuf};
use std::process::Stdio;

use phd::pipeline::taught::{boundaries, read_summary, share_within};

const URL: &str = "udpm://239.255.76.73:7673?ttl=0";
const COUNT: &str = "4";

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn s(p: &Path) -> String {
    p.display().to_string()
}

#[test]
fn a_drake_teaching_run_recorded_live_analyses_with_boundaries_near_the_teachers_truth() {
    if phd::pipeline::drake_peer::python().is_none() {
        eprintln!("SKIPPED: {}", phd::pipeline::drake_peer::INSTALL_HINT);
        return;
    }
    let urdf = root().join("runtime/peers/models/kuka_iiwa_primitive.urdf");
    let dir = tempfile::tempdir().expect("tempdir");
    let (truth, recorded) = (dir.path().join("truth"), dir.path().join("recorded"));
    let ns = netns::Netns::create("teach", URL).expect("network namespace (needs root)");
    let phd = Path::new(env!("CARGO_BIN_EXE_phd"));
    let recorder = ns
        .command(900, phd)
        .args(["record", "--lcm", URL, "--arm", "drake-iiwa", "--robot"])
        .arg(&urdf)
        .args([
            "--world",
            "lid_on_box",
            "--demos",
            COUNT,
            "--silence-s",
            "60",
        ])
        .arg("--out")
        .arg(&recorded)
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("phd record");
    let teach = ns
        .command(900, phd)
        .args(["demonstrate", "--engine", "drake", "--world", "lid_on_box"])
        .args(["--seed", "1100", "--count", COUNT, "--lcm", URL, "--out"])
        .arg(&truth)
        .output()
        .expect("phd demonstrate");
    let record = recorder.wait_with_output().expect("recorder output");
    assert!(
        teach.status.success(),
        "phd demonstrate --engine drake:\n{}{}",
        String::from_utf8_lossy(&teach.stdout),
        String::from_utf8_lossy(&teach.stderr)
    );
    assert!(
        record.status.success(),
        "phd record --lcm:\n{}{}",
        String::from_utf8_lossy(&record.stdout),
        String::from_utf8_lossy(&record.stderr)
    );
    let script = dir.path().join("task.phd");
    let summary = dir.path().join("analysis.json");
    let analyze = std::process::Command::new(phd)
        .arg("analyze")
        .arg(&recorded)
        .arg("--robot")
        .arg(&urdf)
        .args(["-o", &s(&script), "--json", &s(&summary)])
        .env("LCM_DEFAULT_URL", "memq://")
        .output()
        .expect("phd analyze");
    assert!(
        analyze.status.success(),
        "phd analyze: {}",
        String::from_utf8_lossy(&analyze.stderr)
    );
    let check = std::process::Command::new(phd)
        .arg("check")
        .arg(&script)
        .arg("--robot")
        .arg(&urdf)
        .args(["--target", "lcm"])
        .env("LCM_DEFAULT_URL", "memq://")
        .output()
        .expect("phd check");
    assert!(
        check.status.success(),
        "phd check: {}",
        String::from_utf8_lossy(&check.stderr)
    );
    let summary = read_summary(&summary).expect("summary");
    assert_eq!(
        summary.demonstrations.len(),
        4,
        "{:?}",
        summary.demonstrations
    );
    let all = boundaries(&recorded, &summary, &truth).expect("boundaries");
    for b in &all {
        eprintln!(
            "{}: contact changes {:.3?} s (labels {:.3?}), found {:.3?} s",
            b.name, b.truth_s, b.label_s, b.found_s
        );
        assert_eq!(b.truth_s.len(), 3, "{}: lid_on_box has four states", b.name);
    }
    let (within, total) = share_within(&all, 0.05);
    assert!(within * 20 >= total * 19, "{within}/{total} within 50 ms");
}
