//! The simulated compliant robot of thesis App. IV: it holds the sphere
//! and acts as a spring `f = K (x_ref − x)` (eq. AIV.1, 3.22) with a diagonal
//! stiffness in a given frame; the part settles quasi-statically against the
//! workpiece with Coulomb friction. The runtime's `phd sim` node steps it at
//! the control rate.

use crate::contact::{stiffness_in_frame, Contacts, Scene, Solver};
use crate::geometry::Vec3;
use crate::world::World;
use nalgebra::Matrix3;
use phd_demo::Misalignment;

/// A compliance: diagonal stiffness along the columns of `frame` (a
/// rotation, world from compliance frame).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Compliance {
    pub stiffness_n_per_mm: [f64; 3],
    pub frame: Matrix3<f64>,
}

/// What the robot senses after a step.
#[derive(Debug, Clone, PartialEq)]
pub struct RobotState {
    /// Gripper (sphere centre) position, world frame, mm.
    pub position_mm: Vec3,
    /// Force the robot exerts on the part, `K (x_ref − x)`, world frame, N
    /// (equal and opposite to what the workpiece exerts on the part).
    pub force_n: Vec3,
    pub contacts: Contacts,
}

/// A compliant robot holding the sphere in a scene.
#[derive(Debug, Clone)]
pub struct CompliantRobot {
    pub scene: Scene,
    position_mm: Vec3,
    reference_mm: Vec3,
    /// Carried from step to step: the contact state changes rarely.
    solver: Solver,
}

impl CompliantRobot {
    /// A robot at rest at `position_mm` (not penetrating), reference there.
    pub fn new(scene: Scene, position_mm: Vec3) -> CompliantRobot {
        CompliantRobot {
            scene,
            position_mm,
            reference_mm: position_mm,
            solver: Solver::default(),
        }
    }

    pub fn position_mm(&self) -> Vec3 {
        self.position_mm
    }

    /// How the contact solver's reuse went so far.
    pub fn solver(&self) -> &Solver {
        &self.solver
    }

    /// Moves the reference to `reference_mm` (in sub-steps of at most 0.5 mm,
    /// so friction sees the path) and settles the part.
    pub fn step(&mut self, reference_mm: Vec3, compliance: &Compliance) -> RobotState {
        let k = stiffness_in_frame(compliance.stiffness_n_per_mm, &compliance.frame);
        let res = self.scene.settle_with(
            &mut self.solver,
            self.position_mm,
            self.reference_mm,
            reference_mm,
            &k,
            0.5,
        );
        self.position_mm = res.position_mm;
        self.reference_mm = reference_mm;
        RobotState {
            position_mm: res.position_mm,
            force_n: -res.environment_force_n,
            contacts: res.contacts,
        }
    }
}

impl World {
    /// The world's pieces placed for a misalignment, as a contact scene.
    pub fn scene(&self, misalignment: &Misalignment) -> Scene {
        let pose = self.workpiece_pose(misalignment);
        Scene {
            pieces: self.placed_pieces(&pose),
            sphere_radius_mm: self.spec.sphere_radius_mm,
            friction: self.spec.friction,
        }
    }
}
