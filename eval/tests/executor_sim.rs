//! The executor and the simulated robot in one process over `memq://`
//! (lock-step on one bus): the example tasks against the example worlds,
//! each world where its `[placement]` table puts it in the RV-M1 base frame.
//! What is checked comes from the world's geometry (planes, walls, goal),
//! not from a previous run.

#[path = "sim_support/mod.rs"]
mod support;

use nalgebra::Vector3;
use phd_demo::Misalignment;
use phd_eval::lockstep::{run_lockstep, Tamper};
use phd_eval::sim_robot::SimRobot;
use phd_runtime::bus::Bus;
use phd_runtime::executor::{Executor, Outcome};
use support::*;

const MAX_CYCLES: u64 = 120_000;

/// The executor, the robot, the world and the largest force magnitude the
/// robot felt.
type Run = (Executor, SimRobot, phd_sim::World, f64);

/// Runs the example `task` against the world of the same name, placed by
/// its `[placement]`; `Err` unless the task ends `Done`.
fn try_run(task: &str, misalignment: Option<Misalignment>, seed: u64) -> Result<Run, String> {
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

fn run(task: &str, misalignment: Option<Misalignment>, seed: u64) -> Run {
    try_run(task, misalignment, seed).unwrap_or_else(|e| panic!("{e}"))
}

/// Where subtask `name` ended: base frame.
fn ended_in_base(executor: &Executor, name: &str) -> Vector3<f64> {
    let e = executor.ended.iter().find(|e| e.name == name);
    e.unwrap_or_else(|| panic!("{name} did not end"))
        .position_mm
}

/// Where subtask `name` ended, in the (misaligned) workpiece frame.
fn ended_at(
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
const FINAL_SUBTASK: [(&str, &str); 4] = [
    ("obstacles2d", "course"),
    ("obstacles3d", "over_obstacle"),
    ("corner", "to_stop"),
    ("lid_on_box", "along_top"),
];

/// Success as the world defines it: the task done, the final subtask's end
/// within the goal tolerance of the world's goal (in the workpiece frame
/// when the goal is given there), the force below the task's `supervise`
/// limit (any force at all in the obstacle courses: free motion).
fn success(task: &str, misalignment: Option<Misalignment>, seed: u64) -> Result<(), String> {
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

#[test]
fn obstacle_courses_end_at_the_world_goal_without_touching_anything() {
    for task in ["obstacles2d", "obstacles3d"] {
        success(task, None, 1).unwrap_or_else(|e| panic!("{e}"));
    }
}

#[test]
fn the_hand_placed_corner_origin_is_the_world_placement() {
    let placement = world("corner").spec.placement;
    assert_eq!(placement.origin_mm, CORNER_ORIGIN_MM);
    assert_eq!(placement.yaw_deg, 0.0);
}

/// The corner task's contact states, checked against the corner world's
/// surfaces (workpiece frame, sphere radius 12.5 mm): the ramp plane
/// 0.6 y + 0.8 z = −36, the floor z = 0, the side wall x = 40, the back
/// wall y = 150, and the goal, the corner of side and back walls.
#[test]
fn corner_contact_states_end_on_the_world_surfaces_they_name() {
    let aligned = Some(Misalignment::default());
    for (misalignment, seed) in [(aligned, 0), (None, 1), (None, 2), (None, 3)] {
        let (executor, robot, world, max_force) = run("corner", misalignment, seed);
        let at = |name: &str| {
            let e = executor.ended.iter().find(|e| e.name == name);
            let e = e.unwrap_or_else(|| panic!("{name} did not end"));
            assert_eq!(e.predicate, Some(0), "{name} ended by its first predicate");
            in_workpiece(&world, &robot, e.position_mm)
        };
        let m = robot.misalignment();
        let ramp = at("approach");
        assert!(
            (0.6 * ramp.y + 0.8 * ramp.z + 23.5).abs() < 0.5,
            "{m:?}: {ramp}"
        );
        let foot = at("down_slope");
        assert!((foot.z - 12.5).abs() < 0.5, "{m:?}: floor {foot}");
        assert!(
            (0.6 * foot.y + 0.8 * foot.z + 23.5).abs() < 0.5,
            "{m:?}: corner {foot}"
        );
        let wall = at("along_corner");
        assert!((wall.x - 27.5).abs() < 0.5, "{m:?}: side wall {wall}");
        let wall_end = at("along_wall");
        assert!((wall_end.x - 27.5).abs() < 0.5 && (wall_end.y - wall.y - 41.0).abs() < 2.0);
        // Across the floor, not into hole A, to the back wall.
        let back = at("across_floor");
        assert!(
            (back.y - 137.5).abs() < 0.5 && (back.z - 12.5).abs() < 0.5,
            "{m:?}: back wall {back}"
        );
        let goal = at("to_stop");
        assert!(
            (goal - Vector3::new(27.5, 137.5, 12.5)).norm() <= world.spec.task.goal_tolerance_mm,
            "{m:?}: goal {goal}"
        );
        assert!(
            max_force < 16.0,
            "{m:?}: supervised force exceeded: {max_force}"
        );
        assert_eq!(executor.ended.len(), 6);
    }
}

/// The lid task approaches the box from +x and slides along its top towards
/// −x; lid_on_box.toml places the box turned 180° about z with its side
/// (world x = 0) at base x = 325 mm. Checked against the box (x 0…120, top
/// z = 80, the stop's face x = 100) in the workpiece frame, radius 10 mm.
#[test]
fn lid_on_box_goes_up_the_side_over_the_edge_onto_the_top_to_the_stop() {
    for seed in [0, 1, 2] {
        let (executor, robot, world, max_force) = run("lid_on_box", None, seed);
        let at = |name: &str| ended_at(&executor, &robot, &world, name);
        let side = at("to_side");
        assert!((side.x + 10.0).abs() < 0.5 && side.z < 80.0, "{side}");
        let up = at("up_side");
        assert!((up.x + 10.0).abs() < 0.5 && up.z > 80.0, "{up}");
        // Clear of the edge (distance > radius) before moving over the top.
        let clear = at("clear_edge");
        assert!(
            (clear - Vector3::new(0.0, clear.y, 80.0)).norm() > 10.0,
            "{clear}"
        );
        let top = at("onto_top");
        assert!((top.z - 90.0).abs() < 0.5 && top.x > 0.0, "{top}");
        let stop = at("along_top");
        assert!(
            (stop.x - 90.0).abs() < 0.5 && (stop.z - 90.0).abs() < 0.5,
            "{stop}"
        );
        assert!(max_force < 14.0, "{max_force} N");
        assert_eq!(executor.ended.len(), 8);
    }
}

/// The success rate of every example over `seeds` misaligned workpieces.
fn success_rates(seeds: u64) -> Vec<(&'static str, u64, Vec<String>)> {
    FINAL_SUBTASK
        .iter()
        .map(|(task, _)| {
            let failures: Vec<String> = (0..seeds)
                .filter_map(|seed| success(task, None, seed).err())
                .collect();
            (*task, seeds - failures.len() as u64, failures)
        })
        .collect()
}

/// Corner `i` of the world's misalignment range: bit k of `i` gives the
/// sign of the k-th bound (translation x, y, z, then rotation x, y, z).
fn range_corner(task: &str, i: u32) -> Misalignment {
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

/// The contact tasks at two corners of their worlds' misalignment range,
/// where the errors the compliance must absorb are largest (+x shift, all
/// else negative, as where corner's `to_stop` once stopped short; and the
/// opposite corner); all 64 in the ignored test below.
#[test]
fn contact_tasks_succeed_at_corners_of_the_misalignment_range() {
    for task in ["corner", "lid_on_box"] {
        for i in [1, 62] {
            success(task, Some(range_corner(task, i)), 0).unwrap_or_else(|e| panic!("{e}"));
        }
    }
}

#[test]
#[ignore = "64 corners per task: run with --ignored --nocapture"]
fn contact_tasks_at_every_corner_of_the_misalignment_range() {
    for task in ["corner", "lid_on_box"] {
        let failures: Vec<String> = (0..64)
            .filter_map(|i| success(task, Some(range_corner(task, i)), 0).err())
            .collect();
        println!("{task}: {}/64 corners succeed", 64 - failures.len());
        assert!(failures.is_empty(), "{}", failures.join("\n"));
    }
}

#[test]
#[ignore = "100 seeds per example: run with --ignored --nocapture for the success rates"]
fn success_rate_of_every_example_over_100_seeds() {
    for (task, ok, failures) in success_rates(100) {
        println!("{task}: {ok}/100 succeed");
        for f in failures.iter().take(3) {
            println!("  {f}");
        }
    }
}
