//! The executor and the simulated robot in one process over `memq://`
//! (lock-step on one bus): the example tasks against the example worlds.
//! What is checked comes from the world's geometry (planes, walls, target),
//! not from a previous run.

#[path = "sim_support/mod.rs"]
mod support;

use nalgebra::Vector3;
use phd_demo::Misalignment;
use phd_runtime::bus::Bus;
use phd_runtime::executor::Outcome;
use phd_runtime::node::{run_lockstep, Tamper};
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
) -> (
    phd_runtime::executor::Executor,
    phd_runtime::sim_robot::SimRobot,
    phd_sim::World,
    f64,
) {
    let world = world(world_name);
    let mut robot = robot(&world, origin, misalignment, seed);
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
            in_workpiece(&world, &robot, CORNER_ORIGIN_MM, e.position_mm)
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
    let end = in_workpiece(&world, &robot, CORNER_ORIGIN_MM, end.expect("a state"));
    assert!(
        (end - Vector3::new(27.5, 137.5, 12.5)).norm() <= 3.0,
        "{end}"
    );
}
