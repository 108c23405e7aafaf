//! The executor and the simulated robot in one process over `memq://`
//! (lock-step on one bus): the example tasks against the example worlds.
//! What is checked comes from the world's geometry (planes, walls, target),
//! not from a previous run.

#[path = "sim_support/mod.rs"]
mod support;

use nalgebra::Vector3;
use phd_demo::Misalignment;
use phd_runtime::bus::Bus;
use phd_runtime::executor::{Executor, Outcome};
use phd_runtime::node::{run_lockstep, Tamper};
use phd_runtime::sim_robot::{SimRobot, SimRobotConfig};
use support::*;

const MAX_CYCLES: u64 = 120_000;

/// Runs `task` on `world_name`; returns the executor, robot, world and the
/// largest force magnitude the robot felt.
fn run(
    task: &str,
    world_name: &str,
    origin: [f64; 3],
    misalignment: Option<Misalignment>,
    seed: u64,
) -> Run {
    let world = world(world_name);
    let robot = robot(&world, origin, misalignment, seed);
    run_with(task, world, robot)
}

type Run = (Executor, SimRobot, phd_sim::World, f64);

fn run_with(task: &str, world: phd_sim::World, mut robot: SimRobot) -> Run {
    let mut executor = executor(lower(&example(task)));
    let mut bus = Bus::new("memq://").expect("memq bus");
    let mut max_force: f64 = 0.0;
    let report = run_lockstep(&mut bus, &mut executor, &mut robot, MAX_CYCLES, |_, s| {
        max_force = max_force.max(Vector3::from(s.wrench.force_n).norm());
        Tamper::Publish
    })
    .expect("bus");
    assert_eq!(
        report.outcome,
        Some(Outcome::Done),
        "{task}: {:?}",
        report.statuses.last()
    );
    (executor, robot, world, max_force)
}

#[test]
fn obstacle_courses_end_in_their_target_region_without_touching_anything() {
    for (task, target, radius) in [
        ("obstacles2d", [262.0, 204.0, 120.0], 4.0),
        ("obstacles3d", [320.0, 185.0, 40.0], 5.0),
    ] {
        let (executor, _, _, max_force) = run(task, task, [0.0; 3], None, 1);
        let end = executor
            .latest_state()
            .map(|s| Vector3::from(s.pose.position_mm));
        let end = end.expect("a state");
        assert!(
            (end - Vector3::from(target)).norm() <= radius,
            "{task}: {end}"
        );
        // Free motion throughout: any force would be a collision.
        assert!(max_force < 1e-9, "{task}: {max_force} N");
    }
}

/// The corner task's first four contact states, checked against the corner
/// world's surfaces (workpiece frame, sphere radius 12.5 mm): the ramp plane
/// 0.6 y + 0.8 z = −36, the floor z = 0, the side wall x = 40.
#[test]
fn corner_contact_states_end_on_the_world_surfaces_they_name() {
    let aligned = Some(Misalignment::default());
    let random = None;
    for (misalignment, seed) in [(aligned, 0), (random, 1), (random, 2), (random, 3)] {
        let (executor, robot, world, max_force) =
            run("corner", "corner", CORNER_ORIGIN_MM, misalignment, seed);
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
        assert!(
            max_force < 16.0,
            "{m:?}: supervised force exceeded: {max_force}"
        );
        assert_eq!(executor.ended.len(), 6);
    }
}

/// MISMATCH (reported, not bent): the corner task's `across_floor` path was
/// written against the thesis's floor; in examples/worlds/corner.toml it
/// crosses triangular hole A, so the run ends without reaching the world's
/// goal (the back-wall corner, workpiece [27.5, 137.5, 12.5], ± 3 mm).
#[test]
#[ignore = "task/world mismatch: corner.phd across_floor crosses hole A of corner.toml"]
fn corner_ends_at_the_world_goal() {
    let (executor, robot, world, _) = run(
        "corner",
        "corner",
        CORNER_ORIGIN_MM,
        Some(Misalignment::default()),
        0,
    );
    let end = executor
        .latest_state()
        .map(|s| Vector3::from(s.pose.position_mm));
    let end = in_workpiece(&world, &robot, end.expect("a state"));
    assert!(
        (end - Vector3::new(27.5, 137.5, 12.5)).norm() <= 3.0,
        "{end}"
    );
}

/// The lid task approaches the box from +x and slides along its top towards
/// −x; the lid_on_box world has the box's side at x = 0 facing −x and its
/// stop at the +x end: the world, turned 180° about z with its origin at
/// the task's nominal side (x = 325 mm: the path ends 10 mm past contact,
/// lid radius 10 mm), lies under the task. Checked against the box (x 0..120,
/// top z = 80) in the workpiece frame, radius 10 mm.
fn lid_run(seed: u64) -> Run {
    let world = world("lid_on_box");
    let robot = SimRobot::new(
        &world,
        SimRobotConfig {
            world_origin_mm: [325.0, 0.0, 0.0],
            world_yaw_deg: 180.0,
            seed,
            ..Default::default()
        },
    );
    run_with("lid_on_box", world, robot)
}

fn ended_at(
    executor: &Executor,
    robot: &SimRobot,
    world: &phd_sim::World,
    name: &str,
) -> Vector3<f64> {
    let e = executor.ended.iter().find(|e| e.name == name);
    let e = e.unwrap_or_else(|| panic!("{name} did not end"));
    in_workpiece(world, robot, e.position_mm)
}

#[test]
fn lid_on_box_touches_the_side_and_slides_up_to_the_edge() {
    for seed in [0, 1, 2] {
        let (executor, robot, world, max_force) = lid_run(seed);
        let side = ended_at(&executor, &robot, &world, "to_side");
        assert!((side.x + 10.0).abs() < 0.5 && side.z < 80.0, "{side}");
        let up = ended_at(&executor, &robot, &world, "up_side");
        assert!((up.x + 10.0).abs() < 0.5 && up.z > 80.0, "{up}");
        assert!(max_force < 14.0);
        assert_eq!(executor.ended.len(), 6);
    }
}

/// MISMATCH (reported, not bent): `up_side` ends on its velocity predicate
/// as soon as the held sphere starts to roll around the box's edge (about
/// 2 mm above it), so `onto_top` presses against the edge and ends beside
/// the box instead of on its top (z = 80 + 10 mm); `along_top` then ends at
/// once on the side force. The script's thresholds were written for the
/// thesis's lid, not a 10 mm sphere.
#[test]
#[ignore = "task/world mismatch: lid_on_box.phd onto_top ends beside the box in lid_on_box.toml"]
fn lid_on_box_lands_on_the_top() {
    let (executor, robot, world, _) = lid_run(0);
    let top = ended_at(&executor, &robot, &world, "onto_top");
    assert!((top.z - 90.0).abs() < 0.5 && top.x > 0.0, "{top}");
}
