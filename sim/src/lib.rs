//! Workpiece worlds, contact physics, the simulated human demonstrator and
//! the simulated compliant robot.
//!
//! Architecture invariant: depends on nothing of ours but the demonstration
//! data types (phd-demo); does no file IO (worlds are parsed from strings).

pub mod contact;
pub mod geometry;

pub use contact::{stiffness_in_frame, Contact, Scene, StepResult};
pub use geometry::{ConvexPolyhedron, Vec3};
pub mod demonstrator;
pub mod human;
pub mod path;
mod phase;
pub mod task;
pub mod world;
pub mod worlds;

pub use demonstrator::{csv_metadata, demonstrate, simulate, Simulated};
pub use robot::{Compliance, CompliantRobot, RobotState};
pub use world::World;
pub mod plot;
pub mod robot;
