//! Runs of the example tasks against their worlds, judged by the world's
//! goal: shared by the executor tests and the sweeps in `eval/examples/`.
#![allow(dead_code)] // each user takes a part

use nalgebra::Vector3;
use phd_demo::Misalignment;
use phd_eval::lockstep::{run_lockstep, Tamper};
use phd_eval::sim_robot::SimRobot;
use phd_runtime::bus::Bus;
use phd_runtime::executor::{Executor, Outcome};

use super::*;

pub const MAX_CYCLES: u64 = 120_000;

/// The executor, the robot, the world and the largest force magnitude the
/// robot felt.
pub type Run = (Executor, SimRobot, phd_sim::World, f64);

/// Runs the example `task` against the world of the same name, placed by
/// its `[placement]`; `Err` unless the task ends `Done`.
pub fn try_run(task: &str, misalignment: Option<Misalignment>, seed: u64) -> Result<Run, String> {
    let world = world(task);
    let mut robot = placed_robot(&world, misalignment, seed);
    let mut executor = executor(lower(&example(task)));
    let mut bus = Bus::new("memq://").expect("memq bus");
    let mut max_force: f64 = 0.0;
    let report = run_lockstep(&mut bus, &mut executor, &mut robot, MAX_CYCLES, |_, s| {
        max_force = max_force.max(Vector3::from(s.wrench.force_n).norm());
        Tamper::Publish
    })
    .expect("bus");
    match report.outcome {
        Some(Outcome::Done) => Ok((executor, robot, world, max_force)),
        other => Err(format!("{task}: {other:?}, {:?}", report.statuses.last())),
    }
}

pub fn run(task: &str, misalignment: Option<Misalignment>, seed: u64) -> Run {
    try_run(task, misalignment, seed).unwrap_or_else(|e| panic!("{e}"))
}

/// Where subtask `name` ended: base frame.
pub fn ended_in_base(executor: &Executor, name: &str) -> Vector3<f64> {
    let e = executor.ended.iter().find(|e| e.name == name);
    e.unwrap_or_else(|| panic!("{name} did not end"))
        .position_mm
}

/// Where subtask `name` ended, in the (misaligned) workpiece frame.
pub fn ended_at(
    executor: &Executor,
    robot: &SimRobot,
    world: &phd_sim::World,
    name: &str,
) -> Vector3<f64> {
    in_workpiece(world, robot, ended_in_base(executor, name))
}

/// The subtask at whose end each example has done its work (the part is
/// let go after it, or the task ends): there the tool must be within the
/// world's goal tolerance of its goal.
pub const FINAL_SUBTASK: [(&str, &str); 4] = [
    ("obstacles2d", "course"),
    ("obstacles3d", "over_obstacle"),
    ("corner", "to_stop"),
    ("lid_on_box", "along_top"),
];

/// Success as the world defines it: the task done, the final subtask's end
/// within the goal tolerance of the world's goal (in the workpiece frame
/// when the goal is given there), the force below the task's `supervise`
/// limit (any force at all in the obstacle courses: free motion).
pub fn success(task: &str, misalignment: Option<Misalignment>, seed: u64) -> Result<(), String> {
    let (executor, robot, world, max_force) = try_run(task, misalignment, seed)?;
    let (_, last) = FINAL_SUBTASK
        .iter()
        .find(|(t, _)| *t == task)
        .expect("a task of the table");
    let spec = &world.spec.task;
    let error = if world.spec.workpiece.pieces.is_empty() {
        (ended_in_base(&executor, last) - in_base(&world, spec.goal)).norm()
    } else {
        (ended_at(&executor, &robot, &world, last) - Vector3::from(spec.goal)).norm()
    };
    let force_limit = match task {
        "obstacles2d" | "obstacles3d" => 1e-9,
        "corner" => 16.0,
        _ => 14.0,
    };
    if error > spec.goal_tolerance_mm || max_force >= force_limit {
        return Err(format!(
            "{task} seed {seed} {:?}: {error:.1} mm from the goal, {max_force:.2} N",
            robot.misalignment()
        ));
    }
    Ok(())
}

/// Corner `i` of the world's misalignment range: bit k of `i` gives the
/// sign of the k-th bound (translation x, y, z, then rotation x, y, z).
pub fn range_corner(task: &str, i: u32) -> Misalignment {
    let r = world(task).spec.workpiece.misalignment;
    let bounds = [r.translation_mm, r.rotation_deg].concat();
    let signed: Vec<f64> = (0..6)
        .map(|k| {
            if (i >> k) & 1 == 1 {
                bounds[k]
            } else {
                -bounds[k]
            }
        })
        .collect();
    Misalignment {
        translation_mm: [signed[0], signed[1], signed[2]],
        rotation_deg: [signed[3], signed[4], signed[5]],
    }
}
