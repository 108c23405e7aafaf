//! Cross-process, cross-language LCM over real UDP multicast (`udpm://`),
//! inside a network namespace this test creates and deletes: the host
//! network never sees a packet. A Rust echo node (this test binary, run
//! again inside the namespace) answers each compliance command from the
//! Python peer with a robot state built from it; the peer measures the
//! round trip. Every step is bounded by `timeout`.

#[path = "peer_support/netns.rs"]
mod netns;
#[path = "peer_support/peer.rs"]
mod peer;

use std::process::Stdio;
use std::time::{Duration, Instant};

use phd_runtime::bus::Bus;
use phd_runtime::messages::{channels, ComplianceCommand, Pose, RobotState, Wrench};
use serde_json::Value;

const URL: &str = "udpm://239.255.76.67:7667?ttl=0";
const ROUND_TRIPS: usize = 200;
const CHILD_ENV: &str = "PHD_UDPM_ECHO_CHILD";

/// What the echo node answers to `command`; the peer's command for sequence
/// `s` has reference x = s, nominal force z = s/2, gripper closed if s even.
fn echo_of(command: &ComplianceCommand) -> RobotState {
    RobotState {
        time_us: command.time_us,
        sequence: command.sequence,
        pose: command.reference,
        wrench: Wrench {
            force_n: command.nominal_force_n,
            torque_n_mm: [0.0; 3],
        },
        gripper_opening_mm: command.stiffness_n_per_mm[1],
        gripper_closed: command.gripper_closed,
        controller_id: command.executor_id,
    }
}

/// The echo node. Does nothing unless this binary was started by
/// `multicast_round_trips_between_processes_in_a_namespace` with CHILD_ENV.
#[test]
fn udpm_echo_node_child_process() -> Result<(), Box<dyn std::error::Error>> {
    let Ok(url) = std::env::var(CHILD_ENV) else {
        return Ok(());
    };
    let mut bus = Bus::new(&url)?;
    let _sub = bus.subscribe(channels::COMPLIANCE_COMMAND)?;
    let deadline = Instant::now() + Duration::from_secs(40);
    let mut malformed = 0;
    while Instant::now() < deadline {
        let Some(event) = bus.recv_timeout(Duration::from_millis(100))? else {
            continue;
        };
        let Ok(command) = event.decode::<ComplianceCommand>() else {
            malformed += 1;
            continue;
        };
        if command.sequence < 0 {
            assert_eq!(malformed, 0, "malformed commands received");
            return Ok(());
        }
        bus.publish(channels::ROBOT_STATE, &echo_of(&command))?;
    }
    Err("echo node: no stop command within 40 s".into())
}

fn percentile(sorted: &[f64], p: f64) -> f64 {
    sorted[((sorted.len() - 1) as f64 * p).round() as usize]
}

#[test]
fn multicast_round_trips_between_processes_in_a_namespace() -> Result<(), Box<dyn std::error::Error>>
{
    if std::env::var(CHILD_ENV).is_ok() {
        return Ok(());
    }
    let peer = peer::peer();
    let (_, gen_dir) = &peer.generated[0];
    let ns = netns::Netns::create("lcm", URL)?;

    let exe = std::env::current_exe()?;
    let mut echo = ns
        .command(45, &exe)
        .args([
            "--exact",
            "udpm_echo_node_child_process",
            "--nocapture",
            "--test-threads=1",
        ])
        .env(CHILD_ENV, URL)
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()?;

    let script = peer::manifest_dir().join("tests/peer/peer.py");
    let client = ns
        .command(60, &peer.python)
        .arg(script)
        .arg(gen_dir)
        .args(["udpm-client", URL, &ROUND_TRIPS.to_string()])
        .output()?;
    if !client.status.success() {
        let _ = echo.kill();
    }
    let echo_out = echo.wait_with_output()?;
    assert!(
        client.status.success(),
        "Python peer failed ({}): {}",
        client.status,
        String::from_utf8_lossy(&client.stderr)
    );
    assert!(
        echo_out.status.success(),
        "Rust echo node failed ({}): {}{}",
        echo_out.status,
        String::from_utf8_lossy(&echo_out.stdout),
        String::from_utf8_lossy(&echo_out.stderr)
    );

    let result: Value = serde_json::from_slice(&client.stdout)?;
    let echoes = result["echoes"].as_array().ok_or("no echoes")?;
    assert_eq!(echoes.len(), ROUND_TRIPS);
    for (i, echo) in echoes.iter().enumerate() {
        let s = i as i64 + 1;
        // Independent of the echo node: what the peer sent for sequence s.
        let want = echo_of(&ComplianceCommand {
            time_us: 1000 * s,
            sequence: s,
            reference: Pose::at([s as f64, 2.0, 3.0]),
            stiffness_n_per_mm: [0.8, 1.2, 0.8],
            nominal_force_n: [0.0, 0.0, 0.5 * s as f64],
            gripper_closed: s % 2 == 0,
            ..ComplianceCommand::default()
        });
        assert_eq!(echo["sequence"], s);
        assert_eq!(
            echo["pose"]["position_mm"],
            serde_json::json!(want.pose.position_mm)
        );
        assert_eq!(
            echo["wrench"]["force_n"],
            serde_json::json!(want.wrench.force_n)
        );
        assert_eq!(echo["gripper_opening_mm"], 1.2);
        assert_eq!(echo["gripper_closed"], want.gripper_closed);
    }
    let mut rtt: Vec<f64> = result["rtt_us"]
        .as_array()
        .ok_or("no rtt_us")?
        .iter()
        .filter_map(Value::as_f64)
        .collect();
    rtt.sort_by(f64::total_cmp);
    assert_eq!(rtt.len(), ROUND_TRIPS);
    eprintln!(
        "udpm round trip Python -> Rust -> Python over {ROUND_TRIPS} commands: p50 {:.0} us, p99 {:.0} us, max {:.0} us",
        percentile(&rtt, 0.5),
        percentile(&rtt, 0.99),
        rtt[rtt.len() - 1]
    );
    drop(ns);
    Ok(())
}
