//! The executor and the simulated robot in one process over `memq://`
//! (lock-step on one bus): the example tasks against the example worlds,
//! each world where its `[placement]` table puts it in the RV-M1 base frame.
//! What is checked comes from the world's geometry (planes, walls, goal),
//! not from a previous run.

#[path = "sim_support/mod.rs"]
mod support;

use support::runs::*;

use nalgebra::Vector3;
use phd_demo::Misalignment;
use support::*;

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

/// Sixteen corners of the 64 of a 6-axis range: a 2^(6-2) fractional
/// factorial design (bits 0-3 free; bit 4 = b0^b1^b2, bit 5 = b1^b2^b3), so
/// each axis is at each bound in 8 runs and every pair of axes meets in all
/// four sign combinations. All 64: `cargo run -p phd-eval --release
/// --example range_corners`.
fn factorial_corners() -> Vec<u32> {
    (0..16u32)
        .map(|i| {
            let b = |k: u32| (i >> k) & 1;
            i | (b(0) ^ b(1) ^ b(2)) << 4 | (b(1) ^ b(2) ^ b(3)) << 5
        })
        .collect()
}

#[test]
fn the_design_is_a_balanced_fraction_of_the_corners() {
    let corners = factorial_corners();
    let mut distinct = corners.clone();
    distinct.sort_unstable();
    distinct.dedup();
    assert_eq!(distinct.len(), 16);
    for k in 0..6 {
        let high = corners.iter().filter(|&&i| (i >> k) & 1 == 1).count();
        assert_eq!(high, 8, "axis {k}");
        for l in 0..k {
            for signs in 0..4u32 {
                let n = corners
                    .iter()
                    .filter(|&&i| ((i >> k) & 1) * 2 + ((i >> l) & 1) == signs)
                    .count();
                assert_eq!(n, 4, "axes {k}, {l}, signs {signs}");
            }
        }
    }
}

/// The contact tasks at sixteen corners of their worlds' misalignment
/// range, where the errors the compliance must absorb are largest.
#[test]
fn contact_tasks_succeed_at_sixteen_corners_of_the_misalignment_range() {
    let corners = factorial_corners();
    let failures: Vec<String> = std::thread::scope(|scope| {
        let runs: Vec<_> = ["corner", "lid_on_box"]
            .into_iter()
            .flat_map(|task| [(task, 0), (task, 1)])
            .map(|(task, half)| {
                let corners = &corners;
                scope.spawn(move || {
                    corners
                        .iter()
                        .skip(half)
                        .step_by(2)
                        .filter_map(|&i| {
                            success(task, Some(range_corner(task, i)), 0)
                                .err()
                                .map(|e| format!("corner {i}: {e}"))
                        })
                        .collect::<Vec<_>>()
                })
            })
            .collect();
        runs.into_iter()
            .flat_map(|r| r.join().unwrap_or_else(|e| std::panic::resume_unwind(e)))
            .collect()
    });
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}
