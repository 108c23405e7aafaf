//! Workpiece worlds, contact physics, the simulated human demonstrator and
//! the simulated compliant robot.
//!
//! Code map: `geometry` (convex polyhedra, exact closest points), `contact`
//! (quasi-static sphere contact with Coulomb friction), `world` and `task`
//! (the TOML world format), `misalignment` (where a workpiece lies, and
//! the one draw of it), `worlds` (the embedded example worlds), `export`
//! (a scene for another physics engine, in the robot base frame), `human`,
//! `path`, `phase` and `demonstrator` (the simulated human), `robot` (the
//! compliant robot of App. IV), `plot` (SVG of demonstrations).
//!
//! Architecture invariant: depends on nothing of ours but the demonstration
//! data types (phd-demo); does no file IO (worlds are parsed from strings).

pub mod contact;
pub mod demonstrator;
pub mod error;
pub mod export;
pub mod geometry;
pub mod human;
pub mod misalignment;
pub mod path;
mod phase;
pub mod plot;
pub mod robot;
pub mod task;
pub mod world;
pub mod worlds;

pub use contact::{stiffness_in_frame, Contact, Contacts, Scene, Solver, SolverCounts, StepResult};
pub use demonstrator::{
    csv_metadata, demonstrate, misalignment_of, simulate, simulate_with, HandPhysics, QuasiStatic,
    Simulated,
};
pub use error::WorldError;
pub use geometry::{ConvexPolyhedron, Vec3};
pub use misalignment::MisalignmentRange;
pub use robot::{Compliance, CompliantRobot, RobotState};
pub use world::{World, WorldSpec};
