//! `phd run --arm` end to end on Drake's physics: a checked script
//! (tests/arm/press_*.phd: over the top of lid_on_box's box, then down
//! until the tool presses with 3 N) run by the runtime's arm driver against
//! the Drake peer (runtime/peers/drake_iiwa.py) in lock-step, two processes
//! over udpm in a network namespace the test creates and deletes. Checked:
//! the run is done, each subtask ended where the script says, and the
//! wrench the driver estimated from `joint_torque_external` agrees with
//! Drake's ContactResults (the peer's contact log) while the tool presses.
//!
//! Needs root (the namespace) and the Drake venv (runtime/peers/
//! setup_drake.sh; scripts/bootstrap runs it); skipped, saying so, without
//! the venv.

#[path = "../runtime/tests/peer_support/netns.rs"]
mod netns;

use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};

use nalgebra::Vector3;
use phd_runtime::bus::LogReader;
use phd_runtime::messages::{channels, Message, RobotState};

const URL: &str = "udpm://239.255.76.71:7671?ttl=0";

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn drake_python() -> Option<PathBuf> {
    let python = root().join("target/drake-venv/bin/python");
    if python.exists() {
        return Some(python);
    }
    eprintln!(
        "SKIPPED: no Drake venv at {}; run runtime/peers/setup_drake.sh (scripts/bootstrap does)",
        python.display()
    );
    None
}

fn phd(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_phd"))
        .args(args)
        .env("LCM_DEFAULT_URL", "memq://")
        .output()
        .expect("phd runs")
}

/// The tool's force on the box per status time (µs), from the peer's log
/// of ContactResults (which gives the box's force on the tool).
fn contact_forces(path: &Path) -> HashMap<i64, Vector3<f64>> {
    std::fs::read_to_string(path)
        .expect("contact log")
        .lines()
        .map(|line| {
            let v: serde_json::Value = serde_json::from_str(line).expect("a JSON line");
            let t = (v["time_s"].as_f64().expect("time") * 1e6).round() as i64;
            let f: Vec<f64> = v["tool_force_n"]
                .as_array()
                .expect("force")
                .iter()
                .map(|x| x.as_f64().expect("number"))
                .collect();
            (t, -Vector3::new(f[0], f[1], f[2]))
        })
        .collect()
}

fn press_runs_done_with_the_contact_wrench(arm: &str) {
    let Some(python) = drake_python() else {
        return;
    };
    let (urdf, script) = match arm {
        "iiwa" => ("kuka_iiwa_primitive.urdf", "press_iiwa.phd"),
        _ => ("franka_panda_primitive.urdf", "press_panda.phd"),
    };
    let urdf = root().join("runtime/peers/models").join(urdf);
    let script = root().join("tests/arm").join(script);
    let dir = tempfile::tempdir().expect("tempdir");
    let scene = dir.path().join("scene.json");
    let out = phd(&[
        "scene",
        "--world",
        "lid_on_box",
        "--seed",
        "3",
        "--robot",
        &urdf.display().to_string(),
        "--world-origin-mm",
        "550,0,0",
        "--world-yaw-deg",
        "180",
        "--out",
        &scene.display().to_string(),
    ]);
    assert!(
        out.status.success(),
        "phd scene: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    let ns =
        netns::Netns::create(&format!("arm{arm}"), URL).expect("network namespace (needs root)");
    let contact = dir.path().join("contact.jsonl");
    let record = dir.path().join("run.lcmlog");
    let peer = ns
        .command(400, &python)
        .arg(root().join("runtime/peers/drake_iiwa.py"))
        .args(["--scene", &scene.display().to_string(), "--arm", arm])
        .args(["--lock-step", "--idle-s", "5", "--max-steps", "20000"])
        .args(["--contact-log", &contact.display().to_string()])
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("peer");
    let run = ns
        .command(400, Path::new(env!("CARGO_BIN_EXE_phd")))
        .arg("run")
        .arg(&script)
        .arg("--robot")
        .arg(&urdf)
        .args([
            "--arm",
            &format!("drake-{arm}"),
            "--lock-step",
            "--lcm",
            URL,
        ])
        .arg("--record")
        .arg(&record)
        .output()
        .expect("phd run");
    let peer = peer.wait_with_output().expect("peer output");
    let log = String::from_utf8_lossy(&run.stderr);
    assert!(
        peer.status.success(),
        "peer: {}",
        String::from_utf8_lossy(&peer.stderr)
    );
    assert!(run.status.success(), "phd run --arm drake-{arm}:\n{log}");
    assert!(log.contains(": done ("), "{log}");
    // `over` ends within 1 mm of [500, 0, 120]; `touch` on the box top
    // (z ≈ 78–80 mm under the seed's misalignment) with the sphere's 10 mm.
    assert!(log.contains("over: ended"), "{log}");
    let touch_z: f64 = log
        .lines()
        .find_map(|l| l.trim().strip_prefix("touch: ended after cycle "))
        .and_then(|l| l.rsplit(", ").next())
        .and_then(|z| z.trim_end_matches("] mm").parse().ok())
        .unwrap_or_else(|| panic!("no touch line in\n{log}"));
    assert!(
        (85.0..92.0).contains(&touch_z),
        "touch ended at z = {touch_z}"
    );

    let truth = contact_forces(&contact);
    let mut pressed = 0;
    let mut worst: f64 = 0.0;
    for event in LogReader::open(&record).expect("run log") {
        if event.channel != channels::ROBOT_STATE {
            continue;
        }
        let state = RobotState::decode(&event.data).expect("robot state");
        let Some(f) = truth.get(&state.time_us) else {
            continue;
        };
        if f.norm() < 1.0 {
            continue;
        }
        pressed += 1;
        let estimate = Vector3::from(state.wrench.force_n);
        // 5 % or 0.3 N, plus what the peer's 10 ms filter on τ_ext lags
        // behind while the force rises at ≈ 10 N/s: 0.1 N.
        let allowed = (0.05 * f.norm()).max(0.3) + 0.1;
        worst = worst.max((estimate - f).norm());
        assert!(
            (estimate - f).norm() <= allowed,
            "{arm} at {} µs: estimated {estimate:?}, ContactResults {f:?}",
            state.time_us
        );
    }
    assert!(pressed > 50, "{arm}: only {pressed} states while pressing");
    eprintln!("{arm}: {pressed} states pressing, largest wrench error {worst:.3} N");
}

#[test]
fn iiwa_press_runs_done_and_its_wrench_estimate_is_drakes() {
    press_runs_done_with_the_contact_wrench("iiwa");
}

#[test]
fn panda_press_runs_done_and_its_wrench_estimate_is_drakes() {
    press_runs_done_with_the_contact_wrench("panda");
}

/// The whole pipeline on Drake: simulated demonstrations of lid_on_box,
/// analysed for the iiwa (`phd analyze --robot`: the world's
/// `[placements.lbr_iiwa]`), checked against the iiwa's URDF with the LCM
/// target, and run by `phd run --arm drake-iiwa --lock-step` against the
/// peer on a misaligned workpiece of that world (`phd scene`, same
/// placement). Success as phd-sim judges a trial's first two conditions:
/// the run is `done` (no safe stop: every cycle's estimated force stayed
/// under the script's `supervise` limit) and the sphere ends within the
/// world's goal tolerance of the goal, by Drake's own plant state (the
/// peer's summary). The peak contact force from Drake's ContactResults is
/// printed beside it, not judged: Drake's arm has inertia and lands with
/// impact peaks phd-sim's quasi-static robot never produces.
#[test]
fn a_generated_lid_on_box_script_runs_done_to_the_goal_on_the_drake_iiwa() {
    let Some(python) = drake_python() else {
        return;
    };
    let urdf = root().join("runtime/peers/models/kuka_iiwa_primitive.urdf");
    let dir = tempfile::tempdir().expect("tempdir");
    let s = |p: &Path| p.display().to_string();
    let demos = dir.path().join("demos");
    let script = dir.path().join("task.phd");
    let scene = dir.path().join("scene.json");
    let steps: [Vec<String>; 4] = [
        [
            "demonstrate",
            "--world",
            "lid_on_box",
            "--count",
            "10",
            "--seed",
            "1000",
            "--out",
        ]
        .map(String::from)
        .into_iter()
        .chain([s(&demos)])
        .collect(),
        vec![
            "analyze".into(),
            s(&demos),
            "--robot".into(),
            s(&urdf),
            "-o".into(),
            s(&script),
        ],
        vec![
            "check".into(),
            s(&script),
            "--robot".into(),
            s(&urdf),
            "--target".into(),
            "lcm".into(),
        ],
        [
            "scene",
            "--world",
            "lid_on_box",
            "--seed",
            "1000",
            "--robot",
        ]
        .map(String::from)
        .into_iter()
        .chain([s(&urdf), "--out".into(), s(&scene)])
        .collect(),
    ];
    for step in &steps {
        let args: Vec<&str> = step.iter().map(String::as_str).collect();
        let out = phd(&args);
        assert!(
            out.status.success(),
            "phd {}: {}{}",
            step[0],
            String::from_utf8_lossy(&out.stdout),
            String::from_utf8_lossy(&out.stderr)
        );
    }
    let text = std::fs::read_to_string(&script).expect("script");
    assert!(text.contains("robot lbr_iiwa"), "{text}");
    let ns = netns::Netns::create("armgen", URL).expect("network namespace (needs root)");
    let peer = ns
        .command(600, &python)
        .arg(root().join("runtime/peers/drake_iiwa.py"))
        .args(["--scene", &s(&scene), "--arm", "iiwa"])
        .args(["--lock-step", "--idle-s", "5", "--max-steps", "40000"])
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("peer");
    let run = ns
        .command(600, Path::new(env!("CARGO_BIN_EXE_phd")))
        .arg("run")
        .arg(&script)
        .arg("--robot")
        .arg(&urdf)
        .args(["--arm", "drake-iiwa", "--lock-step", "--lcm", URL])
        .output()
        .expect("phd run");
    let peer = peer.wait_with_output().expect("peer output");
    let log = String::from_utf8_lossy(&run.stderr);
    assert!(
        peer.status.success(),
        "peer: {}",
        String::from_utf8_lossy(&peer.stderr)
    );
    assert!(run.status.success(), "phd run --arm drake-iiwa:\n{log}");
    assert!(log.contains(": done ("), "{log}");
    let summary: serde_json::Value = String::from_utf8_lossy(&peer.stdout)
        .lines()
        .rev()
        .find_map(|l| serde_json::from_str(l).ok())
        .expect("the peer's summary");
    let goal_error = summary["goal_error_mm"].as_f64().expect("goal error");
    let tolerance = phd_sim::worlds::builtin("lid_on_box")
        .expect("world")
        .spec
        .task
        .goal_tolerance_mm;
    eprintln!(
        "generated lid_on_box on the iiwa: {} steps at {:?} steps/s, goal error {goal_error:.1} mm (tolerance {tolerance} mm), peak contact force {:?} N, constraint {:?} N",
        summary["steps"], summary["steps_per_s"], summary["peak_contact_force_n"], summary["peak_constraint_force_n"]
    );
    assert!(goal_error <= tolerance, "{log}\n{summary}");
}
