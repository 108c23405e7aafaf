//! The executor and the simulated robot as two processes over udpm
//! multicast, inside a network namespace this test creates and deletes
//! (never the host network; needs root). Both nodes are this test binary run
//! again in the namespace with a role in the environment; every process is
//! bounded by `timeout`.
//!
//! `control_loop_1khz_for_60_s_in_a_namespace` is the control-loop
//! benchmark (cycle time p50/p99/max, missed deadlines at 1 kHz over 60 s):
//! it is ignored by default; run it with
//! `cargo test -p phd-eval --test executor_netns -- --ignored --nocapture`.

#[path = "../../runtime/tests/peer_support/netns.rs"]
mod netns;
#[path = "sim_support/mod.rs"]
mod support;

use std::process::{Output, Stdio};
use std::sync::atomic::AtomicBool;
use std::time::Duration;

use phd_eval::sim_robot::{SimRobot, SimRobotConfig};
use phd_runtime::bus::Bus;
use phd_runtime::executor::{Executor, ExecutorConfig, Outcome};
use phd_runtime::node::{run_executor, run_robot, LoopStats};
use serde_json::{json, Value};
use support::*;

const URL: &str = "udpm://239.255.76.67:7667?ttl=0";
const ROLE: &str = "PHD_NETNS_ROLE";
const RATE_ENV: &str = "PHD_NETNS_RATE_HZ";
const SEED: u64 = 5;
const LOG_ENV: &str = "PHD_NETNS_LOG";

/// A short run for the recording test.
const HOLD_SHORT: &str = "task hold_short {
  supervise { force < 16 N }
  guarded hold {
    move along [0, 0, 1]
    speed 0.1 mm/s
    until time >= 0.3 s
  }
}";

/// A task that holds still for 60 s: the benchmark's load is the loop.
const HOLD_60_S: &str = "task hold {
  supervise { force < 16 N }
  guarded hold {
    move along [0, 0, 1]
    speed 0.1 mm/s
    until time >= 60 s
  }
}";

fn percentiles(v: &[f64]) -> Value {
    let mut s = v.to_vec();
    s.sort_by(f64::total_cmp);
    let at = |p: f64| {
        s.get(((s.len().max(1) - 1) as f64 * p).round() as usize)
            .copied()
    };
    json!({ "p50": at(0.5), "p99": at(0.99), "max": s.last() })
}

fn stats_json(stats: &LoopStats) -> Value {
    json!({
        "cycles": stats.work_us.len(),
        "work_us": percentiles(&stats.work_us),
        "lateness_us": percentiles(&stats.lateness_us),
        "missed_deadlines": stats.missed_deadlines,
        "skipped_cycles": stats.skipped_cycles,
    })
}

fn rate() -> f64 {
    std::env::var(RATE_ENV)
        .ok()
        .and_then(|r| r.parse().ok())
        .unwrap_or(1000.0)
}

/// The two roles. Does nothing unless started by one of the tests below.
#[test]
fn netns_node_child_process() -> Result<(), Box<dyn std::error::Error>> {
    let Ok(role) = std::env::var(ROLE) else {
        return Ok(());
    };
    let url = std::env::var("LCM_DEFAULT_URL")?;
    let stop = AtomicBool::new(false);
    let mut bus = Bus::new(&url)?;
    match role.as_str() {
        "robot" | "robot-hold" => {
            let world = world(if role == "robot" {
                "corner"
            } else {
                "obstacles3d"
            });
            let config = SimRobotConfig {
                seed: SEED,
                placement: phd_demo::Placement {
                    origin_mm: if role == "robot" {
                        CORNER_ORIGIN_MM
                    } else {
                        [0.0; 3]
                    },
                    yaw_deg: 0.0,
                },
                ..SimRobotConfig::default()
            };
            let mut robot = SimRobot::new(&world, config);
            let stats = run_robot(
                &mut bus,
                &mut robot,
                rate(),
                &stop,
                Duration::from_secs(100),
                true,
            )?;
            println!("RESULT {}", stats_json(&stats));
        }
        "executor" | "executor-hold" | "executor-recorded" => {
            let src = match role.as_str() {
                "executor" => example("corner"),
                "executor-hold" => HOLD_60_S.to_owned(),
                _ => HOLD_SHORT.to_owned(),
            };
            if let Ok(log) = std::env::var(LOG_ENV) {
                bus.record(std::path::Path::new(&log))?;
            }
            let config = ExecutorConfig {
                rate_hz: rate(),
                // A loaded 2-core machine: the robot gets 50 cycles.
                watchdog_cycles: 50,
                ..ExecutorConfig::default()
            };
            let mut executor = Executor::new(lower(&src), config);
            let (outcome, stats) = run_executor(&mut bus, &mut executor, &stop)?;
            let ended: Vec<Value> = executor
                .ended
                .iter()
                .map(|e| json!({"name": e.name, "predicate": e.predicate, "position_mm": e.position_mm.as_slice()}))
                .collect();
            println!(
                "RESULT {}",
                json!({"outcome": outcome.to_string(), "ended": ended, "stats": stats_json(&stats)})
            );
        }
        other => return Err(format!("unknown role {other}").into()),
    }
    Ok(())
}

fn result_of(what: &str, out: &Output) -> Value {
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(
        out.status.success(),
        "{what} failed ({}): {stdout}{}",
        out.status,
        String::from_utf8_lossy(&out.stderr)
    );
    // The harness prints the test's name on the same line.
    let line = stdout
        .lines()
        .find_map(|l| l.find("RESULT ").map(|i| &l[i + 7..]));
    let line = line.unwrap_or_else(|| panic!("{what}: no RESULT line in {stdout}"));
    serde_json::from_str(line).unwrap_or_else(|e| panic!("{what}: {e}: {line}"))
}

/// Runs robot and executor in a fresh namespace; returns their results.
fn run_pair(
    tag: &str,
    robot_role: &str,
    executor_role: &str,
    rate_hz: f64,
    seconds: u32,
    prefix: &[&str],
) -> (Value, Value) {
    let ns = netns::Netns::create(tag, URL).expect("namespace");
    let exe = std::env::current_exe().expect("test binary");
    let args = [
        "--exact",
        "netns_node_child_process",
        "--nocapture",
        "--test-threads=1",
    ];
    let robot = ns
        .command_with(seconds + 10, prefix, &exe)
        .args(args)
        .env(ROLE, robot_role)
        .env(RATE_ENV, rate_hz.to_string())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("robot child");
    let executor = ns
        .command_with(seconds, prefix, &exe)
        .args(args)
        .env(ROLE, executor_role)
        .env(RATE_ENV, rate_hz.to_string())
        .output()
        .expect("executor child");
    let robot = robot.wait_with_output().expect("robot child output");
    let result = (result_of("executor", &executor), result_of("robot", &robot));
    drop(ns);
    result
}

/// [`run_pair`] with the executor recording to `log`.
fn run_recorded_pair(tag: &str, log: &std::path::Path) -> (Value, Value) {
    let ns = netns::Netns::create(tag, URL).expect("namespace");
    let exe = std::env::current_exe().expect("test binary");
    let args = [
        "--exact",
        "netns_node_child_process",
        "--nocapture",
        "--test-threads=1",
    ];
    let robot = ns
        .command(30, &exe)
        .args(args)
        .env(ROLE, "robot-hold")
        .env(RATE_ENV, "250")
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("robot child");
    let executor = ns
        .command(20, &exe)
        .args(args)
        .env(ROLE, "executor-recorded")
        .env(RATE_ENV, "250")
        .env(LOG_ENV, log)
        .output()
        .expect("executor child");
    let robot = robot.wait_with_output().expect("robot child output");
    let result = (result_of("executor", &executor), result_of("robot", &robot));
    drop(ns);
    result
}

#[test]
fn corner_task_runs_across_processes_over_udpm_in_a_namespace() {
    if std::env::var(ROLE).is_ok() {
        return;
    }
    // 250 Hz: the machine is shared (2 cores); the loop itself is timed at
    // 1 kHz by the benchmark below.
    let (executor, robot) = run_pair("exec", "robot", "executor", 250.0, 90, &[]);
    assert_eq!(executor["outcome"], Outcome::Done.to_string(), "{executor}");
    let ended = executor["ended"].as_array().expect("ended");
    let names: Vec<&str> = ended.iter().filter_map(|e| e["name"].as_str()).collect();
    assert_eq!(
        names,
        [
            "approach",
            "down_slope",
            "along_corner",
            "along_wall",
            "across_floor",
            "to_stop"
        ]
    );
    assert!(ended.iter().all(|e| e["predicate"] == 0), "{executor}");
    // The approach ends on the ramp of the robot's (seeded) misaligned world:
    // 0.6 y + 0.8 z = −36 + 12.5 in the workpiece frame.
    let world = world("corner");
    let twin = robot_with_seed(&world);
    let p: Vec<f64> = serde_json::from_value(ended[0]["position_mm"].clone()).expect("position");
    let w = in_workpiece(&world, &twin, nalgebra::Vector3::new(p[0], p[1], p[2]));
    assert!((0.6 * w.y + 0.8 * w.z + 23.5).abs() < 0.5, "{w}");
    eprintln!("executor: {}\nrobot: {robot}", executor["stats"]);
}

fn robot_with_seed(world: &phd_sim::World) -> SimRobot {
    robot(world, CORNER_ORIGIN_MM, None, SEED)
}

/// Both nodes at 1 kHz for 60 s, first with the default scheduler, then
/// under SCHED_FIFO (`chrt -f 50`, root): the machine is shared, so the
/// default-scheduler figures include other processes' load.
#[test]
#[ignore = "benchmark: 2 × 60 s of real time at 1 kHz"]
fn control_loop_1khz_for_60_s_in_a_namespace() {
    if std::env::var(ROLE).is_ok() {
        return;
    }
    for (label, prefix) in [
        ("default scheduler", &[][..]),
        ("SCHED_FIFO 50", &["chrt", "-f", "50"][..]),
    ] {
        let (executor, robot) =
            run_pair("bench", "robot-hold", "executor-hold", 1000.0, 100, prefix);
        eprintln!(
            "{label}: executor loop at 1 kHz over 60 s: {}",
            executor["stats"]
        );
        eprintln!("{label}: sim robot loop at 1 kHz: {robot}");
        assert_eq!(executor["outcome"], Outcome::Done.to_string(), "{executor}");
        let stats = &executor["stats"];
        assert!(
            stats["cycles"].as_u64().is_some_and(|c| c >= 59_000),
            "{stats}"
        );
    }
}

/// `--record` over udpm: the final status and the releasing hold come back
/// over the network after the loop ends; the run waits for them, so every
/// log ends with them. 10 runs here (`PHD_RECORD_RUNS` for more).
#[test]
fn every_recorded_run_ends_with_its_final_status_and_hold() {
    use phd_runtime::bus::LogReader;
    use phd_runtime::messages::{channels, ComplianceCommand, Message, TaskState, TaskStatus};
    if std::env::var(ROLE).is_ok() {
        return;
    }
    let runs: usize = std::env::var("PHD_RECORD_RUNS")
        .ok()
        .and_then(|n| n.parse().ok())
        .unwrap_or(10);
    let dir = tempfile::tempdir().expect("tempdir");
    for i in 0..runs {
        let log = dir.path().join(format!("run_{i}.lcmlog"));
        let (executor, _) = run_recorded_pair(&format!("rec{i}"), &log);
        assert_eq!(executor["outcome"], Outcome::Done.to_string(), "{executor}");
        let events: Vec<_> = LogReader::open(&log).expect("log").collect();
        let last_status = events
            .iter()
            .rev()
            .find(|e| e.channel == channels::TASK_STATUS)
            .and_then(|e| TaskStatus::decode(&e.data).ok())
            .unwrap_or_else(|| panic!("run {i}: no status in the log"));
        assert_eq!(last_status.state, TaskState::Done, "run {i}");
        let last_command = events
            .iter()
            .rev()
            .find(|e| e.channel == channels::COMPLIANCE_COMMAND)
            .and_then(|e| ComplianceCommand::decode(&e.data).ok())
            .unwrap_or_else(|| panic!("run {i}: no command in the log"));
        assert!(last_command.release, "run {i}: the hold is not in the log");
        assert_eq!(last_command.nominal_force_n, [0.0; 3]);
    }
}
