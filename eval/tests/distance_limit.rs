//! `limit distance` on a missing workpiece, executor and simulated robot in
//! lock-step on the corner world: the ramp the approach should meet is
//! placed 500 mm below, so its force condition never comes. The approach
//! must fail at its limit — into its `on failure`, or without one into a
//! stop — and never carry the tool farther from where it started than the
//! limit, measured on the robot's own states (the distance from the first
//! one), not on what the executor reports. With the ramp in place the same
//! script ends normally: the limit is no obstacle to the demonstrated task.

#[path = "sim_support/mod.rs"]
mod support;

use nalgebra::Vector3;
use phd_demo::Misalignment;
use phd_eval::lockstep::{run_lockstep, LockstepReport, Tamper};
use phd_runtime::bus::Bus;
use phd_runtime::executor::recovery::FailureKind;
use phd_runtime::executor::{Executor, ExecutorConfig, Outcome};
use phd_runtime::messages::TaskState;
use support::*;

/// A tuning seed (1000–1999) for the robot's sensor noise.
const SEED: u64 = 1004;

/// The corner approach (as examples/tasks/corner.phd has it) with a limit
/// `margin_mm` past its last point, seen from where the robot starts.
fn script(start_mm: Vector3<f64>, margin_mm: f64, recovery: &str) -> (String, f64) {
    let end = Vector3::new(230.0, -156.0, 82.0);
    let limit_mm = ((end - start_mm).norm() + margin_mm).round();
    let src = format!(
        "task missing_ramp {{
  robot rv_m1
  tool sphere_gripper at [0, 0, 105] mm

  supervise {{
    force < 16 N
    speed < 150 mm/s
  }}

  guarded approach {{
    path [[250, -60, 200], [230, -104, 151], [230, -156, 82]] mm buffer 2.5 mm
    speed 40 mm/s
    until force along [0, -0.6, -0.8] > 2.4 N
    limit distance {limit_mm} mm
    {recovery}
  }}
}}
"
    );
    (src, limit_mm)
}

struct Run {
    report: LockstepReport,
    executor: Executor,
    /// The tool point of every state the robot published, base frame.
    positions_mm: Vec<Vector3<f64>>,
    end_mm: Vector3<f64>,
}

fn run(ramp_below_mm: f64, recovery: &str) -> (Run, f64) {
    let world = world("corner");
    let gone = Misalignment {
        translation_mm: [0.0, 0.0, -ramp_below_mm],
        rotation_deg: [0.0; 3],
    };
    let mut robot = robot(&world, CORNER_ORIGIN_MM, Some(gone), SEED);
    let (src, limit_mm) = script(robot.position_mm(), 30.0, recovery);
    let mut executor = Executor::new(lower(&src), ExecutorConfig::default());
    let mut bus = Bus::new("memq://").expect("memq bus");
    let mut positions_mm = Vec::new();
    let report = run_lockstep(&mut bus, &mut executor, &mut robot, 60_000, |_, s| {
        positions_mm.push(Vector3::from(s.pose.position_mm));
        Tamper::Publish
    })
    .expect("bus");
    let end_mm = robot.position_mm();
    let run = Run {
        report,
        executor,
        positions_mm,
        end_mm,
    };
    (run, limit_mm)
}

/// The farthest any state got from the first one, mm.
fn farthest_mm(r: &Run) -> f64 {
    let start = r.positions_mm[0];
    r.positions_mm
        .iter()
        .map(|p| (p - start).norm())
        .fold(0.0, f64::max)
}

#[test]
fn a_missing_ramp_fails_the_approach_at_its_limit_into_the_recovery() {
    let (r, limit_mm) = run(
        500.0,
        "on failure {\n      retract to start at 40 mm/s\n    }",
    );
    let farthest = farthest_mm(&r);
    eprintln!(
        "limit {limit_mm} mm, farthest {farthest:.3} mm, end {:.3} mm from the start; {:?}",
        (r.end_mm - r.positions_mm[0]).norm(),
        r.report.outcome
    );
    // It got to the limit, and no farther than the tool's lag behind its
    // reference when the reference stopped (1 mm).
    assert!(
        farthest >= limit_mm - 0.05 && farthest <= limit_mm + 1.0,
        "{farthest} mm"
    );
    let rec = r.executor.recovery().expect("a recovery ran");
    assert_eq!(rec.failure.kind, FailureKind::DistanceLimit, "{rec:?}");
    assert_eq!(rec.failure.subtask, "approach");
    assert!(rec.finished && rec.stopped.is_none(), "{rec:?}");
    assert!(
        matches!(r.report.outcome, Some(Outcome::Recovered { .. })),
        "{:?}",
        r.report.outcome
    );
    assert_eq!(r.executor.ended.len(), 0, "the approach never ended");
    // Back where it started, as `retract to start` says.
    assert!((r.end_mm - r.positions_mm[0]).norm() < 1.0, "{}", r.end_mm);
    let status = r.report.statuses.last().expect("a status");
    assert_eq!(status.state, TaskState::Recovered, "{status:?}");
    assert!(
        status.failure.contains("distance limit"),
        "{}",
        status.failure
    );
}

#[test]
fn without_a_recovery_a_missing_ramp_stops_the_task_at_the_limit() {
    let (r, limit_mm) = run(500.0, "");
    let farthest = farthest_mm(&r);
    assert!(
        farthest >= limit_mm - 0.05 && farthest <= limit_mm + 1.0,
        "{farthest} mm"
    );
    assert!(r.executor.recovery().is_none());
    let Some(Outcome::Failed(why)) = &r.report.outcome else {
        panic!("{:?}", r.report.outcome)
    };
    assert!(why.contains("limit distance"), "{why}");
    // It holds where it stopped: the last state within the lag of the
    // farthest point.
    let last = *r.positions_mm.last().expect("states");
    assert!(
        (last - r.positions_mm[0]).norm() >= limit_mm - 1.0,
        "{last}"
    );
}

#[test]
fn with_the_ramp_in_place_the_limit_never_fires() {
    let (r, limit_mm) = run(
        0.0,
        "on failure {\n      retract to start at 40 mm/s\n    }",
    );
    assert!(
        matches!(r.report.outcome, Some(Outcome::Done)),
        "{:?}",
        r.report.outcome
    );
    assert!(r.executor.recovery().is_none());
    assert!(farthest_mm(&r) < limit_mm - 20.0, "{}", farthest_mm(&r));
}
