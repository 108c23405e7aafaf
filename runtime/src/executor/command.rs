//! The impedance set-point of a subtask: stiffness picked inside the plan's
//! bounds, the nominal force in the compliance frame, damping, and the
//! frame's pose, as a `compliance_command_t`.

use nalgebra::{Rotation3, UnitQuaternion, Vector3};
use phd_compiler::plan::Compliance;

use crate::messages::{ComplianceCommand, ComplianceFrame, Pose};

/// The compliance of a subtask, in its frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Impedance {
    pub frame: ComplianceFrame,
    /// Columns: the frame's axes in world coordinates.
    pub rotation: Rotation3<f64>,
    pub stiffness_n_per_mm: [f64; 3],
    /// Along the frame's axes.
    pub nominal_force_n: [f64; 3],
}

impl Impedance {
    /// Free motion: stiff and isotropic in the base frame, no force.
    pub fn free(stiffness_n_per_mm: f64) -> Self {
        Impedance {
            frame: ComplianceFrame::Base,
            rotation: Rotation3::identity(),
            stiffness_n_per_mm: [stiffness_n_per_mm; 3],
            nominal_force_n: [0.0; 3],
        }
    }

    /// A `comply` block: a stiffness inside each axis' bounds (eq. 3.26,
    /// 3.29, 3.33 are checked upstream; `pick` stays inside them) and fⁿ
    /// (eq. 3.32) turned from world into frame coordinates.
    pub fn of(compliance: &Compliance) -> Self {
        let r = compliance.rotation;
        let f_world = compliance.nominal_force_n.unwrap_or_else(Vector3::zeros);
        let f_frame = r.inverse() * f_world;
        Impedance {
            frame: ComplianceFrame::Contact,
            rotation: r,
            stiffness_n_per_mm: compliance.stiffness.map(|s| s.pick()),
            nominal_force_n: [f_frame.x, f_frame.y, f_frame.z],
        }
    }

    /// The same stiffness with no force to hold (a safe stop).
    pub fn relaxed(self) -> Self {
        Impedance {
            nominal_force_n: [0.0; 3],
            ..self
        }
    }
}

/// Critical damping of a 1 kg effective tool mass, N·s/mm: c = 2√(k m) with
/// k in N/m, over 1000 for N·s/mm. A real robot tunes its own; the quasi-
/// static simulated robot ignores it.
fn damping_n_s_per_mm(k_n_per_mm: f64) -> f64 {
    2.0 * (k_n_per_mm * 1000.0).sqrt() / 1000.0
}

/// Rotation stays stiff: the thesis tasks are translation only (§3.1).
const ROTATIONAL_STIFFNESS_N_MM_PER_RAD: f64 = 5.0e4;

/// The command for one cycle.
pub fn command(
    time_us: i64,
    sequence: i64,
    reference_mm: Vector3<f64>,
    frame_origin_mm: Vector3<f64>,
    impedance: &Impedance,
    gripper_closed: bool,
) -> ComplianceCommand {
    let q = UnitQuaternion::from_rotation_matrix(&impedance.rotation);
    ComplianceCommand {
        time_us,
        sequence,
        reference: Pose::at([reference_mm.x, reference_mm.y, reference_mm.z]),
        frame: impedance.frame,
        frame_pose: Pose {
            position_mm: [frame_origin_mm.x, frame_origin_mm.y, frame_origin_mm.z],
            orientation_wxyz: [q.w, q.i, q.j, q.k],
        },
        stiffness_n_per_mm: impedance.stiffness_n_per_mm,
        rotational_stiffness_n_mm_per_rad: [ROTATIONAL_STIFFNESS_N_MM_PER_RAD; 3],
        damping_n_s_per_mm: impedance.stiffness_n_per_mm.map(damping_n_s_per_mm),
        nominal_force_n: impedance.nominal_force_n,
        gripper_closed,
        executor_id: 0,
        release: false,
    }
}

/// The frame rotation a command's `frame_pose` carries.
pub fn rotation_of(pose: &Pose) -> Rotation3<f64> {
    let [w, x, y, z] = pose.orientation_wxyz;
    UnitQuaternion::from_quaternion(nalgebra::Quaternion::new(w, x, y, z)).to_rotation_matrix()
}

#[cfg(test)]
mod tests {
    use super::*;
    use phd_compiler::plan::{FrameKind, StiffnessRange};

    #[test]
    fn nominal_force_is_sent_in_frame_axes_and_round_trips_through_the_quaternion() {
        // Frame rotated 90° about z: frame x = world y, frame y = world -x.
        let r = Rotation3::from_axis_angle(&Vector3::z_axis(), std::f64::consts::FRAC_PI_2);
        let c = Compliance {
            frame: FrameKind::Surface,
            rotation: r,
            stiffness: [
                StiffnessRange {
                    min_n_per_mm: Some(0.8),
                    max_n_per_mm: Some(3.2),
                },
                StiffnessRange {
                    min_n_per_mm: None,
                    max_n_per_mm: Some(1.2),
                },
                StiffnessRange::default(),
            ],
            // 6 N along world -x = along frame +y.
            nominal_force_n: Some(Vector3::new(-6.0, 0.0, 0.0)),
        };
        let imp = Impedance::of(&c);
        assert!((imp.nominal_force_n[1] - 6.0).abs() < 1e-12);
        assert!(imp.nominal_force_n[0].abs() < 1e-12 && imp.nominal_force_n[2].abs() < 1e-12);
        // Geometric middle of [0.8, 3.2] is 1.6; an upper bound alone is used.
        assert!((imp.stiffness_n_per_mm[0] - 1.6).abs() < 1e-12);
        assert_eq!(imp.stiffness_n_per_mm[1], 1.2);
        let cmd = command(1, 2, Vector3::zeros(), Vector3::zeros(), &imp, false);
        let back = rotation_of(&cmd.frame_pose);
        assert!((back.matrix() - r.matrix()).norm() < 1e-12);
        assert_eq!(cmd.frame, ComplianceFrame::Contact);
        // 1 N/mm = 1000 N/m, 1 kg: c = 2·√1000 N·s/m = 0.0632 N·s/mm.
        let free = command(
            0,
            0,
            Vector3::zeros(),
            Vector3::zeros(),
            &Impedance::free(1.0),
            true,
        );
        assert!((free.damping_n_s_per_mm[0] - 0.063_245_553).abs() < 1e-8);
    }
}
