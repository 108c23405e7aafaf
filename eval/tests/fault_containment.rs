//! Fault containment, executor and simulated robot in lock-step over
//! `memq://`, every message recorded: a missing workpiece, a NaN state, a
//! spoofed sequence, a pose jump, a second executor and command silence.
//! Each ends in a safe stop (or a refusal) with its reason in the final
//! recorded status, and every command on the bus stays inside the
//! workspace envelope; the stopping command holds at the last valid state
//! with no nominal force.

#[path = "sim_support/mod.rs"]
mod support;

use nalgebra::Vector3;
use phd_demo::Misalignment;
use phd_eval::lockstep::{run_lockstep, LockstepReport, Tamper};
use phd_eval::sim_robot::SimRobot;
use phd_runtime::bus::{Bus, LogReader};
use phd_runtime::executor::{Executor, ExecutorConfig, Outcome};
use phd_runtime::messages::{
    channels, ComplianceCommand, Message, RobotState, TaskState, TaskStatus,
};
use phd_runtime::node::drain;
use phd_runtime::robot::Robot;
use phd_runtime::safety::{InvalidState, Reach, StopReason};
use support::*;

/// The fault starts at this cycle, during the corner task's approach.
const FAULT_AT: u64 = 3000;

struct Logged {
    report: LockstepReport,
    commands: Vec<ComplianceCommand>,
    statuses: Vec<TaskStatus>,
    executor: Executor,
    /// The last state the harness let through unchanged before the fault.
    last_good: Option<RobotState>,
    first: Option<RobotState>,
}

fn corner_logged(
    misalignment: Option<Misalignment>,
    tamper: impl FnMut(u64, &RobotState) -> Tamper,
) -> Logged {
    logged(&example("corner"), misalignment, tamper)
}

fn logged(
    script: &str,
    misalignment: Option<Misalignment>,
    mut tamper: impl FnMut(u64, &RobotState) -> Tamper,
) -> Logged {
    let dir = tempfile::tempdir().expect("tempdir");
    let log = dir.path().join("run.lcmlog");
    let world = world("corner");
    let mut robot = robot(&world, CORNER_ORIGIN_MM, misalignment, 7);
    let plan = lower(script);
    let mut executor = Executor::new(
        plan.clone(),
        ExecutorConfig {
            reach: Some(rv_m1_reach(plan.tool_offset_mm)),
            ..ExecutorConfig::default()
        },
    );
    let mut last_good = None;
    let mut first = None;
    let report = {
        let mut bus = Bus::new("memq://").expect("memq bus");
        bus.record(&log).expect("record");
        run_lockstep(&mut bus, &mut executor, &mut robot, 120_000, |k, s| {
            first.get_or_insert(*s);
            let t = tamper(k, s);
            if matches!(t, Tamper::Publish) {
                last_good = Some(*s);
            }
            t
        })
        .expect("bus")
    };
    let events: Vec<_> = LogReader::open(&log).expect("log").collect();
    let commands = events
        .iter()
        .filter(|e| e.channel == channels::COMPLIANCE_COMMAND)
        .map(|e| ComplianceCommand::decode(&e.data).expect("command decodes"))
        .collect();
    let statuses = events
        .iter()
        .filter(|e| e.channel == channels::TASK_STATUS)
        .map(|e| TaskStatus::decode(&e.data).expect("status decodes"))
        .collect();
    Logged {
        report,
        commands,
        statuses,
        executor,
        last_good,
        first,
    }
}

/// The RV-M1's reach (the corner task's robot), from its URDF.
fn rv_m1_reach(tool_offset_mm: Vector3<f64>) -> Reach {
    let path = format!(
        "{}/../targets/robots/rv_m1.urdf",
        env!("CARGO_MANIFEST_DIR")
    );
    let urdf = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{path}: {e}"));
    let chain = phd_kinematics::RobotModel::from_urdf_str(&urdf, None, None)
        .expect("rv_m1 chain")
        .with_tool_offset_mm(tool_offset_mm);
    Reach {
        center_mm: chain.reach_centre_mm(),
        radius_mm: chain.reach_mm(),
    }
}

/// Every command inside the envelope; the last one holds at `at` with no
/// nominal force and releases the robot; the recorded final status is a
/// safe stop whose reason contains `reason`.
fn assert_contained(run: &Logged, at: Vector3<f64>, reason: &str) {
    let workspace = run.executor.workspace().expect("a workspace");
    for c in &run.commands {
        let p = Vector3::from(c.reference.position_mm);
        assert!(workspace.admits(&p), "command at {p} outside {workspace:?}");
    }
    let last = run.commands.last().expect("a command");
    assert_eq!(last.nominal_force_n, [0.0; 3]);
    assert!(last.release);
    let held = Vector3::from(last.reference.position_mm);
    assert!((held - at).norm() < 1e-9, "held at {held}, not {at}");
    let status = run.statuses.last().expect("a recorded status");
    assert_eq!(status.state, TaskState::SafeStop, "{status:?}");
    assert!(status.reason.contains(reason), "{}", status.reason);
}

#[test]
fn a_missing_workpiece_stops_at_the_workspace_wall() {
    // The workpiece 500 mm below where the task expects it: the approach
    // meets nothing and extends along its last segment.
    let gone = Misalignment {
        translation_mm: [0.0, 0.0, -500.0],
        rotation_deg: [0.0; 3],
    };
    let run = corner_logged(Some(gone), |_, _| Tamper::Publish);
    let Some(Outcome::SafeStop(StopReason::OutsideWorkspace { reference_mm, .. })) =
        run.report.outcome
    else {
        panic!("{:?}", run.report.outcome)
    };
    let workspace = run.executor.workspace().expect("a workspace");
    eprintln!(
        "stopped at the reference {reference_mm:?} outside {}",
        workspace.describe()
    );
    // The corner approach ends at [230, −156, 82] heading (0, −0.6, −0.8);
    // the derived box's floor is the lowest plan point (z = 82 less the
    // task's relative moves) minus the 50 mm margin: the reference crossed
    // it, so it is below every plan point by at least 50 mm, and within
    // one cycle's step (20 mm/s · 1 ms) of the wall.
    // The approach's box: its path points and the start, grown by the
    // 50 mm margin and the reference's lead over the tool (16 N supervised
    // over the free stiffness 2 N/mm: 8 mm). The reference left it by less
    // than one cycle's step (40 mm/s · 1 ms), 58 mm past the expected
    // contact rather than 2.8 m.
    let start = Vector3::from(run.first.expect("a state").pose.position_mm);
    let points = [
        start,
        Vector3::new(250.0, -60.0, 200.0),
        Vector3::new(230.0, -104.0, 151.0),
        Vector3::new(230.0, -156.0, 82.0),
    ];
    let r = Vector3::from(reference_mm);
    let out_mm = (0..3)
        .map(|i| {
            let lo = points.iter().map(|p| p[i]).fold(f64::INFINITY, f64::min) - 58.0;
            let hi = points
                .iter()
                .map(|p| p[i])
                .fold(f64::NEG_INFINITY, f64::max)
                + 50.0;
            (lo - r[i]).max(r[i] - hi)
        })
        .fold(f64::NEG_INFINITY, f64::max);
    assert!(out_mm > 0.0 && out_mm < 0.041, "{out_mm} mm out");
    assert_eq!(run.executor.ended.len(), 0, "the approach never ended");
    let last_state = run.executor.latest_state().expect("a state");
    assert_contained(
        &run,
        Vector3::from(last_state.pose.position_mm),
        "workspace",
    );
    // Inside the arm's reach, far from the 2.8 m an unbounded approach
    // reached.
    let reach = run
        .executor
        .workspace()
        .and_then(|w| w.reach)
        .expect("reach");
    let p = Vector3::from(last_state.pose.position_mm);
    assert!((p - reach.center_mm).norm() <= reach.radius_mm, "{p}");
}

#[test]
fn a_declared_workspace_stops_a_missing_workpiece_at_its_floor() {
    // The script's own box: 22 mm below the approach's last point (z = 82),
    // above the approach's derived box (that point less 58 mm), so the
    // declared floor is the wall the approach meets.
    let script = example("corner").replacen(
        "speed < 150 mm/s",
        "speed < 150 mm/s\n    workspace [-1000, -1000, 60] to [1000, 1000, 1000] mm",
        1,
    );
    let checked = phd_compiler::check::check_all(&script, &Default::default());
    assert!(checked.is_empty(), "{checked:?}");
    let gone = Misalignment {
        translation_mm: [0.0, 0.0, -500.0],
        rotation_deg: [0.0; 3],
    };
    let run = logged(&script, Some(gone), |_, _| Tamper::Publish);
    let Some(Outcome::SafeStop(StopReason::OutsideWorkspace { reference_mm, .. })) =
        run.report.outcome
    else {
        panic!("{:?}", run.report.outcome)
    };
    let bounds = run
        .executor
        .workspace()
        .and_then(|w| w.bounds)
        .expect("a box");
    assert_eq!(bounds.min_mm.z, 60.0, "{bounds:?}");
    // Crossed the floor by less than one cycle's step (40 mm/s · 1 ms).
    let below_mm = 60.0 - reference_mm[2];
    assert!(below_mm > 0.0 && below_mm < 0.041, "{below_mm} mm below");
    let last_state = run.executor.latest_state().expect("a state");
    assert_contained(
        &run,
        Vector3::from(last_state.pose.position_mm),
        "workspace",
    );
}

#[test]
fn a_nan_state_is_a_safe_stop_holding_at_the_last_valid_state() {
    let run = corner_logged(None, |k, s| match k {
        k if k < FAULT_AT => Tamper::Publish,
        _ => {
            let mut bad = *s;
            bad.pose.position_mm[0] = f64::NAN;
            Tamper::Replace(bad)
        }
    });
    assert_eq!(
        run.report.outcome,
        Some(Outcome::SafeStop(StopReason::InvalidState(
            InvalidState::NotFinite {
                member: "pose.position_mm"
            }
        )))
    );
    assert_eq!(run.report.cycles, FAULT_AT);
    let good = run.last_good.expect("a good state");
    assert_contained(&run, Vector3::from(good.pose.position_mm), "not finite");
    assert!(run
        .commands
        .iter()
        .all(|c| c.reference.position_mm.iter().all(|x| x.is_finite())));
}

#[test]
fn a_spoofed_sequence_at_another_pose_is_a_fault_not_the_new_truth() {
    let run = corner_logged(None, |k, s| match k {
        k if k < FAULT_AT => Tamper::Publish,
        _ => {
            let mut spoof = *s;
            spoof.sequence = i64::MAX;
            spoof.pose.position_mm[2] += 95.0;
            Tamper::Replace(spoof)
        }
    });
    assert!(
        matches!(
            run.report.outcome,
            Some(Outcome::SafeStop(StopReason::InvalidState(
                InvalidState::SequenceJump { to: i64::MAX, .. }
            )))
        ),
        "{:?}",
        run.report.outcome
    );
    let good = run.last_good.expect("a good state");
    assert_contained(
        &run,
        Vector3::from(good.pose.position_mm),
        "sequence jumped",
    );
}

#[test]
fn a_pose_jump_beyond_the_arms_speed_is_a_fault() {
    let run = corner_logged(None, |k, s| match k {
        k if k < FAULT_AT => Tamper::Publish,
        _ => {
            let mut jump = *s;
            jump.pose.position_mm[1] += 95.0;
            Tamper::Replace(jump)
        }
    });
    let Some(Outcome::SafeStop(StopReason::InvalidState(InvalidState::PoseJump {
        jump_mm,
        allowed_mm,
    }))) = run.report.outcome
    else {
        panic!("{:?}", run.report.outcome)
    };
    // 1 ms at the default 1000 mm/s plus 1 mm of slack.
    assert!((allowed_mm - 2.0).abs() < 1e-9);
    assert!((jump_mm - 95.0).abs() < 1.0, "{jump_mm}");
    let good = run.last_good.expect("a good state");
    assert_contained(&run, Vector3::from(good.pose.position_mm), "pose jumped");
}

/// One robot, two executors on one memq bus in lock-step; the second
/// starts at cycle `second_from`.
fn two_executors(second_from: u64) -> (Executor, Executor, SimRobot, u64) {
    let world = world("corner");
    let mut robot = robot(&world, CORNER_ORIGIN_MM, None, 7);
    let plan = lower(&example("corner"));
    let with_id = |executor_id| {
        Executor::new(
            plan.clone(),
            ExecutorConfig {
                executor_id,
                ..ExecutorConfig::default()
            },
        )
    };
    let (mut first, mut second) = (with_id(11), with_id(22));
    let mut bus = Bus::new("memq://").expect("memq bus");
    let _s = bus.subscribe(channels::ROBOT_STATE).expect("subscribe");
    let _c = bus
        .subscribe(channels::COMPLIANCE_COMMAND)
        .expect("subscribe");
    let mut k = 0;
    while k < 120_000 && first.outcome().is_none() {
        k += 1;
        let t = k as i64 * 1000;
        let state = robot.step(t, 0.001);
        bus.publish(channels::ROBOT_STATE, &state).expect("publish");
        let running_second = k >= second_from;
        drain(&mut bus, |c, d| {
            first.receive(c, d);
            if running_second {
                second.receive(c, d);
            }
            robot.receive(c, d);
        })
        .expect("drain");
        let mut outs = vec![first.cycle(t)];
        if running_second {
            outs.push(second.cycle(t));
        }
        for out in outs {
            if let Some(c) = out.command {
                bus.publish(channels::COMPLIANCE_COMMAND, &c)
                    .expect("publish");
            }
        }
        // A spoofed command under the first executor's id, sequence INT64_MAX.
        if k == second_from + 5 {
            let spoof = ComplianceCommand {
                executor_id: 11,
                sequence: i64::MAX,
                reference: phd_runtime::messages::Pose::at([0.0, 0.0, 0.0]),
                stiffness_n_per_mm: [5.0; 3],
                ..ComplianceCommand::default()
            };
            bus.publish(channels::COMPLIANCE_COMMAND, &spoof)
                .expect("publish");
        }
        drain(&mut bus, |c, d| robot.receive(c, d)).expect("drain");
    }
    (first, second, robot, k)
}

#[test]
fn a_second_executor_is_refused_and_a_spoofed_sequence_locks_nobody_out() {
    let (first, second, robot, _) = two_executors(1000);
    // The second saw the robot obey executor 11 and never commanded it.
    assert_eq!(second.outcome(), Some(&Outcome::Refused { owner: 11 }));
    assert_eq!(robot.gate().refused, 0, "{:?}", robot.gate());
    // The INT64_MAX command was not obeyed and the first finished its task.
    assert_eq!(robot.gate().out_of_sequence, 1);
    assert_eq!(first.outcome(), Some(&Outcome::Done));
    assert_eq!(robot.controller(), Some(11));
}

#[test]
fn a_robot_without_commands_drops_to_a_zero_force_hold() {
    // Press onto the obstacles3d block top (z = 130, r = 10) with 6 N
    // nominal force, then fall silent: after the 100 ms timeout the robot
    // holds where it is and pushes with nothing.
    let world = world("obstacles3d");
    let mut robot = SimRobot::new(
        &world,
        phd_eval::sim_robot::SimRobotConfig {
            start_mm: Some([210.0, -10.0, 140.0]),
            ..Default::default()
        },
    );
    let press = ComplianceCommand {
        executor_id: 5,
        sequence: 1,
        reference: phd_runtime::messages::Pose::at([210.0, -10.0, 140.0]),
        stiffness_n_per_mm: [0.5, 0.5, 0.8],
        nominal_force_n: [0.0, 0.0, -6.0],
        ..ComplianceCommand::default()
    };
    robot.receive(channels::COMPLIANCE_COMMAND, &press.encode());
    let mut state = robot.step(1_000, 0.001);
    for k in 2..=100 {
        state = robot.step(k * 1_000, 0.001);
    }
    assert!((state.wrench.force_n[2] + 6.0).abs() < 1e-6, "{state:?}");
    assert_eq!(state.controller_id, 5);
    for k in 101..=200 {
        state = robot.step(k * 1_000, 0.001);
    }
    // 199 ms after the command: past the timeout.
    assert!(
        Vector3::from(state.wrench.force_n).norm() < 1e-6,
        "{state:?}"
    );
    assert_eq!(state.controller_id, 0);
    assert!((state.pose.position_mm[2] - 140.0).abs() < 1e-6);
}

#[test]
fn two_executors_starting_together_one_controls_the_other_is_refused() {
    // Both command a free robot in the same cycle: the first command it
    // takes wins, the other executor's are refused and it learns so from
    // the next state.
    let (first, second, robot, _) = two_executors(1);
    assert_eq!(second.outcome(), Some(&Outcome::Refused { owner: 11 }));
    assert_eq!(robot.gate().refused, 1, "{:?}", robot.gate());
    assert_eq!(first.outcome(), Some(&Outcome::Done));
}
