//! A phd-sim world as the emulator's workcell: the held sphere on the
//! passive wrist (stiffness from the profile), quasi-static contact with
//! Coulomb friction (thesis App. IV), contact input bits from the force the
//! wrist exerts. The world stands where its `[placement]` table puts it in
//! the RV-M1 base frame (x_base = Rz(yaw) x_world + origin), as for
//! `phd sim-robot`. Lives in the tests so that phd-targets does not depend on
//! the simulator (DESIGN: sim depends on nothing of ours; targets only on
//! the plan).

use nalgebra::{Matrix3, Vector3};
use phd_demo::Misalignment;
use phd_demo::Placement;
use phd_sim::world::Pose;
use phd_sim::{Compliance, CompliantRobot, RobotState, World};
use phd_targets::movemaster::emulator::load;
use phd_targets::movemaster::execute::{execute, Workcell};
use phd_targets::movemaster::Command;
use phd_targets::profile::ContactInput;
use phd_targets::Profile;

pub struct SimCell {
    /// In the world frame; the emulator speaks the base frame.
    robot: CompliantRobot,
    placement: Placement,
    compliance: Compliance,
    inputs: Vec<ContactInput>,
    last: Option<RobotState>,
    closed: bool,
    /// Where the sphere was when the hand opened after holding it (base).
    pub released_at: Option<Vector3<f64>>,
    /// Sphere position and wrist force after every move (base frame).
    pub trace: Vec<(Vector3<f64>, Vector3<f64>)>,
}

impl SimCell {
    fn to_world(&self, base_mm: Vector3<f64>) -> Vector3<f64> {
        Vector3::from(self.placement.to_world(base_mm.into()))
    }

    fn to_base(&self, world_mm: Vector3<f64>) -> Vector3<f64> {
        Vector3::from(self.placement.to_base(world_mm.into()))
    }
}

/// A base-frame point in the world frame of `world` (its `[placement]`).
pub fn in_world(world: &World, base_mm: Vector3<f64>) -> Vector3<f64> {
    Vector3::from(world.spec.placement.to_world(base_mm.into()))
}

/// The placement's rotation, base from world, as a matrix (the compliance
/// frame's columns).
fn yaw(placement: &Placement) -> Matrix3<f64> {
    let (s, c) = placement.yaw_deg.to_radians().sin_cos();
    Matrix3::new(c, -s, 0.0, s, c, 0.0, 0.0, 0.0, 1.0)
}

impl Workcell for SimCell {
    fn move_reference(&mut self, reference_mm: Vector3<f64>) {
        let mut state = self
            .robot
            .step(self.to_world(reference_mm), &self.compliance);
        state.position_mm = self.to_base(state.position_mm);
        state.force_n = Vector3::from(self.placement.rotate_to_base(state.force_n.into()));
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
            self.released_at = Some(self.to_base(self.robot.position_mm()));
        }
        self.closed = closed;
    }
}

/// The lid-on-box world; its `[placement]` puts the box's near side (world
/// x = 0) at robot x = 325 mm, 120 mm along +y, turned 180° about z.
pub fn lid_on_box_world() -> World {
    phd_sim::worlds::builtin("lid_on_box").expect("built-in world")
}

/// How an emulated run ended.
#[derive(Debug, Clone, PartialEq)]
pub enum Ended {
    /// At the `ED` after `; end:` (the task ran to its end).
    TaskEnd,
    /// At another `ED` (a failure end).
    FailureEnd,
    /// Stopped by a controller error.
    Error(String),
}

/// The result of one emulated run.
pub struct Trial {
    pub success: bool,
    pub ended: Ended,
    pub released_at: Option<Vector3<f64>>,
    pub why: String,
    pub trace: Vec<(Vector3<f64>, Vector3<f64>)>,
}

/// The misalignment of seed `seed`, uniform within the world's range.
pub fn seeded(seed: u64, world: &World) -> Misalignment {
    use rand::{Rng, SeedableRng};
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
    let r = world.spec.workpiece.misalignment;
    Misalignment {
        translation_mm: r.translation_mm.map(|x| rng.random_range(-x..=x)),
        rotation_deg: r.rotation_deg.map(|x| rng.random_range(-x..=x)),
    }
}

/// The 64 corners of the world's misalignment range (± each translation
/// and rotation bound).
pub fn corners(world: &World) -> Vec<Misalignment> {
    let r = world.spec.workpiece.misalignment;
    let bounds = [r.translation_mm, r.rotation_deg].concat();
    (0..64u32)
        .map(|i| {
            let s: Vec<f64> = (0..6)
                .map(|k| {
                    if (i >> k) & 1 == 1 {
                        bounds[k]
                    } else {
                        -bounds[k]
                    }
                })
                .collect();
            Misalignment {
                translation_mm: [s[0], s[1], s[2]],
                rotation_deg: [s[3], s[4], s[5]],
            }
        })
        .collect()
}

/// Loads and runs a command file against `world`, placed by its
/// `[placement]`, with `misalignment` (world frame, about the workpiece).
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
    let placement = world.spec.placement;
    let start_world = Vector3::from(placement.to_world([start[0], start[1], start[2]]));
    let mut cell = SimCell {
        robot: CompliantRobot::new(world.scene(misalignment), start_world),
        placement,
        // The passive wrist's axes are the base axes (columns: world from
        // compliance frame).
        compliance: Compliance {
            stiffness_n_per_mm: profile.wrist.stiffness_n_per_mm,
            frame: yaw(&placement).transpose(),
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
    let goal =
        Vector3::from(placement.to_base(pose.apply(&Vector3::from(world.spec.task.goal)).into()));
    let tolerance = world.spec.task.goal_tolerance_mm;
    let miss = cell.released_at.map(|p| (p - goal).norm());
    let success = outcome.error.is_none()
        && outcome.ended_at == success_end
        && miss.is_some_and(|m| m <= tolerance);
    let ended = match (&outcome.error, outcome.ended_at) {
        (Some((_, e)), _) => Ended::Error(e.clone()),
        (None, at) if at == success_end => Ended::TaskEnd,
        _ => Ended::FailureEnd,
    };
    Trial {
        trace: cell.trace,
        released_at: cell.released_at,
        ended,
        success,
        why: format!(
            "{outcome:?}, released {:?}, goal {goal:?}, miss {miss:?}",
            cell.released_at
        ),
    }
}
