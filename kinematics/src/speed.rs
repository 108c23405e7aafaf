//! Joint speeds a Cartesian tool speed needs at a configuration, against
//! the joints' velocity limits: q̇ = J⁺ v, the least-norm joint speeds that
//! give the tool velocity v (J the geometric Jacobian at the tool point).

use std::fmt;

use nalgebra::{DMatrix, DVector, Vector3};

use crate::chain::{Chain, JointKind};

/// A joint that would have to move faster than its velocity limit.
#[derive(Debug, Clone, PartialEq)]
pub struct SpeedViolation {
    pub joint_index: usize,
    pub joint: String,
    pub kind: JointKind,
    /// Needed speed magnitude (rad/s or mm/s).
    pub needed: f64,
    /// The URDF velocity limit (rad/s or mm/s).
    pub limit: f64,
}

impl fmt::Display for SpeedViolation {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if self.kind.is_rotary() {
            write!(
                f,
                "joint `{}` would need {:.1}°/s, limit {:.1}°/s",
                self.joint,
                self.needed.to_degrees(),
                self.limit.to_degrees()
            )
        } else {
            write!(
                f,
                "joint `{}` would need {:.1} mm/s, limit {:.1} mm/s",
                self.joint, self.needed, self.limit
            )
        }
    }
}

/// The joint speeds for one tool velocity at one configuration.
#[derive(Debug, Clone, PartialEq)]
pub struct JointSpeeds {
    /// Signed joint speeds (rad/s or mm/s), one per joint.
    pub speeds: Vec<f64>,
    /// |speed| / limit per joint (`None` where the URDF gives no limit).
    pub ratios: Vec<Option<f64>>,
    /// The joint with the largest ratio above 1, if any.
    pub worst: Option<SpeedViolation>,
    /// Part of the requested tool velocity the joints cannot produce here
    /// (a singularity, or an angular velocity a 5-axis arm cannot make):
    /// linear in mm/s.
    pub unattainable_mm_per_s: f64,
    /// Angular part of the unattainable velocity, rad/s.
    pub unattainable_rad_per_s: f64,
}

impl JointSpeeds {
    /// True when every joint with a limit stays within it.
    pub fn within_limits(&self) -> bool {
        self.worst.is_none()
    }
}

/// Singular values below this fraction of the largest are treated as zero.
const RANK_TOLERANCE: f64 = 1e-9;

impl Chain {
    /// Joint speeds giving the tool point the linear velocity
    /// `linear_mm_per_s` (base frame) and, if given, the angular velocity
    /// `angular_rad_per_s`; without one, orientation is left free.
    pub fn joint_speeds_for(
        &self,
        q: &[f64],
        linear_mm_per_s: Vector3<f64>,
        angular_rad_per_s: Option<Vector3<f64>>,
    ) -> JointSpeeds {
        let (_, columns) = self.jacobian(q);
        let rows = if angular_rad_per_s.is_some() { 6 } else { 3 };
        let j = DMatrix::from_fn(rows, self.dof(), |r, c| columns[c][r]);
        let w = angular_rad_per_s.unwrap_or_else(Vector3::zeros);
        let v = DVector::from_fn(
            rows,
            |r, _| if r < 3 { linear_mm_per_s[r] } else { w[r - 3] },
        );
        let svd = j.clone().svd(true, true);
        let max_sv = svd.singular_values.max();
        let speeds = svd
            .solve(&v, (max_sv * RANK_TOLERANCE).max(1e-15))
            .map(|s| s.iter().copied().collect::<Vec<f64>>())
            .unwrap_or_else(|_| vec![0.0; self.dof()]);
        let made = &j * DVector::from_column_slice(&speeds);
        let miss = v - made;
        let unattainable_mm_per_s = miss.rows(0, 3).norm();
        let unattainable_rad_per_s = if rows == 6 {
            miss.rows(3, 3).norm()
        } else {
            0.0
        };
        let ratios: Vec<Option<f64>> = self
            .joints
            .iter()
            .zip(&speeds)
            .map(|(jt, s)| jt.velocity_limit.map(|l| s.abs() / l))
            .collect();
        let worst = ratios
            .iter()
            .enumerate()
            .filter_map(|(i, r)| r.filter(|r| *r > 1.0).map(|r| (i, r)))
            .max_by(|a, b| a.1.total_cmp(&b.1))
            .and_then(|(i, _)| {
                let jt = &self.joints[i];
                jt.velocity_limit.map(|limit| SpeedViolation {
                    joint_index: i,
                    joint: jt.name.clone(),
                    kind: jt.kind,
                    needed: speeds[i].abs(),
                    limit,
                })
            });
        JointSpeeds {
            speeds,
            ratios,
            worst,
            unattainable_mm_per_s,
            unattainable_rad_per_s,
        }
    }

    /// The fastest tool speed along `direction` (base frame, any length) at
    /// `q` that keeps every joint within its velocity limit, mm/s; `None`
    /// when no joint on the way has a limit. Orientation is left free.
    pub fn max_tool_speed_mm_per_s(&self, q: &[f64], direction: Vector3<f64>) -> Option<f64> {
        let unit = direction.try_normalize(1e-12)?;
        // Joint speeds are linear in the tool speed, so scale 1 mm/s.
        let per_unit = self.joint_speeds_for(q, unit, None);
        self.joints
            .iter()
            .zip(&per_unit.speeds)
            .filter_map(|(jt, s)| jt.velocity_limit.map(|l| l / s.abs().max(1e-300)))
            .min_by(f64::total_cmp)
    }
}
