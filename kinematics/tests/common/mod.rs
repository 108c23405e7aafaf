//! Shared by the integration tests: the robot files in targets/robots, a
//! seeded generator of joint vectors, and pose errors computed from FK.
#![allow(dead_code)]

use nalgebra::Isometry3;
use phd_kinematics::{Chain, RobotModel};

/// Text of a file in targets/robots (copied into the project, never read
/// from outside it).
pub fn robot_text(file: &str) -> String {
    let path = format!("{}/../targets/robots/{file}", env!("CARGO_MANIFEST_DIR"));
    std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{path}: {e}"))
}

pub fn chain(file: &str, base: Option<&str>, tip: Option<&str>) -> Chain {
    RobotModel::from_urdf_str(&robot_text(file), base, tip)
        .unwrap_or_else(|e| panic!("{file} base {base:?} tip {tip:?}: {e}"))
}

/// SplitMix64, seeded: the same joint vectors on every run.
pub struct Rng(pub u64);

impl Rng {
    pub fn unit(&mut self) -> f64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^= z >> 31;
        (z >> 11) as f64 / (1u64 << 53) as f64
    }

    /// A joint vector uniformly within the limits (±π where unlimited).
    pub fn joints_within(&mut self, chain: &Chain) -> Vec<f64> {
        chain
            .joints()
            .iter()
            .map(|j| {
                let (lo, hi) = if j.lower.is_finite() && j.upper.is_finite() {
                    (j.lower, j.upper)
                } else {
                    (-std::f64::consts::PI, std::f64::consts::PI)
                };
                lo + (hi - lo) * self.unit()
            })
            .collect()
    }
}

/// Position error (mm) and rotation angle (deg) between two poses.
pub fn pose_error(a: &Isometry3<f64>, b: &Isometry3<f64>) -> (f64, f64) {
    let dp = (a.translation.vector - b.translation.vector).norm();
    let dr = (a.rotation.inverse() * b.rotation).angle().to_degrees();
    (dp, dr)
}
