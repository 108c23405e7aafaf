//! The work cell: demonstrations are recorded in the world (teaching) frame,
//! the script is written in the robot's base frame. A placement is a
//! rotation about the vertical then a translation, so gravity, which both
//! frames have along −z, is unchanged.

use nalgebra::{Rotation3, Vector3};
use phd_demo::{Demonstration, Sample};

/// `x_base = Rz(yaw) · x_world + origin`.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Placement {
    pub origin_mm: [f64; 3],
    pub yaw_deg: f64,
}

impl Placement {
    fn rotation(&self) -> Rotation3<f64> {
        Rotation3::from_axis_angle(&Vector3::z_axis(), self.yaw_deg.to_radians())
    }

    /// A world point in the base frame.
    pub fn point(&self, world_mm: [f64; 3]) -> [f64; 3] {
        (self.rotation() * Vector3::from(world_mm) + Vector3::from(self.origin_mm)).into()
    }

    /// A world direction (or force) in the base frame.
    pub fn direction(&self, world: [f64; 3]) -> [f64; 3] {
        (self.rotation() * Vector3::from(world)).into()
    }

    /// The demonstration with positions and forces in the base frame.
    pub fn apply(&self, demo: &Demonstration) -> Demonstration {
        Demonstration {
            name: demo.name.clone(),
            samples: demo
                .samples
                .iter()
                .map(|s| Sample {
                    position_mm: self.point(s.position_mm),
                    force_n: self.direction(s.force_n),
                    ..*s
                })
                .collect(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_quarter_turn_maps_x_to_y_and_keeps_distances() {
        let p = Placement {
            origin_mm: [300.0, -220.0, 70.0],
            yaw_deg: 90.0,
        };
        let a = p.point([0.0, 0.0, 50.0]);
        let b = p.point([440.0, 0.0, 50.0]);
        assert!((a[0] - 300.0).abs() < 1e-9 && (a[1] + 220.0).abs() < 1e-9 && a[2] == 120.0);
        assert!((b[0] - 300.0).abs() < 1e-9 && (b[1] - 220.0).abs() < 1e-9);
        let f = p.direction([0.0, 0.0, -9.81]);
        assert_eq!(f[2], -9.81);
        assert!(f[0].abs() < 1e-12 && f[1].abs() < 1e-12);
    }
}
