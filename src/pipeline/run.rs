//! What `phd run` needs besides the plan: the arm's reach from its URDF
//! (for the workspace envelope the executor enforces) and an executor id
//! for the control handshake.

use super::coded::{bad_robot_model, fail};
use anyhow::Result;
use nalgebra::Vector3;
use phd_compiler::diagnostics::Code;
use phd_kinematics::RobotModel;
use phd_runtime::safety::Reach;
use std::path::Path;

/// The reach sphere of the chain `base`–`tip` of the URDF at `urdf`, with
/// the task's tool offset: about the arm's fixed centre (the shoulder), the
/// farthest the tool gets within the joint limits (`Chain::reach_mm`).
pub fn reach_of(
    urdf: &Path,
    base: Option<&str>,
    tip: Option<&str>,
    tool_offset_mm: Vector3<f64>,
) -> Result<Reach> {
    let text = std::fs::read_to_string(urdf)
        .map_err(|e| crate::pipeline::coded::unreadable(urdf.as_ref(), &e))?;
    let chain = RobotModel::from_urdf_str(&text, base, tip)
        .map_err(|e| bad_robot_model(urdf, e))?
        .with_tool_offset_mm(tool_offset_mm);
    if chain.joints().is_empty() {
        return fail(
            Code::RobotModel,
            urdf.display(),
            "the chain has no movable joint",
        );
    }
    Ok(Reach {
        center_mm: chain.reach_centre_mm(),
        radius_mm: chain.reach_mm(),
    })
}

/// An executor id unlikely to be another's: the clock's nanoseconds mixed
/// with the process id (never 0, which means "no controller").
pub fn executor_id() -> i64 {
    let nanos = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map_or(0, |d| d.as_nanos() as u64);
    let mixed = (nanos ^ (u64::from(std::process::id()) << 40)).wrapping_mul(0x9e37_79b9_7f4a_7c15);
    (mixed >> 1).max(1) as i64
}
