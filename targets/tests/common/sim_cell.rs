//! A phd-sim world as the emulator's workcell: the held sphere on the
//! passive wrist (stiffness from the profile), quasi-static contact with
//! Coulomb friction (thesis App. IV), contact input bits from the force the
//! wrist exerts. Lives in the tests so that phd-targets does not depend on
//! the simulator (DESIGN: sim depends on nothing of ours; targets only on
//! the plan).

use nalgebra::{Matrix3, Vector3};
use phd_demo::Misalignment;
use phd_sim::world::{Pose, PoseSpec};
use phd_sim::{Compliance, CompliantRobot, RobotState, World};
use phd_targets::movemaster::emulator::load;
use phd_targets::movemaster::execute::{execute, Workcell};
use phd_targets::movemaster::Command;
use phd_targets::profile::ContactInput;
use phd_targets::Profile;

pub struct SimCell {
    robot: CompliantRobot,
    compliance: Compliance,
    inputs: Vec<ContactInput>,
    last: Option<RobotState>,
    closed: bool,
    /// Where the sphere was when the hand opened after holding it.
    pub released_at: Option<Vector3<f64>>,
    /// Sphere position and wrist force after every move.
    pub trace: Vec<(Vector3<f64>, Vector3<f64>)>,
}

impl Workcell for SimCell {
    fn move_reference(&mut self, reference_mm: Vector3<f64>) {
        let state = self.robot.step(reference_mm, &self.compliance);
        self.trace.push((state.position_mm, state.force_n));
        self.last = Some(state);
    }

    fn input(&self, bit: u8) -> bool {
        let Some(state) = &self.last else {
            return false;
        };
        self.inputs
            .iter()
            .find(|c| c.bit == bit)
            .is_some_and(|c| state.force_n.dot(&Vector3::from(c.direction)) > c.trip_force_n)
    }

    fn grip(&mut self, closed: bool) {
        if self.closed && !closed && self.released_at.is_none() {
            self.released_at = Some(self.robot.position_mm());
        }
        self.closed = closed;
    }
}

/// The lid-on-box world placed in the RV-M1's base frame the way
/// examples/tasks/lid_on_box.phd expects it: the box's near side (world
/// x = 0) at robot x = 325 mm, approached along −x, so turned 180° about z.
/// `y_mm` moves it along y (for a script moved the same way).
pub fn lid_on_box_world(y_mm: f64) -> World {
    let mut world = phd_sim::worlds::builtin("lid_on_box").expect("built-in world");
    world.spec.workpiece.pose = PoseSpec {
        translation_mm: [325.0, y_mm, 0.0],
        rotation_deg: [0.0, 0.0, 180.0],
    };
    world
}

/// The result of one emulated run.
pub struct Trial {
    pub success: bool,
    pub why: String,
    pub trace: Vec<(Vector3<f64>, Vector3<f64>)>,
}

/// Loads and runs a command file against `world` with `misalignment`.
pub fn run(
    file: &str,
    world: &World,
    misalignment: &Misalignment,
    profile: &Profile,
    tool_mm: f64,
) -> Trial {
    let arm = super::arm(tool_mm);
    let loaded = load(file, profile, Some(&arm)).unwrap_or_else(|r| panic!("rejected: {r:?}"));
    let pose: Pose = world.workpiece_pose(misalignment);
    // Start 120 mm high above the first defined position, clear of the box.
    let first = loaded.immediate.iter().find_map(|(_, c)| match c {
        Command::PositionDefine(_, p) => Some(*p),
        _ => None,
    });
    let start = first.map_or([300.0, 0.0, 120.0, -90.0, 0.0], |p| {
        [p[0], p[1], 120.0, p[3], p[4]]
    });
    let mut cell = SimCell {
        robot: CompliantRobot::new(
            world.scene(misalignment),
            Vector3::new(start[0], start[1], start[2]),
        ),
        compliance: Compliance {
            stiffness_n_per_mm: profile.wrist.stiffness_n_per_mm,
            frame: Matrix3::identity(),
        },
        inputs: profile.contact_inputs.clone(),
        last: None,
        closed: false,
        released_at: None,
        trace: Vec::new(),
    };
    let outcome = execute(&loaded, &arm, start, &mut cell, 100_000);
    // The `ED` after the comment `; end: …` is the one that means "done".
    let success_end = file
        .lines()
        .skip_while(|l| !l.starts_with("; end:"))
        .nth(1)
        .and_then(|l| l.split(' ').next())
        .and_then(|n| n.parse::<u32>().ok());
    let goal = pose.apply(&Vector3::from(world.spec.task.goal));
    let tolerance = world.spec.task.goal_tolerance_mm;
    let miss = cell.released_at.map(|p| (p - goal).norm());
    let success = outcome.error.is_none()
        && outcome.ended_at == success_end
        && miss.is_some_and(|m| m <= tolerance);
    Trial {
        trace: cell.trace,
        success,
        why: format!(
            "{outcome:?}, released {:?}, goal {goal:?}, miss {miss:?}",
            cell.released_at
        ),
    }
}
