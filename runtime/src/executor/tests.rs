//! The executor against a hand-computable robot: it follows the reference
//! exactly in free space and meets a rigid floor at z = 0, where the force is
//! the spring K (x_ref − x) (eq. 3.22). Expected cycle counts are worked out
//! from the speed, stiffness and thresholds, not taken from a run.

use super::*;
use crate::messages::{Pose, Wrench};

fn plan(src: &str) -> Plan {
    let parsed = phd_compiler::parse(src);
    match phd_compiler::plan::lower(&parsed.file, src) {
        Ok(plan) => plan,
        Err(e) => panic!("test script does not lower: {e}"),
    }
}

/// One cycle of the floor robot: position follows the command's reference
/// but not below z = 0; force is K (x_ref − x).
fn floor_robot(command: &ComplianceCommand, sequence: i64, gripper_closed: bool) -> RobotState {
    let r = command.reference.position_mm;
    let x = [r[0], r[1], r[2].max(0.0)];
    let k = command.stiffness_n_per_mm[2];
    RobotState {
        time_us: sequence * 1000,
        sequence,
        pose: Pose::at(x),
        wrench: Wrench {
            force_n: [0.0, 0.0, k * (r[2] - x[2])],
            torque_n_mm: [0.0; 3],
        },
        gripper_opening_mm: 0.0,
        gripper_closed,
        controller_id: 0,
    }
}

/// Runs the executor against the floor robot from `start`, at most `max`
/// cycles; returns the outcome and the cycle it ended on.
fn run_floor(executor: &mut Executor, start: [f64; 3], max: u64) -> (Option<Outcome>, u64) {
    let mut state = RobotState {
        sequence: 1,
        pose: Pose::at(start),
        ..RobotState::default()
    };
    for k in 1..=max {
        executor.receive(channels::ROBOT_STATE, &state.encode());
        let out = executor.cycle(k as i64 * 1000);
        if out.outcome.is_some() {
            return (out.outcome, k);
        }
        let Some(command) = out.command else {
            panic!("no command after a state")
        };
        state = floor_robot(&command, k as i64 + 1, command.gripper_closed);
    }
    (None, max)
}

const GUARDED_DOWN: &str = "task down {
  supervise { force < 10 N }
  guarded touch {
    move along [0, 0, -1]
    speed 20 mm/s
    until force along [0, 0, -1] > 3 N
  }
}";

#[test]
fn a_guarded_move_ends_when_the_spring_force_crosses_the_threshold() {
    let mut ex = Executor::new(plan(GUARDED_DOWN), ExecutorConfig::default());
    let (outcome, cycles) = run_floor(&mut ex, [0.0, 0.0, 10.0], 5000);
    assert_eq!(outcome, Some(Outcome::Done));
    // The reference moves 0.02 mm per cycle; the force K·(−z_ref) with
    // K = 2 N/mm pushes down with more than 3 N once z_ref < −1.5 mm: 11.5 mm / 0.02 = 575
    // cycles of motion, the state of cycle k shows the reference of k − 1,
    // and the predicate is read the cycle after: 577.
    assert!((576..=578).contains(&cycles), "{cycles}");
    let ended = &ex.ended[0];
    assert_eq!((ended.name.as_str(), ended.predicate), ("touch", Some(0)));
    assert!(ended.position_mm.z.abs() < 1e-9);
    assert!(ended.force_n.z < -3.0 && ended.force_n.z > -3.05);
}

#[test]
fn pushing_past_the_supervised_force_is_a_safe_stop() {
    // The termination threshold (12 N) lies above the envelope (10 N).
    let src = GUARDED_DOWN.replace("> 3 N", "> 12 N");
    let mut ex = Executor::new(plan(&src), ExecutorConfig::default());
    let (outcome, _) = run_floor(&mut ex, [0.0, 0.0, 10.0], 5000);
    let Some(Outcome::SafeStop(StopReason::OverForce { force_n, limit_n })) = outcome else {
        panic!("{outcome:?}")
    };
    assert_eq!(limit_n, 10.0);
    assert!((10.0..10.1).contains(&force_n));
}

#[test]
fn a_path_without_until_ends_at_its_last_point_and_grips_wait_for_the_gripper() {
    let src = "task p {
  guarded go {
    path [[0, 0, 20], [30, 40, 20]] mm buffer 1 mm
    speed 50 mm/s
  }
  grip close
}";
    let mut ex = Executor::new(plan(src), ExecutorConfig::default());
    let (outcome, cycles) = run_floor(&mut ex, [0.0, 0.0, 10.0], 5000);
    assert_eq!(outcome, Some(Outcome::Done));
    // 10 + 50 mm at 0.05 mm per cycle = 1200 cycles, arrival is read the
    // cycle after; the floor robot closes its gripper at once: 1 more.
    assert!((1200..=1204).contains(&cycles), "{cycles}");
    let end = ex.latest_state().map(|s| Vector3::from(s.pose.position_mm));
    assert!(end.is_some_and(|p| (p - Vector3::new(30.0, 40.0, 20.0)).norm() < 1e-9));
}

#[test]
fn a_robot_that_stops_publishing_trips_the_watchdog_and_commands_a_hold() {
    let config = ExecutorConfig {
        watchdog_cycles: 5,
        ..ExecutorConfig::default()
    };
    let mut ex = Executor::new(plan(GUARDED_DOWN), config);
    let state = RobotState {
        sequence: 1,
        pose: Pose::at([1.0, 2.0, 30.0]),
        ..RobotState::default()
    };
    ex.receive(channels::ROBOT_STATE, &state.encode());
    // The state is 0 cycles old in cycle 1, 5 in cycle 6, 6 in cycle 7.
    for k in 1..=6 {
        assert_eq!(ex.cycle(k).outcome, None, "cycle {k}");
    }
    let out = ex.cycle(7);
    assert!(matches!(
        out.outcome,
        Some(Outcome::SafeStop(StopReason::NoState {
            cycles: 6,
            ever_received: true
        }))
    ));
    let status = out.status.expect("a final status");
    assert_eq!(status.state, TaskState::SafeStop);
    assert!(status.reason.contains("watchdog"), "{}", status.reason);
    // The hold: where the robot last was, nothing pushed.
    let hold = out.command.expect("a hold command");
    assert_eq!(hold.reference.position_mm, [1.0, 2.0, 30.0]);
    assert_eq!(hold.nominal_force_n, [0.0; 3]);
}

#[test]
fn malformed_and_foreign_messages_are_counted_with_the_reason() {
    let mut ex = Executor::new(plan(GUARDED_DOWN), ExecutorConfig::default());
    let good = RobotState {
        sequence: 1,
        ..RobotState::default()
    }
    .encode();
    let mut foreign = good.clone();
    foreign[0] ^= 0x40;
    ex.receive(channels::ROBOT_STATE, &foreign);
    ex.receive(channels::ROBOT_STATE, &good[..good.len() - 3]);
    ex.receive(channels::ROBOT_STATE, &good);
    // Another channel is none of the executor's business.
    ex.receive(channels::TASK_STATUS, &[1, 2, 3]);
    assert_eq!(ex.ignored(), (1, 1));
    let status = ex.cycle(1).status.expect("first status");
    assert_eq!(
        (status.ignored_malformed, status.ignored_wrong_fingerprint),
        (1, 1)
    );
    assert!(status.reason.contains("truncated"), "{}", status.reason);
    assert_eq!(status.state, TaskState::Approach);
}
