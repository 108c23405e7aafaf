//! Fault tests, executor and simulated robot in one process over `memq://`:
//! a stale state, a robot that stops, states with the wrong fingerprint and
//! over-force each end in a safe stop with the reason in the task status.
//! The recorded run is an LCM event log that lcm-logplayer replays.

#[path = "sim_support/mod.rs"]
mod support;

use std::process::Command;

use phd_eval::lockstep::{run_lockstep, LockstepReport, Tamper};
use phd_eval::sim_robot::{SimRobot, SimRobotConfig};
use phd_runtime::bus::{Bus, LogReader};
use phd_runtime::executor::{Executor, ExecutorConfig, Outcome};
use phd_runtime::messages::{channels, Message, RobotState, TaskState, TaskStatus};
use phd_runtime::safety::StopReason;
use support::*;

/// The fault starts at this cycle, during the corner task's approach.
const FAULT_AT: u64 = 3000;

fn corner_run(tamper: impl FnMut(u64, &RobotState) -> Tamper) -> LockstepReport {
    let world = world("corner");
    let mut robot = robot(&world, CORNER_ORIGIN_MM, None, 7);
    let mut executor = executor(lower(&example("corner")));
    let mut bus = Bus::new("memq://").expect("memq bus");
    run_lockstep(&mut bus, &mut executor, &mut robot, 60_000, tamper).expect("bus")
}

fn final_status(report: &LockstepReport) -> &TaskStatus {
    let last = report.statuses.last().expect("a status");
    assert_eq!(last.state, TaskState::SafeStop, "{last:?}");
    assert_eq!(last.subtask, "approach");
    last
}

#[test]
fn a_stale_state_is_a_safe_stop() {
    let mut frozen = None;
    let report = corner_run(|k, s| match k {
        k if k < FAULT_AT => Tamper::Publish,
        _ => Tamper::Replace(*frozen.get_or_insert(*s)),
    });
    // Watchdog limit 20 cycles: a state 21 cycles old stops; the frozen
    // state itself was fresh at FAULT_AT (age 0).
    assert!(
        matches!(
            report.outcome,
            Some(Outcome::SafeStop(StopReason::StaleState { cycles: 21, .. }))
        ),
        "{:?}",
        report.outcome
    );
    assert_eq!(report.cycles, FAULT_AT + 21);
    assert!(final_status(&report).reason.contains("stale"));
}

#[test]
fn a_robot_that_stops_publishing_is_a_safe_stop() {
    let report = corner_run(|k, _| match k {
        k if k < FAULT_AT => Tamper::Publish,
        _ => Tamper::Drop,
    });
    assert!(matches!(
        report.outcome,
        Some(Outcome::SafeStop(StopReason::NoState {
            cycles: 21,
            ever_received: true
        }))
    ));
    assert_eq!(report.cycles, FAULT_AT - 1 + 21);
    assert!(final_status(&report).reason.contains("robot node stopped"));
}

#[test]
fn states_with_a_wrong_fingerprint_are_ignored_counted_and_then_a_safe_stop() {
    let report = corner_run(|k, s| match k {
        k if k < FAULT_AT => Tamper::Publish,
        _ => {
            // Another version of the type: the first fingerprint byte differs.
            let mut bytes = s.encode();
            bytes[0] ^= 0x01;
            Tamper::Bytes(bytes)
        }
    });
    assert!(matches!(
        report.outcome,
        Some(Outcome::SafeStop(StopReason::NoState { cycles: 21, .. }))
    ));
    let last = final_status(&report);
    assert_eq!(last.ignored_wrong_fingerprint, 21);
    assert_eq!(last.ignored_malformed, 0);
    assert!(last.reason.contains("wrong fingerprint"), "{}", last.reason);
    // While running, the status already carried the reason.
    let running = report
        .statuses
        .iter()
        .find(|s| s.ignored_wrong_fingerprint > 0 && s.state != TaskState::SafeStop);
    assert!(running.is_some_and(|s| s.reason.contains("wrong fingerprint")));
}

#[test]
fn pushing_into_an_obstacle_past_the_supervised_force_is_a_safe_stop() {
    // Straight down onto the top of the obstacles3d block (z = 130, sphere
    // r = 10): the `until` is never met, the 5 N envelope is.
    let src = "task press {
  supervise { force < 5 N }
  guarded down {
    move along [0, 0, -1]
    speed 20 mm/s
    until distance >= 300 mm
  }
}";
    let world = world("obstacles3d");
    let mut robot = SimRobot::new(
        &world,
        SimRobotConfig {
            start_mm: Some([210.0, -10.0, 160.0]),
            ..SimRobotConfig::default()
        },
    );
    let mut executor = Executor::new(lower(src), ExecutorConfig::default());
    let mut bus = Bus::new("memq://").expect("memq bus");
    let report = run_lockstep(&mut bus, &mut executor, &mut robot, 10_000, |_, _| {
        Tamper::Publish
    })
    .expect("bus");
    let Some(Outcome::SafeStop(StopReason::OverForce { force_n, limit_n })) = report.outcome else {
        panic!("{:?}", report.outcome)
    };
    // Free stiffness 2 N/mm, 0.02 mm per cycle: 0.04 N per cycle past 5 N.
    assert_eq!(limit_n, 5.0);
    assert!((5.0..5.09).contains(&force_n), "{force_n}");
    // 20 mm of free fall to contact, then 2.5 mm of spring: 22.5 mm at
    // 0.02 mm per cycle ≈ 1125 cycles (± a few for the one-cycle delays).
    assert!((1120..=1132).contains(&report.cycles), "{}", report.cycles);
    assert!(robot.position_mm().z > 140.0 - 1e-6);
    let last = report.statuses.last().expect("a status");
    assert_eq!(last.state, TaskState::SafeStop);
    assert!(last.reason.contains("over-force"), "{}", last.reason);
}

#[test]
fn the_run_is_recorded_as_an_event_log_that_lcm_logplayer_replays() {
    let dir = tempfile::tempdir().expect("tempdir");
    let log = dir.path().join("run.lcmlog");
    let world = world("obstacles2d");
    let mut robot = robot(&world, [0.0; 3], None, 1);
    let mut executor = executor(lower(&example("obstacles2d")));
    let report = {
        let mut bus = Bus::new("memq://").expect("memq bus");
        bus.record(&log).expect("record");
        run_lockstep(&mut bus, &mut executor, &mut robot, 60_000, |_, _| {
            Tamper::Publish
        })
        .expect("bus")
    };
    assert_eq!(report.outcome, Some(Outcome::Done));
    let events: Vec<_> = LogReader::open(&log).expect("log").collect();
    let on = |channel: &'static str| events.iter().filter(move |e| e.channel == channel);
    // One state and one command per cycle, every status.
    assert_eq!(on(channels::ROBOT_STATE).count() as u64, report.cycles);
    assert_eq!(
        on(channels::COMPLIANCE_COMMAND).count() as u64,
        report.cycles
    );
    assert_eq!(on(channels::TASK_STATUS).count(), report.statuses.len());
    let last = on(channels::TASK_STATUS).next_back().expect("a status");
    let last = TaskStatus::decode(&last.data).expect("decodes");
    assert_eq!(
        (last.state, last.task.as_str()),
        (TaskState::Done, "obstacles_2d")
    );

    // Replayed onto a file:// provider (a new log), never the network.
    let replayed = dir.path().join("replayed.lcmlog");
    let out = Command::new("timeout")
        .args(["60", "/usr/bin/lcm-logplayer", "--speed", "1000"])
        .arg(format!("--lcm-url=file://{}?mode=w", replayed.display()))
        .arg(&log)
        .env("LCM_DEFAULT_URL", "memq://")
        .output()
        .expect("lcm-logplayer runs");
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let again: Vec<_> = LogReader::open(&replayed)
        .expect("replayed log")
        .map(|e| (e.channel, e.data))
        .collect();
    let want: Vec<_> = events.into_iter().map(|e| (e.channel, e.data)).collect();
    assert_eq!(again.len(), want.len());
    assert!(again == want, "the replayed log differs");
}

#[test]
fn the_ctrl_c_flag_stops_the_real_time_loop_safely() {
    use std::sync::atomic::{AtomicBool, Ordering};
    use std::sync::Arc;
    let stop = Arc::new(AtomicBool::new(false));
    let set = Arc::clone(&stop);
    let setter = std::thread::spawn(move || {
        std::thread::sleep(std::time::Duration::from_millis(200));
        set.store(true, Ordering::SeqCst);
    });
    // No robot: without the flag the startup watchdog would stop it after 2 s.
    let dir = tempfile::tempdir().expect("tempdir");
    let log = dir.path().join("run.lcmlog");
    let mut executor = executor(lower(&example("obstacles2d")));
    let started = std::time::Instant::now();
    let (outcome, _) = {
        let mut bus = Bus::new("memq://").expect("memq bus");
        bus.record(&log).expect("record");
        phd_runtime::node::run_executor(&mut bus, &mut executor, &stop).expect("bus")
    };
    assert_eq!(outcome, Outcome::SafeStop(StopReason::Interrupted));
    assert!(started.elapsed() < std::time::Duration::from_millis(1500));
    setter.join().expect("setter thread");
    // The final status went out on the bus and into the log.
    let last = LogReader::open(&log)
        .expect("log")
        .filter(|e| e.channel == channels::TASK_STATUS)
        .last()
        .and_then(|e| TaskStatus::decode(&e.data).ok());
    let last = last.expect("a status on the bus");
    assert_eq!(last.state, TaskState::SafeStop);
    assert!(last.reason.contains("interrupted"), "{}", last.reason);
}
