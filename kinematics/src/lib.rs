//! Robot models from URDF: kinematic chains, forward and inverse kinematics,
//! joint and velocity limits.
//!
//! Architecture invariant: depends on nothing of ours; parses URDF text that
//! its caller reads (no file IO here).
//!
//! Units: the URDF is in metres and radians; this API speaks millimetres and
//! radians, and says so in its names (`tool_pose_mm`, `position_mm`). A joint
//! value is radians for a revolute or continuous joint and millimetres for a
//! prismatic one.
//!
//! ```
//! use phd_kinematics::{IkOptions, IkTarget, RobotModel};
//! let urdf = r#"<robot name="one">
//!   <link name="base"/><link name="arm"/>
//!   <joint name="j1" type="revolute">
//!     <parent link="base"/><child link="arm"/><axis xyz="0 0 1"/>
//!     <limit lower="-2" upper="2" effort="1" velocity="2"/>
//!   </joint></robot>"#;
//! let chain = RobotModel::from_urdf_str(urdf, None, None)?
//!     .with_tool_offset_mm([100.0, 0.0, 0.0].into());
//! let p = chain.tool_position_mm(&[std::f64::consts::FRAC_PI_2]);
//! assert!((p.y - 100.0).abs() < 1e-9);
//! let ik = chain.inverse_kinematics(&IkTarget::position_mm(p), &IkOptions::default());
//! assert!(ik.is_reachable());
//! # Ok::<(), phd_kinematics::ModelError>(())
//! ```

mod chain;
mod error;
mod ik;
mod limits;
mod model;
mod reach;
mod segment;
mod solver;
mod source_lines;
mod speed;

/// The largest URDF text read, bytes: a robot model is kilobytes; 16 MiB
/// bounds the time and memory a hostile file can take.
pub const MAX_URDF_BYTES: usize = 16 << 20;
/// The deepest element nesting read (a URDF nests 4 or 5 levels).
pub const MAX_URDF_DEPTH: usize = 64;
/// The most movable joints a chain may have: arms have 5 to 7, a whole
/// humanoid about 60; the inverse kinematics' cost grows with the square
/// of the count (a 20 000-joint chain took minutes to check).
pub const MAX_CHAIN_JOINTS: usize = 64;

pub use chain::{Chain, ChainJoint, JointKind};
pub use error::{ChainCandidate, LinkRole, ModelError};
pub use ik::{DroppedOrientation, IkOptions, IkOutcome, IkSolution, IkTarget, Unreachable};
pub use limits::LimitViolation;
pub use model::RobotModel;
pub use segment::{MoveFailure, MoveSample, SampledMove};
pub use speed::{JointSpeeds, SpeedViolation};
