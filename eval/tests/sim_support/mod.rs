//! Shared by the in-process tests: example tasks and worlds, lowered and
//! built, and simulated robots with the world placed under the task (the
//! tasks are in the RV-M1 base frame, the worlds in their own).
#![allow(dead_code)] // each test binary uses a part

pub mod runs;

use nalgebra::Vector3;
use phd_compiler::plan::Plan;
use phd_demo::Misalignment;
use phd_eval::sim_robot::{SimRobot, SimRobotConfig};
use phd_runtime::executor::{Executor, ExecutorConfig};
use phd_sim::World;

/// The corner world's origin in the RV-M1 base frame, as its `[placement]`
/// table gives it (`executor_sim.rs` checks that they agree), for the tests
/// that place the world by hand; the others take the placement from the
/// world (`placed_robot`). Worked out by hand from the approach: the task's
/// mean ramp contact (10 mm before the path's end [230, −156, 82] along
/// (0, −0.6, −0.8)) is [230, −150, 74]; in the world the sphere (r 12.5)
/// meets the ramp plane 0.6 y + 0.8 z = −36 coming from the demonstrator's
/// via [−60, −106, 126] at [−60, −142.4, 77.4].
pub const CORNER_ORIGIN_MM: [f64; 3] = [290.0, -8.0, -3.0];

pub fn example(name: &str) -> String {
    let path = format!(
        "{}/../examples/tasks/{name}.phd",
        env!("CARGO_MANIFEST_DIR")
    );
    std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{path}: {e}"))
}

pub fn lower(src: &str) -> Plan {
    let parsed = phd_compiler::parse(src);
    phd_compiler::plan::lower(&parsed.file, src).unwrap_or_else(|e| panic!("does not lower: {e}"))
}

pub fn world(name: &str) -> World {
    phd_sim::worlds::builtin(name).unwrap_or_else(|e| panic!("{e}"))
}

pub fn executor(plan: Plan) -> Executor {
    Executor::new(plan, ExecutorConfig::default())
}

pub fn robot(
    world: &World,
    origin: [f64; 3],
    misalignment: Option<Misalignment>,
    seed: u64,
) -> SimRobot {
    SimRobot::new(
        world,
        SimRobotConfig {
            placement: phd_demo::Placement {
                origin_mm: origin,
                yaw_deg: 0.0,
            },
            misalignment,
            seed,
            ..SimRobotConfig::default()
        },
    )
}

/// A simulated robot with `world` where its `[placement]` puts it in the
/// base frame; a random misalignment (seeded) unless one is given.
pub fn placed_robot(world: &World, misalignment: Option<Misalignment>, seed: u64) -> SimRobot {
    let placement = world.spec.placement;
    SimRobot::new(
        world,
        SimRobotConfig {
            placement,
            misalignment,
            seed,
            ..SimRobotConfig::default()
        },
    )
}

/// A world-frame point (the world's `[task]` goal, say) in the base frame.
pub fn in_base(world: &World, world_mm: [f64; 3]) -> Vector3<f64> {
    Vector3::from(world.spec.placement.to_base(world_mm))
}

/// A base-frame point in the (misaligned) workpiece frame.
pub fn in_workpiece(world: &World, robot: &SimRobot, p: Vector3<f64>) -> Vector3<f64> {
    let pose = world.workpiece_pose(&robot.misalignment());
    pose.rotation.transpose() * (robot.to_world(p) - pose.translation)
}
