//! Recovery after a failure, executor and simulated robot in lock-step on
//! the corner world: the sphere is brought onto the ramp and pressed on it
//! (6 N along its normal) while it slides, and each kind of failure is made
//! to happen there for real: over-force (a supervise limit below the
//! sliding force), a guard timeout, a stale robot state, and lost contact
//! (sliding off the ramp's end). Each runs the subtask's `on failure`
//! (retract along −normal) and must end with the sphere clear of the ramp,
//! measured against the world's own geometry (the placed, misaligned
//! pieces), not against what the executor reports. A recovery that drives
//! into the ramp ends in a plain safe stop.

#[path = "sim_support/mod.rs"]
mod support;

use nalgebra::Vector3;
use phd_eval::lockstep::{run_lockstep, LockstepReport, Tamper};
use phd_eval::sim_robot::SimRobot;
use phd_runtime::bus::Bus;
use phd_runtime::executor::recovery::FailureKind;
use phd_runtime::executor::{Executor, ExecutorConfig, Outcome};
use phd_runtime::messages::{RobotState, TaskState};
use phd_runtime::safety::StopReason;
use support::*;

/// Tuning seeds (1000–1999): each scenario runs on these misalignments.
const SEEDS: [u64; 2] = [1003, 1011];

/// The corner approach, then a press on the ramp that moves along `motion`.
fn script(force_limit_n: f64, motion: &str, stiffness: &str, recovery: &str) -> String {
    script_at(force_limit_n, motion, 15.0, stiffness, recovery)
}

fn script_at(
    force_limit_n: f64,
    motion: &str,
    speed_mm_s: f64,
    stiffness: &str,
    recovery: &str,
) -> String {
    format!(
        "task recover_on_ramp {{
  robot rv_m1
  tool sphere_gripper at [0, 0, 105] mm

  supervise {{
    force < {force_limit_n} N
    speed < 150 mm/s
  }}

  guarded approach {{
    path [[250, -60, 200], [230, -104, 151], [230, -156, 82]] mm buffer 2.5 mm
    speed 40 mm/s
    until force along [0, -0.6, -0.8] > 2.4 N
  }}

  guarded press {{
    comply in surface(normal [0, -0.6, -0.8], direction [0, 0.8, -0.6]) {{
      stiffness {stiffness}
      force 6 N along normal
    }}
    move along {motion}
    speed {speed_mm_s} mm/s
    until distance >= 200 mm
    on failure {{
      {recovery}
    }}
  }}
}}
"
    )
}

const DOWN: &str = "[0, 0.8, -0.6]";
const SOFT: &str = "z = 0.8 N/mm, y <= 0.22 N/mm";
const RETRACT: &str = "retract 15 mm along -normal at 20 mm/s";

struct Run {
    report: LockstepReport,
    executor: Executor,
    robot: SimRobot,
    world: phd_sim::World,
}

fn run(
    src: &str,
    config: ExecutorConfig,
    seed: u64,
    tamper: impl FnMut(u64, &RobotState) -> Tamper,
) -> Run {
    let world = world("corner");
    let mut robot = robot(&world, CORNER_ORIGIN_MM, None, seed);
    let mut executor = Executor::new(lower(src), config);
    let mut bus = Bus::new("memq://").expect("memq bus");
    let report = run_lockstep(&mut bus, &mut executor, &mut robot, 60_000, tamper).expect("bus");
    Run {
        report,
        executor,
        robot,
        world,
    }
}

/// The sphere's clearance from the ramp at a base-frame point: the signed
/// distance from its centre to the placed ramp polyhedron, less its radius.
fn ramp_clearance_mm(r: &Run, base_mm: Vector3<f64>) -> f64 {
    let pose = r.world.workpiece_pose(&r.robot.misalignment());
    let pieces = r.world.placed_pieces(&pose);
    let index = r
        .world
        .pieces
        .iter()
        .position(|p| p.name == "ramp")
        .expect("the corner world has a ramp");
    let centre = r.robot.to_world(base_mm);
    pieces[index].closest(&centre).distance - r.world.spec.sphere_radius_mm
}

/// The recovery ran for `kind`, started in contact with the ramp (or, lost
/// contact, just off it), and ended with the sphere clear of it by `clear`
/// mm or more, no force, the task status RECOVERED naming the failure.
fn assert_recovered(r: &Run, kind: FailureKind, clear_mm: f64) {
    let rec = r.executor.recovery().expect("a recovery ran");
    assert_eq!(rec.failure.kind, kind, "{rec:?}");
    assert_eq!(rec.failure.subtask, "press");
    assert!(rec.finished && rec.stopped.is_none(), "{rec:?}");
    assert!(
        matches!(r.report.outcome, Some(Outcome::Recovered { .. })),
        "{:?}",
        r.report.outcome
    );
    let at_failure = ramp_clearance_mm(r, rec.failure.position_mm);
    let end = r.robot.position_mm();
    let after = ramp_clearance_mm(r, end);
    eprintln!(
        "{}: clearance {at_failure:.2} mm at the failure, {after:.2} mm after; peak force in recovery {:.2} N; did {}",
        kind.name(),
        rec.peak_force_n,
        rec.summary()
    );
    if kind != FailureKind::LostContact {
        assert!(
            at_failure < 1.0,
            "not in contact at the failure: {at_failure} mm"
        );
    }
    assert!(after >= clear_mm, "{after:.2} mm from the ramp");
    let state = r.executor.latest_state().expect("a state");
    assert!(
        Vector3::from(state.wrench.force_n).norm() < 0.6,
        "{state:?}"
    );
    let status = r.report.statuses.last().expect("a status");
    assert_eq!(status.state, TaskState::Recovered, "{status:?}");
    assert!(status.failure.contains(kind.name()), "{}", status.failure);
    assert!(
        status.failure.contains("retracted 15 mm"),
        "{}",
        status.failure
    );
    assert!(
        r.report
            .statuses
            .iter()
            .any(|s| s.state == TaskState::Recovering),
        "RECOVERING was never published"
    );
}

#[test]
fn over_force_retracts_off_the_ramp() {
    // Pressing 6 N while sliding with friction 0.45 is 6.6 N in all: over
    // a 6.3 N limit as soon as the sphere slides.
    for seed in SEEDS {
        let r = run(
            &script(6.3, DOWN, SOFT, RETRACT),
            ExecutorConfig::default(),
            seed,
            |_, _| Tamper::Publish,
        );
        assert_recovered(&r, FailureKind::OverForce, 12.0);
    }
}

/// A subtask timeout the approach (about 5 s) keeps but the press, down
/// the 52 mm slope at 4 mm/s, does not: it fails 32 mm down, on the ramp.
fn timeout() -> ExecutorConfig {
    ExecutorConfig {
        subtask_timeout_s: 8.0,
        ..ExecutorConfig::default()
    }
}

#[test]
fn a_guard_timeout_retracts_off_the_ramp() {
    for seed in SEEDS {
        let src = script_at(16.0, DOWN, 4.0, SOFT, RETRACT);
        let r = run(&src, timeout(), seed, |_, _| Tamper::Publish);
        assert_recovered(&r, FailureKind::GuardTimeout, 12.0);
    }
}

#[test]
fn a_stale_state_waits_for_a_fresh_one_and_retracts() {
    for seed in SEEDS {
        // 0.5 s after the press first reaches 4 N, the robot's state
        // freezes for 100 cycles (the watchdog allows 20), then resumes.
        let mut pressed_at = None;
        let mut frozen = None;
        let r = run(
            &script(16.0, DOWN, SOFT, RETRACT),
            ExecutorConfig::default(),
            seed,
            |k, s| {
                if Vector3::from(s.wrench.force_n).norm() > 4.0 {
                    pressed_at.get_or_insert(k);
                }
                match pressed_at {
                    Some(p) if (p + 500..p + 600).contains(&k) => {
                        Tamper::Replace(*frozen.get_or_insert(*s))
                    }
                    _ => Tamper::Publish,
                }
            },
        );
        assert_recovered(&r, FailureKind::StaleState, 12.0);
    }
}

#[test]
fn lost_contact_at_the_ramps_end_retracts_clear() {
    // Sliding along the ramp (−x) presses until the ramp ends 90 mm on;
    // the sphere then follows its reference, 6 mm into where the ramp
    // was, and the retract takes it 15 mm back up the normal.
    for seed in SEEDS {
        let r = run(
            &script(
                16.0,
                "[-1, 0, 0]",
                "x = 1 N/mm, y = 1 N/mm, z = 1 N/mm",
                RETRACT,
            ),
            ExecutorConfig::default(),
            seed,
            |_, _| Tamper::Publish,
        );
        assert_recovered(&r, FailureKind::LostContact, 5.0);
        // It was lost past the ramp's end: the sphere's centre beyond the
        // end face (workpiece x = −150).
        let rec = r.executor.recovery().expect("a recovery");
        let x = in_workpiece(&r.world, &r.robot, rec.failure.position_mm).x;
        assert!(x < -150.0, "lost at workpiece x = {x:.1} mm");
    }
}

#[test]
fn a_failure_during_the_recovery_is_a_plain_safe_stop() {
    // The retract goes the wrong way, into the ramp: the free-motion
    // spring (2 N/mm) reaches the 16 N limit 8 mm in.
    let wrong = "retract 15 mm along normal at 20 mm/s\n      grip open";
    let src = script_at(16.0, DOWN, 4.0, SOFT, wrong);
    let r = run(&src, timeout(), SEEDS[0], |_, _| Tamper::Publish);
    let Some(Outcome::SafeStop(StopReason::DuringRecovery { reason, failure })) = &r.report.outcome
    else {
        panic!("{:?}", r.report.outcome)
    };
    assert!(
        matches!(**reason, StopReason::OverForce { .. }),
        "{reason:?}"
    );
    assert!(failure.contains("guard timeout"), "{failure}");
    let rec = r.executor.recovery().expect("a recovery");
    assert!(!rec.finished && rec.done.is_empty(), "{rec:?}");
    assert!(rec.peak_force_n >= 16.0, "{}", rec.peak_force_n);
    let status = r.report.statuses.last().expect("a status");
    assert_eq!(status.state, TaskState::SafeStop, "{status:?}");
    assert!(
        status.failure.contains("then stopped"),
        "{}",
        status.failure
    );
    // Still in contact where it stopped: the hold pushes on nothing.
    let end = r.robot.position_mm();
    assert!(ramp_clearance_mm(&r, end) < 1.0);
}
