//! The tool wrench estimated from the arm's external joint torques: neither
//! Drake status carries a Cartesian wrench, so F = sign · (Jᵀ)⁺ τ_ext at the
//! tool point (the sign per vendor: [`ArmKind::tool_wrench_sign`]).

use nalgebra::DVector;

use super::kinematics::{transpose_pseudo_inverse, ToolKinematics};
use super::vendor::ArmKind;
use crate::messages::Wrench;

/// Regularisation of (Jᵀ)⁺, in the Jacobian's mixed units (m, rad): it
/// changes a well-conditioned estimate by (λ/σ_min)² ≈ 1e-8 relative.
pub const WRENCH_DAMPING: f64 = 1e-5;

/// The wrench the tool exerts on its surroundings, base frame, at the tool
/// point: force N, torque N·mm (as `wrench_t`).
pub fn tool_wrench(arm: ArmKind, kin: &ToolKinematics, external_torque_nm: &[f64]) -> Wrench {
    let tau = DVector::from_column_slice(external_torque_nm);
    let f = transpose_pseudo_inverse(&kin.jacobian, WRENCH_DAMPING) * tau * arm.tool_wrench_sign();
    Wrench {
        force_n: [f[0], f[1], f[2]],
        torque_n_mm: [f[3] * 1e3, f[4] * 1e3, f[5] * 1e3],
    }
}
