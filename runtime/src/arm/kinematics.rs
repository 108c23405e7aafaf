//! The tool pose and Jacobian in SI units (m, rad), from the URDF chain
//! (phd-kinematics speaks mm): what the impedance law and the wrench
//! estimate work in.

use nalgebra::{DMatrix, Isometry3, Translation3};
use phd_kinematics::Chain;

/// The tool's pose (translation in m) and its geometric Jacobian at the
/// tool point in the base frame: 6 × n, rows 0..3 m/s and rows 3..6 rad/s
/// per unit joint speed.
#[derive(Debug, Clone)]
pub struct ToolKinematics {
    pub pose_m: Isometry3<f64>,
    pub jacobian: DMatrix<f64>,
}

const M_PER_MM: f64 = 1e-3;

impl ToolKinematics {
    pub fn at(chain: &Chain, q_rad: &[f64]) -> Self {
        let (pose_mm, columns) = chain.jacobian(q_rad);
        let mut jacobian = DMatrix::zeros(6, columns.len());
        for (i, c) in columns.iter().enumerate() {
            for r in 0..6 {
                jacobian[(r, i)] = if r < 3 { c[r] * M_PER_MM } else { c[r] };
            }
        }
        let pose_m = Isometry3::from_parts(
            Translation3::from(pose_mm.translation.vector * M_PER_MM),
            pose_mm.rotation,
        );
        ToolKinematics { pose_m, jacobian }
    }
}

/// The damped pseudo-inverse `(J Jᵀ + λ² I)⁻¹ J` of `Jᵀ` (6 × n): the
/// least-squares inverse of τ = Jᵀ F, damped near a singularity so that a
/// small singular value does not blow a small torque up into a huge wrench.
pub fn transpose_pseudo_inverse(jacobian: &DMatrix<f64>, damping: f64) -> DMatrix<f64> {
    let jjt = jacobian * jacobian.transpose() + DMatrix::identity(6, 6) * damping * damping;
    match jjt.cholesky() {
        Some(c) => c.solve(jacobian),
        None => DMatrix::zeros(6, jacobian.ncols()),
    }
}
