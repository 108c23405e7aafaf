//! `phd record --log`: a teaching log written by Drake and LCM's own
//! Python writer (tests/record/make_log.py) into demonstration files. The
//! bytes must be the committed ones, the poses Drake's forward kinematics
//! of the same URDF, the forces the wrench the log's torques were made
//! from (less the bias at rest); each kind of bad recording has its code,
//! demonstration and time.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use phd_runtime::arm::kinematics::ToolKinematics;
use phd_runtime::arm::lcmt::IiwaStatus;
use phd_runtime::bus::LogEvent;
use phd_runtime::eventlog::{encode_event, read_events};
use phd_runtime::messages::Message;
use serde_json::Value;

const ROBOT: &str = "runtime/peers/models/kuka_iiwa_primitive.urdf";
const LOG: &str = "tests/record/iiwa.lcmlog";
/// The log's first status, µs.
const T0_US: i64 = 1_765_612_800_000_000;

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn phd() -> Command {
    let mut c = Command::new(env!("CARGO_BIN_EXE_phd"));
    c.current_dir(root());
    c.env("LCM_DEFAULT_URL", "memq://");
    c
}

fn record(log: &Path, out: &Path, extra: &[&str]) -> Output {
    phd()
        .args(["record", "--arm", "drake-iiwa", "--robot", ROBOT, "--log"])
        .arg(log)
        .arg("--out")
        .arg(out)
        .args(extra)
        .output()
        .expect("phd runs")
}

fn ok(out: &Output) {
    assert!(
        out.status.success(),
        "{}{}",
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
}

#[test]
fn the_committed_log_gives_the_committed_files_byte_for_byte() {
    let dir = tempfile::tempdir().expect("temp");
    let out = dir.path().join("demos");
    ok(&record(&root().join(LOG), &out, &[]));
    for name in ["demo_00.csv", "demo_01.csv"] {
        let got = std::fs::read(out.join(name)).expect("written");
        let want =
            std::fs::read(root().join("tests/record/expected").join(name)).expect("committed");
        assert!(
            got == want,
            "{name} differs from tests/record/expected/{name}"
        );
    }
    let count = std::fs::read_dir(&out).expect("dir").count();
    assert_eq!(count, 2, "two demonstrations, nothing else");
}

/// Drake's truth per status: utime → (position mm, force N, demonstration).
fn truth() -> (Vec<(i64, [f64; 3], [f64; 3], Option<u64>)>, [f64; 3]) {
    let text = std::fs::read_to_string(root().join("tests/record/iiwa.truth.json")).expect("truth");
    let v: Value = serde_json::from_str(&text).expect("json");
    let triple = |x: &Value| -> [f64; 3] {
        let a = x.as_array().expect("array");
        [0, 1, 2].map(|i| a[i].as_f64().expect("number"))
    };
    let rows = v["samples"]
        .as_array()
        .expect("samples")
        .iter()
        .map(|s| {
            (
                s["utime"].as_i64().expect("utime"),
                triple(&s["position_mm"]),
                triple(&s["force_n"]),
                s["demo"].as_u64(),
            )
        })
        .collect();
    (rows, triple(&v["bias_n"]))
}

fn distance(a: [f64; 3], b: [f64; 3]) -> f64 {
    (0..3).map(|k| (a[k] - b[k]).powi(2)).sum::<f64>().sqrt()
}

#[test]
fn poses_are_drakes_forward_kinematics_and_forces_the_logged_wrench() {
    let dir = tempfile::tempdir().expect("temp");
    let out = dir.path().join("demos");
    ok(&record(&root().join(LOG), &out, &[]));
    let (truth, bias) = truth();
    let mut worst = (0.0_f64, 0.0_f64);
    for (index, name) in ["demo_00", "demo_01"].iter().enumerate() {
        let text = std::fs::read_to_string(out.join(format!("{name}.csv"))).expect("csv");
        let file = phd_demo::read_csv(&text, name).expect("phd-demo reads it");
        let start: i64 = file
            .metadata
            .get("start_utime")
            .expect("start")
            .parse()
            .expect("int");
        let samples = &file.demonstration.samples;
        for s in samples {
            let utime = start + (s.t_s * 1e6).round() as i64;
            let row = truth
                .iter()
                .find(|r| r.0 == utime)
                .expect("a status at that time");
            let wrench = [0, 1, 2].map(|k| row.2[k] - bias[k]);
            worst.0 = worst.0.max(distance(s.position_mm, row.1));
            worst.1 = worst.1.max(distance(s.force_n, wrench));
        }
        // The gripper reads closed over the teacher's span, within the
        // WSG status's period (every 4th arm status, 20 ms).
        let closed: Vec<i64> = samples
            .iter()
            .filter(|s| s.grip_closed)
            .map(|s| start + (s.t_s * 1e6).round() as i64)
            .collect();
        let taught: Vec<i64> = truth
            .iter()
            .filter(|r| r.3 == Some(index as u64))
            .map(|r| r.0)
            .collect();
        assert!(
            (closed[0] - taught[0]).abs() <= 20_000,
            "{name} closes late"
        );
        let (c, t) = (closed[closed.len() - 1], taught[taught.len() - 1]);
        assert!((c - t).abs() <= 20_000, "{name} opens late");
        assert!(samples.iter().any(|s| distance(s.force_n, [0.0; 3]) > 5.0));
    }
    // The file's resolution is 1e-4 (half of it in rounding); (Jᵀ)⁺ is
    // damped by 1e-5, a relative error ≈ 1e-8 of the force.
    assert!(worst.0 < 1e-4, "position off Drake's by {} mm", worst.0);
    assert!(
        worst.1 < 1e-4,
        "force off the logged wrench by {} N",
        worst.1
    );
}

/// Regenerates the log with the peer: Drake and lcm.EventLog give the
/// committed bytes (skips when the Drake venv is missing).
#[test]
fn the_peer_writes_the_committed_log() {
    let python = root().join("target/drake-venv/bin/python");
    if !python.exists() || !root().join("target/lcm-peer-venv").exists() {
        eprintln!("SKIPPED: no target/drake-venv or target/lcm-peer-venv (scripts/bootstrap)");
        return;
    }
    let dir = tempfile::tempdir().expect("temp");
    let (log, truth) = (dir.path().join("iiwa.lcmlog"), dir.path().join("t.json"));
    let out = Command::new(python)
        .arg(root().join("tests/record/make_log.py"))
        .args(["--arm", "iiwa", "--out"])
        .arg(&log)
        .arg("--truth")
        .arg(&truth)
        .output()
        .expect("python runs");
    ok(&out);
    assert!(
        std::fs::read(&log).ok() == std::fs::read(root().join(LOG)).ok(),
        "the log differs"
    );
    let committed = std::fs::read(root().join("tests/record/iiwa.truth.json")).ok();
    assert!(std::fs::read(&truth).ok() == committed, "the truth differs");
}

// ---- bad recordings ------------------------------------------------------

fn events() -> Vec<LogEvent> {
    read_events(&std::fs::read(root().join(LOG)).expect("log")).expect("a good log")
}

fn write_log(dir: &Path, events: &[LogEvent]) -> PathBuf {
    let path = dir.join("bad.lcmlog");
    let bytes: Vec<u8> = events.iter().flat_map(encode_event).collect();
    std::fs::write(&path, bytes).expect("write");
    path
}

/// Records `events` and returns stderr, which must be one coded error.
fn refused(events: &[LogEvent], extra: &[&str]) -> String {
    let dir = tempfile::tempdir().expect("temp");
    let log = write_log(dir.path(), events);
    let out = record(&log, &dir.path().join("demos"), extra);
    assert_eq!(
        out.status.code(),
        Some(1),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(
        !dir.path().join("demos/demo_00.csv").exists(),
        "nothing is written"
    );
    String::from_utf8_lossy(&out.stderr).into_owned()
}

fn status_time(e: &LogEvent) -> Option<i64> {
    (e.channel == "IIWA_STATUS").then(|| IiwaStatus::decode(&e.data).expect("status").utime)
}

/// Replaces the external torques of the statuses in `[from, to)` s (from
/// the log's start) by those of a tool force `force_n` at rest.
fn with_force(events: &mut [LogEvent], from_s: f64, to_s: f64, force_n: [f64; 3]) {
    let urdf = std::fs::read_to_string(root().join(ROBOT)).expect("urdf");
    let chain = phd_kinematics::RobotModel::from_urdf_str(&urdf, None, None).expect("chain");
    for e in events.iter_mut() {
        let Some(utime) = status_time(e) else {
            continue;
        };
        let t = (utime - T0_US) as f64 / 1e6;
        if t < from_s || t >= to_s {
            continue;
        }
        let mut s = IiwaStatus::decode(&e.data).expect("status");
        let j = ToolKinematics::at(&chain, &s.joint_position_measured).jacobian;
        // The iiwa's sign: F = −(Jᵀ)⁺ τ, so τ = −Jvᵀ F.
        s.joint_torque_external = (0..7)
            .map(|i| -(0..3).map(|r| j[(r, i)] * force_n[r]).sum::<f64>())
            .collect();
        e.data = s.encode();
    }
}

#[test]
fn a_gap_in_the_stream_is_d0010_at_its_time() {
    let mut ev = events();
    ev.retain(|e| {
        status_time(e).is_none_or(|u| !(T0_US + 1_250_000..T0_US + 1_300_000).contains(&u))
    });
    let err = refused(&ev, &[]);
    // demo_01 starts at the first open sample after demo_00 (0.76 s).
    assert!(
        err.starts_with("error[D0010]: demo_01 at 0.485 s:"),
        "{err}"
    );
}

#[test]
fn a_status_of_another_arm_is_d0011() {
    let mut ev = events();
    let i = ev
        .iter()
        .position(|e| status_time(e) == Some(T0_US + 500_000))
        .expect("a status at 0.5 s");
    let mut s = IiwaStatus::decode(&ev[i].data).expect("status");
    for a in [
        &mut s.joint_position_measured,
        &mut s.joint_velocity_estimated,
        &mut s.joint_position_commanded,
        &mut s.joint_position_ipo,
        &mut s.joint_torque_measured,
        &mut s.joint_torque_commanded,
        &mut s.joint_torque_external,
    ] {
        a.truncate(6);
    }
    ev[i].data = s.encode();
    let err = refused(&ev, &[]);
    assert!(
        err.starts_with("error[D0011]: recording at 0.500 s:"),
        "{err}"
    );
    assert!(err.contains("6 joints") && err.contains("has 7"), "{err}");
}

#[test]
fn a_wrench_above_the_range_is_d0012() {
    // The press peaks at 6.2 N (with its 0.3 friction part) at 0.25 + 0.55·0.5 s.
    let err = refused(&events(), &["--force-range-n", "5"]);
    assert!(err.starts_with("error[D0012]: demo_00 at 0.4"), "{err}");
}

#[test]
fn a_demonstration_without_contact_is_d0013() {
    let mut ev = events();
    with_force(&mut ev, 1.0, 1.5, [0.3, -0.2, 0.5]);
    let err = refused(&ev, &[]);
    assert!(
        err.starts_with("error[D0013]: demo_01 at 0.000 s:"),
        "{err}"
    );
    assert!(err.contains("demo_00 have one"), "{err}");
}

#[test]
fn a_drifting_bias_is_d0014_at_the_opening() {
    let mut ev = events();
    with_force(&mut ev, 0.76, 1.0, [0.3, -0.2, 2.5]);
    let err = refused(&ev, &[]);
    // demo_00 starts at 0.01 s (50 samples before the closing seen at 0.26 s).
    assert!(
        err.starts_with("error[D0014]: demo_00 at 0.750 s:"),
        "{err}"
    );
    assert!(err.contains("moved 2.00 N"), "{err}");
}

#[test]
fn a_torn_log_is_d0015_and_the_wrong_arm_d0016() {
    let dir = tempfile::tempdir().expect("temp");
    let bytes = std::fs::read(root().join(LOG)).expect("log");
    let torn = dir.path().join("torn.lcmlog");
    std::fs::write(&torn, &bytes[..bytes.len() - 10]).expect("write");
    let out = record(&torn, &dir.path().join("a"), &[]);
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.starts_with("error[D0015]:") && err.contains("torn"),
        "{err}"
    );
    let out = phd()
        .args([
            "record",
            "--arm",
            "drake-panda",
            "--robot",
            ROBOT,
            "--log",
            LOG,
            "--out",
        ])
        .arg(dir.path().join("b"))
        .output()
        .expect("runs");
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.starts_with("error[D0016]:"), "{err}");
}

/// The Panda at 1 kHz, its external torque of the opposite sign: a log
/// made on the fly by the peer (not committed: 1 kHz is large), recorded
/// with the Panda's URDF, against Drake's poses and the logged wrench.
#[test]
fn a_panda_log_at_1_khz_records_drakes_poses_and_the_logged_wrench() {
    let python = root().join("target/drake-venv/bin/python");
    if !python.exists() || !root().join("target/lcm-peer-venv").exists() {
        eprintln!("SKIPPED: no target/drake-venv or target/lcm-peer-venv (scripts/bootstrap)");
        return;
    }
    let dir = tempfile::tempdir().expect("temp");
    let (log, truth_path) = (dir.path().join("panda.lcmlog"), dir.path().join("t.json"));
    let out = Command::new(python)
        .arg(root().join("tests/record/make_log.py"))
        .args(["--arm", "panda", "--out"])
        .arg(&log)
        .arg("--truth")
        .arg(&truth_path)
        .output()
        .expect("python runs");
    ok(&out);
    let out_dir = dir.path().join("demos");
    let out = phd()
        .args(["record", "--arm", "drake-panda", "--robot"])
        .arg("runtime/peers/models/franka_panda_primitive.urdf")
        .arg("--log")
        .arg(&log)
        .arg("--out")
        .arg(&out_dir)
        .output()
        .expect("runs");
    ok(&out);
    let v: Value =
        serde_json::from_str(&std::fs::read_to_string(&truth_path).expect("truth")).expect("json");
    let bias: Vec<f64> = serde_json::from_value(v["bias_n"].clone()).expect("bias");
    let rows = v["samples"].as_array().expect("rows");
    let (mut worst_p, mut worst_f) = (0.0_f64, 0.0_f64);
    for name in ["demo_00", "demo_01"] {
        let text = std::fs::read_to_string(out_dir.join(format!("{name}.csv"))).expect("csv");
        let file = phd_demo::read_csv(&text, name).expect("reads");
        assert_eq!(file.metadata.sample_rate_hz, Some(1000.0));
        let start: i64 = file
            .metadata
            .get("start_utime")
            .expect("start")
            .parse()
            .expect("int");
        for s in &file.demonstration.samples {
            let utime = start + (s.t_s * 1e6).round() as i64;
            let row = rows
                .iter()
                .find(|r| r["utime"].as_i64() == Some(utime))
                .expect("row");
            let p: Vec<f64> = serde_json::from_value(row["position_mm"].clone()).expect("p");
            let f: Vec<f64> = serde_json::from_value(row["force_n"].clone()).expect("f");
            worst_p = worst_p.max(distance(s.position_mm, [p[0], p[1], p[2]]));
            let w = [f[0] - bias[0], f[1] - bias[1], f[2] - bias[2]];
            worst_f = worst_f.max(distance(s.force_n, w));
        }
    }
    assert!(worst_p < 1e-4, "position off Drake's by {worst_p} mm");
    assert!(worst_f < 1e-4, "force off the logged wrench by {worst_f} N");
}

/// A placement writes the samples in the world frame: with the world's
/// origin at [550, 0, 0] mm and turned 180°, x_world = 550 − x_base,
/// y_world = −y_base (forces turned alike).
#[test]
fn a_placement_turns_the_samples_into_the_world_frame() {
    let dir = tempfile::tempdir().expect("temp");
    let (base, world) = (dir.path().join("base"), dir.path().join("world"));
    ok(&record(&root().join(LOG), &base, &[]));
    let placed = ["--world-origin-mm", "550,0,0", "--world-yaw-deg", "180"];
    ok(&record(&root().join(LOG), &world, &placed));
    let read = |d: &Path| {
        let text = std::fs::read_to_string(d.join("demo_00.csv")).expect("csv");
        phd_demo::read_csv(&text, "demo_00")
            .expect("reads")
            .demonstration
            .samples
    };
    for (b, w) in read(&base).iter().zip(read(&world)) {
        let p = [
            550.0 - b.position_mm[0],
            -b.position_mm[1],
            b.position_mm[2],
        ];
        let f = [-b.force_n[0], -b.force_n[1], b.force_n[2]];
        assert!(distance(w.position_mm, p) < 2e-4 && distance(w.force_n, f) < 2e-4);
    }
}

/// `--world` copies the world beside the recording, byte for byte, so that
/// `phd analyze` places the script by the placement the samples used.
#[test]
fn the_world_taught_in_is_written_beside_the_recording() {
    let dir = tempfile::tempdir().expect("temp");
    let out = dir.path().join("demos");
    ok(&record(&root().join(LOG), &out, &["--world", "lid_on_box"]));
    let got = std::fs::read(out.join("world.toml")).expect("world.toml written");
    let want = std::fs::read(root().join("examples/worlds/lid_on_box.toml")).expect("world");
    assert!(got == want, "world.toml is not lid_on_box.toml");
}
