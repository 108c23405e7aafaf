//! The `comply` law as Cartesian impedance on joint torques (gravity is
//! compensated by the arm's own controller):
//!
//!   F = K (x_ref − x) − D ẋ + fⁿ          (the executor's f = K (x_ref − x) + fⁿ,
//!                                           compliance_command_t, plus damping)
//!   τ = Jᵀ F + (I − Jᵀ J̄ᵀ) (K_q (q₀ − q) − D_q q̇)
//!
//! K, D and fⁿ act along the compliance frame's axes; the rotational part
//! holds the orientation the tool had when the driver started (the tasks
//! are translation only, thesis §3.1, so the executor sends none). D is
//! critical damping 2ζ√(k m) per axis for an effective tool mass m (and
//! inertia for rotation), not the arm's configuration-dependent
//! operational-space inertia, which would need the URDF's link inertias.
//! The null-space term holds the joint posture q₀ the arm started in,
//! without disturbing the tool (J̄ is the damped pseudo-inverse).

use nalgebra::{DMatrix, DVector, Rotation3, UnitQuaternion, Vector3, Vector6};

use super::kinematics::{transpose_pseudo_inverse, ToolKinematics};
use crate::executor::command::rotation_of;
use crate::messages::ComplianceCommand;

/// The driver's own tuning, beside what each command sets.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ArmGains {
    /// Effective translational mass at the tool for critical damping, kg.
    pub effective_mass_kg: f64,
    /// Effective rotational inertia at the tool for critical damping, kg·m².
    pub effective_inertia_kg_m2: f64,
    /// 1 is critical damping.
    pub damping_ratio: f64,
    /// Null-space posture stiffness, N·m/rad.
    pub posture_stiffness_nm_per_rad: f64,
    /// Null-space posture damping, N·m·s/rad.
    pub posture_damping_nm_s_per_rad: f64,
    /// Joint damping of the safe stop (τ = −d q̇), N·m·s/rad.
    pub brake_damping_nm_s_per_rad: f64,
    /// Stiffness that holds the start pose before the first command, N/m.
    pub idle_stiffness_n_per_m: f64,
    /// Rotational stiffness before the first command, N·m/rad.
    pub idle_rotational_stiffness_nm_per_rad: f64,
    /// λ of the null-space projector's pseudo-inverse (m, rad).
    pub singularity_damping: f64,
}

impl Default for ArmGains {
    /// For a 7-axis arm of 15–30 kg at 1 kHz. The command answers a status
    /// one cycle late, so a joint of inertia I is stable only with damping
    /// well below I/Δt: the last wrist joints (I ≈ 1.5e-3 kg·m² with a small
    /// tool) allow about 1 N·m·s/rad. The rotational inertia and the
    /// posture and brake damping are sized for that (a rotational inertia
    /// of 0.05 kg·m² spun the iiwa's joint 7 up to 26 rad/s in 36 ms on
    /// the Drake peer); the translational mass is of the order of both
    /// arms' operational-space inertia in the work cell.
    fn default() -> Self {
        ArmGains {
            effective_mass_kg: 3.0,
            effective_inertia_kg_m2: 0.002,
            damping_ratio: 1.0,
            posture_stiffness_nm_per_rad: 5.0,
            posture_damping_nm_s_per_rad: 0.3,
            brake_damping_nm_s_per_rad: 0.5,
            idle_stiffness_n_per_m: 500.0,
            idle_rotational_stiffness_nm_per_rad: 50.0,
            singularity_damping: 1e-3,
        }
    }
}

/// One cycle's impedance set-point, SI, base frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Setpoint {
    pub reference_m: Vector3<f64>,
    pub orientation: UnitQuaternion<f64>,
    /// Columns: the compliance frame's axes in the base frame.
    pub frame: Rotation3<f64>,
    /// Along the frame's axes, N/m.
    pub stiffness_n_per_m: [f64; 3],
    /// About the frame's axes, N·m/rad.
    pub rotational_stiffness_nm_per_rad: [f64; 3],
    /// Along the frame's axes, N.
    pub nominal_force_n: [f64; 3],
}

impl Setpoint {
    /// The executor's command (mm, N/mm, N·mm/rad) with the orientation to hold.
    pub fn of_command(c: &ComplianceCommand, orientation: UnitQuaternion<f64>) -> Self {
        Setpoint {
            reference_m: Vector3::from(c.reference.position_mm) * 1e-3,
            orientation,
            frame: rotation_of(&c.frame_pose),
            stiffness_n_per_m: c.stiffness_n_per_mm.map(|k| k.max(0.0) * 1e3),
            rotational_stiffness_nm_per_rad: c
                .rotational_stiffness_n_mm_per_rad
                .map(|k| k.max(0.0) * 1e-3),
            nominal_force_n: c.nominal_force_n,
        }
    }

    /// Holding `pose` softly, before any command.
    pub fn hold(kin: &ToolKinematics, gains: &ArmGains) -> Self {
        Setpoint {
            reference_m: kin.pose_m.translation.vector,
            orientation: kin.pose_m.rotation,
            frame: Rotation3::identity(),
            stiffness_n_per_m: [gains.idle_stiffness_n_per_m; 3],
            rotational_stiffness_nm_per_rad: [gains.idle_rotational_stiffness_nm_per_rad; 3],
            nominal_force_n: [0.0; 3],
        }
    }
}

/// Critical damping 2ζ√(k m) of each axis.
fn critical(stiffness: [f64; 3], mass: f64, ratio: f64) -> [f64; 3] {
    stiffness.map(|k| 2.0 * ratio * (k * mass).sqrt())
}

/// A diagonal matrix along `frame`'s axes, in base coordinates.
fn along(frame: &Rotation3<f64>, diagonal: [f64; 3]) -> nalgebra::Matrix3<f64> {
    frame.matrix()
        * nalgebra::Matrix3::from_diagonal(&Vector3::from(diagonal))
        * frame.matrix().transpose()
}

/// The Cartesian wrench the law asks for (force N, moment N·m), base frame,
/// for the tool at `kin.pose_m` moving with `twist` (m/s, rad/s).
pub fn cartesian_wrench(
    kin: &ToolKinematics,
    twist: &Vector6<f64>,
    s: &Setpoint,
    gains: &ArmGains,
) -> Vector6<f64> {
    let v = twist.fixed_rows::<3>(0).into_owned();
    let w = twist.fixed_rows::<3>(3).into_owned();
    let k = along(&s.frame, s.stiffness_n_per_m);
    let d = along(
        &s.frame,
        critical(
            s.stiffness_n_per_m,
            gains.effective_mass_kg,
            gains.damping_ratio,
        ),
    );
    let force = k * (s.reference_m - kin.pose_m.translation.vector) - d * v
        + s.frame * Vector3::from(s.nominal_force_n);
    let kr = along(&s.frame, s.rotational_stiffness_nm_per_rad);
    let dr = along(
        &s.frame,
        critical(
            s.rotational_stiffness_nm_per_rad,
            gains.effective_inertia_kg_m2,
            gains.damping_ratio,
        ),
    );
    // Orientation error as a rotation vector in the base frame.
    let e_rot = (s.orientation * kin.pose_m.rotation.inverse()).scaled_axis();
    let moment = kr * e_rot - dr * w;
    Vector6::new(force.x, force.y, force.z, moment.x, moment.y, moment.z)
}

/// Joint torques (N·m) of the law, before limits.
pub fn joint_torque(
    kin: &ToolKinematics,
    q_rad: &[f64],
    qd_rad_s: &[f64],
    posture_rad: &[f64],
    s: &Setpoint,
    gains: &ArmGains,
) -> DVector<f64> {
    let n = q_rad.len();
    let qd = DVector::from_column_slice(qd_rad_s);
    let twist_dyn = &kin.jacobian * &qd;
    let twist = Vector6::from_iterator(twist_dyn.iter().copied());
    let wrench = cartesian_wrench(kin, &twist, s, gains);
    let jt = kin.jacobian.transpose();
    let task = &jt * DVector::from_column_slice(wrench.as_slice());
    let posture = DVector::from_iterator(
        n,
        (0..n).map(|i| {
            gains.posture_stiffness_nm_per_rad * (posture_rad[i] - q_rad[i])
                - gains.posture_damping_nm_s_per_rad * qd_rad_s[i]
        }),
    );
    let projector: DMatrix<f64> = DMatrix::identity(n, n)
        - &jt * transpose_pseudo_inverse(&kin.jacobian, gains.singularity_damping);
    task + projector * posture
}
