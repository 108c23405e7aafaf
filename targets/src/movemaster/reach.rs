//! Movemaster poses through the robot model: a pose `x, y, z, p, r` is the
//! tool point (mm, base frame) with the tool axis pitched `p` degrees below
//! the horizontal (−90 = pointing down) in the waist's vertical plane. The
//! roll is free about the tool axis, which a 5-axis arm can always honour
//! with its roll joint when the tool points down.

use super::command::Pose;
use nalgebra::{Point3, Rotation3, UnitQuaternion, Vector3};
use phd_kinematics::{Chain, IkOptions, IkOutcome, IkTarget};

/// The robot arm with its tool: inverse and forward kinematics of poses.
#[derive(Debug, Clone)]
pub struct Arm {
    chain: Chain,
}

/// The tool axis (unit, base frame) of a pose.
pub fn tool_axis(pose: &Pose) -> Vector3<f64> {
    let theta = pose[1].atan2(pose[0]);
    let p = pose[3].to_radians();
    Vector3::new(p.cos() * theta.cos(), p.cos() * theta.sin(), p.sin())
}

fn orientation(pose: &Pose) -> UnitQuaternion<f64> {
    let z = tool_axis(pose);
    let theta = pose[1].atan2(pose[0]);
    let radial = Vector3::new(theta.cos(), theta.sin(), 0.0);
    let up = if z.cross(&radial).norm() > 1e-6 {
        radial
    } else {
        Vector3::z()
    };
    UnitQuaternion::from_rotation_matrix(&Rotation3::face_towards(&z, &up))
}

impl Arm {
    /// `chain` from base to flange; the tool is `tool_length_mm` along the
    /// flange z axis (the controller's `TL`).
    pub fn new(chain: Chain, tool_length_mm: f64) -> Arm {
        Arm {
            chain: chain.with_tool_offset_mm(Vector3::new(0.0, 0.0, tool_length_mm)),
        }
    }

    pub fn chain(&self) -> &Chain {
        &self.chain
    }

    /// Joint values (rad) within limits that put the tool at `pose`, or why
    /// not. `seed` (e.g. the previous joints) speeds up small steps.
    pub fn joints_for(&self, pose: &Pose, seed: Option<&[f64]>) -> Result<Vec<f64>, String> {
        let target = IkTarget {
            position_mm: Point3::new(pose[0], pose[1], pose[2]),
            orientation: Some(orientation(pose)),
        };
        let options = IkOptions {
            position_tolerance_mm: 0.01,
            orientation_tolerance_rad: 1e-4,
            attempts: if seed.is_some() { 8 } else { 32 },
            relaxed_attempts: 2,
            seed: seed.map(<[f64]>::to_vec),
            ..IkOptions::default()
        };
        match self.chain.inverse_kinematics(&target, &options) {
            IkOutcome::Reachable(s) => {
                // Independent of the solver: forward kinematics must put the
                // tool point there and the tool axis along the pose's.
                let fk = self.chain.tool_pose_mm(&s.joints);
                let err = (fk.translation.vector - target.position_mm.coords).norm();
                let axis = fk.rotation * Vector3::z();
                let tilt_deg = axis.angle(&tool_axis(pose)).to_degrees();
                if err > 0.1 || tilt_deg > 1.0 {
                    return Err(format!(
                        "the nearest joint values miss the point by {err:.2} mm and tilt the tool {tilt_deg:.1}° off its axis"
                    ));
                }
                Ok(s.joints)
            }
            IkOutcome::Unreachable(u) => Err(u.to_string()),
        }
    }
}
