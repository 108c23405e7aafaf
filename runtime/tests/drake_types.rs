//! Byte compatibility with Drake's own LCM types: the Python modules of the
//! pinned wheel `drake==1.51.1` (`from drake import lcmt_iiwa_status`),
//! whose fingerprints decide whether drake-iiwa-driver, drake-franka-driver
//! and Drake's simulated arms accept our messages. Drake's encoding of each
//! sample must equal ours byte for byte (fingerprint included), ours must
//! decode in Python to the fields we meant, and Python's must decode in Rust
//! to the message we built.
//!
//! The wheel lives in target/drake-venv (runtime/peers/setup_drake.sh,
//! which scripts/bootstrap runs). If that venv cannot be created (no
//! network, no Python 3.11), the tests say so and skip.

#[path = "peer_support/peer.rs"]
mod peer;

use std::path::{Path, PathBuf};
use std::process::Command;
use std::sync::OnceLock;

use peer::{manifest_dir, run, timed};
use phd_runtime::arm::lcmt::{IiwaCommand, IiwaStatus, PandaCommand, PandaStatus, SchunkWsgStatus};
use phd_runtime::messages::Message;
use serde_json::{json, Value};

/// The drake venv's python, or why there is none.
fn drake_python() -> Result<&'static PathBuf, &'static str> {
    static PYTHON: OnceLock<Result<PathBuf, String>> = OnceLock::new();
    PYTHON
        .get_or_init(|| {
            let setup = manifest_dir().join("peers/setup_drake.sh");
            let out = Command::new("timeout")
                .arg("900")
                .arg(&setup)
                .output()
                .map_err(|e| format!("cannot run {}: {e}", setup.display()))?;
            if !out.status.success() {
                return Err(format!(
                    "{} failed:\n{}",
                    setup.display(),
                    String::from_utf8_lossy(&out.stderr)
                ));
            }
            Ok(PathBuf::from(String::from_utf8_lossy(&out.stdout).trim()))
        })
        .as_ref()
        .map_err(String::as_str)
}

macro_rules! python_or_skip {
    () => {
        match drake_python() {
            Ok(p) => p,
            Err(why) => {
                eprintln!("SKIPPED: Drake's Python types are not installed: {why}");
                return;
            }
        }
    };
}

/// Runs tests/peer/peer.py (`encode` or `decode`) on Drake's modules.
fn drake_peer(python: &Path, command: &str, input: &Value) -> Value {
    let script = manifest_dir().join("tests/peer/peer.py");
    // peer.py puts its first argument on sys.path; the wheel is already there.
    let mut cmd = timed(python);
    cmd.arg(script).arg(".").arg(command);
    let out = run(&format!("peer.py {command}"), &mut cmd, &input.to_string());
    serde_json::from_str(&out).unwrap_or_else(|e| panic!("peer.py: bad JSON ({e}): {out}"))
}

/// True when bytes decode (in Rust) to the sample's own message.
type DecodesToSelf = Box<dyn Fn(&[u8]) -> bool>;

struct Sample {
    type_name: &'static str,
    fields: Value,
    bytes: Vec<u8>,
    decodes_to_self: DecodesToSelf,
}

fn sample<M: Message + PartialEq + std::fmt::Debug + 'static>(m: M, fields: Value) -> Sample {
    let bytes = m.encode();
    Sample {
        type_name: M::SCHEMA.type_name,
        fields,
        bytes,
        decodes_to_self: Box::new(move |b| M::decode(b).as_ref() == Ok(&m)),
    }
}

/// Joint values exact in binary and in decimal, distinct per array.
fn joints(n: usize, base: f64) -> Vec<f64> {
    (0..n).map(|i| base + 0.125 * i as f64).collect()
}

fn samples() -> Vec<(&'static str, Sample)> {
    let s = IiwaStatus {
        utime: 1_765_612_800_123_456,
        joint_position_measured: joints(7, -1.5),
        joint_velocity_estimated: joints(7, 0.25),
        joint_position_commanded: joints(7, -1.0),
        joint_position_ipo: joints(7, 1000.0),
        joint_torque_measured: joints(7, 10.0),
        joint_torque_commanded: joints(7, -20.0),
        joint_torque_external: joints(7, 0.5),
    };
    let iiwa_status = json!({
        "utime": s.utime, "num_joints": 7,
        "joint_position_measured": s.joint_position_measured,
        "joint_velocity_estimated": s.joint_velocity_estimated,
        "joint_position_commanded": s.joint_position_commanded,
        "joint_position_ipo": s.joint_position_ipo,
        "joint_torque_measured": s.joint_torque_measured,
        "joint_torque_commanded": s.joint_torque_commanded,
        "joint_torque_external": s.joint_torque_external,
    });
    let c = IiwaCommand::torque_only(-7, joints(7, -3.0));
    let iiwa_command = json!({
        "utime": -7, "num_joints": 0, "joint_position": [],
        "num_torques": 7, "joint_torque": c.joint_torque,
    });
    let p = PandaStatus {
        utime: 42,
        joint_position: joints(7, 0.0),
        joint_position_desired: joints(7, 1.0),
        joint_velocity: joints(7, 2.0),
        joint_velocity_desired: joints(7, 3.0),
        joint_acceleration_desired: joints(7, 4.0),
        joint_torque: joints(7, 5.0),
        joint_torque_desired: joints(7, 6.0),
        joint_torque_external: joints(7, -7.0),
        control_command_success_rate: 0.875,
        robot_mode: 2,
        robot_utime: -9_000_000_001,
        control_mode: 4,
    };
    let panda_status = json!({
        "utime": 42, "num_joints": 7,
        "joint_position": p.joint_position,
        "joint_position_desired": p.joint_position_desired,
        "joint_velocity": p.joint_velocity,
        "joint_velocity_desired": p.joint_velocity_desired,
        "joint_acceleration_desired": p.joint_acceleration_desired,
        "joint_torque": p.joint_torque,
        "joint_torque_desired": p.joint_torque_desired,
        "joint_torque_external": p.joint_torque_external,
        "control_command_success_rate": 0.875,
        "robot_mode": 2, "robot_utime": -9_000_000_001_i64, "control_mode": 4,
    });
    let pc = PandaCommand::torque(1_765_612_800_000_001, joints(7, 0.5));
    let panda_command = json!({
        "utime": pc.utime, "num_joint_position": 0, "joint_position": [],
        "num_joint_velocity": 0, "joint_velocity": [],
        "num_joint_torque": 7, "joint_torque": pc.joint_torque,
        "control_mode_expected": 4,
    });
    // A position-and-torque command: every count in use, different lengths.
    let mixed = IiwaCommand {
        utime: 3,
        joint_position: joints(7, 0.75),
        joint_torque: joints(7, -0.75),
    };
    let iiwa_mixed = json!({
        "utime": 3, "num_joints": 7, "joint_position": mixed.joint_position,
        "num_torques": 7, "joint_torque": mixed.joint_torque,
    });
    let empty = IiwaStatus::default();
    let iiwa_empty = json!({
        "utime": 0, "num_joints": 0,
        "joint_position_measured": [], "joint_velocity_estimated": [],
        "joint_position_commanded": [], "joint_position_ipo": [],
        "joint_torque_measured": [], "joint_torque_commanded": [],
        "joint_torque_external": [],
    });
    let wsg = SchunkWsgStatus {
        utime: 1_765_612_800_000_002,
        actual_position_mm: 42.5,
        actual_force: -40.25,
        actual_speed_mm_per_s: 0.125,
    };
    let wsg_status = json!({
        "utime": wsg.utime, "actual_position_mm": 42.5,
        "actual_force": -40.25, "actual_speed_mm_per_s": 0.125,
    });
    vec![
        ("schunk_wsg_status", sample(wsg, wsg_status)),
        ("iiwa_status", sample(s, iiwa_status)),
        ("iiwa_command", sample(c, iiwa_command)),
        ("iiwa_command_mixed", sample(mixed, iiwa_mixed)),
        ("iiwa_status_empty", sample(empty, iiwa_empty)),
        ("panda_status", sample(p, panda_status)),
        ("panda_command", sample(pc, panda_command)),
    ]
}

#[test]
fn drake_encodes_our_bytes_and_we_decode_drakes() {
    let python = python_or_skip!();
    let samples = samples();
    let request: serde_json::Map<String, Value> = samples
        .iter()
        .map(|(n, s)| {
            (
                n.to_string(),
                json!({"type": s.type_name, "fields": s.fields}),
            )
        })
        .collect();
    let encoded = drake_peer(python, "encode", &Value::Object(request));
    for (name, s) in &samples {
        let hex = encoded[*name].as_str().expect("hex string");
        let theirs: Vec<u8> = (0..hex.len())
            .step_by(2)
            .map(|i| u8::from_str_radix(&hex[i..i + 2], 16).expect("hex"))
            .collect();
        assert_eq!(
            theirs[..8],
            s.bytes[..8],
            "{name}: fingerprint of {}",
            s.type_name
        );
        assert_eq!(theirs, s.bytes, "{name}: Drake's bytes differ from ours");
        assert!((s.decodes_to_self)(&theirs), "{name}: Drake's bytes decode");
    }
}

#[test]
fn drake_decodes_ours_to_the_fields_we_meant() {
    let python = python_or_skip!();
    let samples = samples();
    let request: serde_json::Map<String, Value> = samples
        .iter()
        .map(|(n, s)| {
            let hex: String = s.bytes.iter().map(|b| format!("{b:02x}")).collect();
            (n.to_string(), json!({"type": s.type_name, "hex": hex}))
        })
        .collect();
    let decoded = drake_peer(python, "decode", &Value::Object(request));
    for (name, s) in &samples {
        assert_eq!(decoded[*name], s.fields, "{name}: as Drake decodes ours");
    }
}
