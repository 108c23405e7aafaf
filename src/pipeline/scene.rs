//! `phd scene`: a world's scene for the Drake peer (runtime/peers/): the
//! workpiece misaligned as `phd sim` draws it for a seed, in the robot base
//! frame (phd_sim::export), and the arm's start configuration: the joint
//! values that put the tool at the task's start, pointing down, by this
//! project's inverse kinematics of the URDF the peer simulates.

use super::coded::{bad_robot_model, fail, read_robot_model};
use anyhow::Result;
use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};
use phd_compiler::diagnostics::Code;
use phd_demo::PlacementOverride;
use phd_eval::cell::Cell;
use phd_kinematics::{IkOptions, IkOutcome, IkTarget, RobotModel};
use phd_sim::export::SceneExport;
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};

/// What `phd scene` writes: the scene and the robot it is for.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SceneFile {
    #[serde(flatten)]
    pub scene: SceneExport,
    pub robot: RobotStart,
}

/// The arm the scene is for and where it starts.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RobotStart {
    pub urdf: PathBuf,
    pub base_link: String,
    pub tip_link: String,
    pub joint_names: Vec<String>,
    /// The tool point at the task's start, the tool's z axis down.
    pub start_joint_positions_rad: Vec<f64>,
}

/// What to export.
#[derive(Debug, Clone)]
pub struct SceneRequest<'a> {
    /// A built-in world's name or a world file.
    pub world: &'a str,
    /// The misalignment seed, drawn as `phd sim-robot --seed` draws it.
    pub seed: u64,
    /// Parts of the placement given over the world's placement for the
    /// robot (`WorldSpec::placement_for` the URDF's robot name).
    pub placement: PlacementOverride,
    pub urdf: &'a Path,
    pub base: Option<&'a str>,
    pub tip: Option<&'a str>,
}

/// The scene of `request`.
pub fn export(request: &SceneRequest) -> Result<SceneFile> {
    let (world, _) = crate::pipeline::world::resolve(request.world)?;
    let model = read_robot_model(request.urdf)?;
    let mut cell = Cell::of(world);
    cell.placement = request
        .placement
        .over(cell.world.spec.placement_for(Some(model.name())));
    let misalignment = cell.misalignment(request.seed);
    let robot = ArmModel {
        urdf: request.urdf,
        model: &model,
        base: request.base,
        tip: request.tip,
    };
    scene_at(&cell.world, &misalignment, &cell.placement, &robot)
}

/// The robot a scene is for, parsed.
#[derive(Debug, Clone, Copy)]
pub struct ArmModel<'a> {
    pub urdf: &'a Path,
    pub model: &'a RobotModel,
    pub base: Option<&'a str>,
    pub tip: Option<&'a str>,
}

/// The scene of `world` with its workpiece at `misalignment` (a
/// demonstration's own draw, say), placed by `placement`, for `robot`.
pub fn scene_at(
    world: &phd_sim::World,
    misalignment: &phd_demo::Misalignment,
    placement: &phd_demo::Placement,
    robot: &ArmModel,
) -> Result<SceneFile> {
    let scene = phd_sim::export::scene(world, misalignment, placement);
    let robot = start(robot, &scene)?;
    Ok(SceneFile { scene, robot })
}

fn start(request: &ArmModel, scene: &SceneExport) -> Result<RobotStart> {
    let model = request.model;
    let chain = model
        .chain(request.base, request.tip)
        .map_err(|e| bad_robot_model(request.urdf, e))?;
    let down = UnitQuaternion::from_axis_angle(&Vector3::x_axis(), std::f64::consts::PI);
    let pose = Isometry3::from_parts(Translation3::from(Vector3::from(scene.start_mm)), down);
    let q = match chain.inverse_kinematics(&IkTarget::pose_mm(&pose), &IkOptions::default()) {
        IkOutcome::Reachable(s) => s.joints,
        IkOutcome::Unreachable(why) => {
            return fail(
                Code::Unreachable,
                request.urdf.display(),
                format!(
                    "the task's start {:?} mm with the tool down is not reachable: {why}",
                    scene.start_mm
                ),
            )
        }
    };
    Ok(RobotStart {
        urdf: request.urdf.to_path_buf(),
        base_link: chain.base_link.clone(),
        tip_link: chain.tip_link.clone(),
        joint_names: chain.joint_names().iter().map(|s| s.to_string()).collect(),
        start_joint_positions_rad: q,
    })
}
