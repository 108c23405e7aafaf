//! The work cell: demonstrations are recorded in the world (teaching)
//! frame, scripts are written in the robot's base frame. A placement is a
//! rotation about the vertical, then a translation,
//! `x_base = Rz(yaw) · x_world + origin`, so gravity (along −z in both
//! frames) is unchanged. Worlds carry one as their `[placement]` table.

use crate::{Demonstration, Sample};
use serde::{Deserialize, Serialize};

#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Placement {
    /// Where the world's origin lies in the base frame, mm.
    #[serde(default)]
    pub origin_mm: [f64; 3],
    /// The world's rotation about the base z axis, degrees.
    #[serde(default)]
    pub yaw_deg: f64,
}

/// The parts of a placement given on a command line (`--world-origin-mm`,
/// `--world-yaw-deg`), over a world's placement for the robot: each part
/// given replaces the world's, the other stays.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct PlacementOverride {
    pub origin_mm: Option<[f64; 3]>,
    pub yaw_deg: Option<f64>,
}

impl PlacementOverride {
    /// `placement` with the parts given replaced.
    pub fn over(&self, placement: Placement) -> Placement {
        Placement {
            origin_mm: self.origin_mm.unwrap_or(placement.origin_mm),
            yaw_deg: self.yaw_deg.unwrap_or(placement.yaw_deg),
        }
    }
}

impl Placement {
    /// A world-frame direction (or force) in the base frame.
    pub fn rotate_to_base(&self, world: [f64; 3]) -> [f64; 3] {
        let (s, c) = self.yaw_deg.to_radians().sin_cos();
        [
            c * world[0] - s * world[1],
            s * world[0] + c * world[1],
            world[2],
        ]
    }

    /// A world-frame point in the base frame.
    pub fn to_base(&self, world_mm: [f64; 3]) -> [f64; 3] {
        let r = self.rotate_to_base(world_mm);
        [
            r[0] + self.origin_mm[0],
            r[1] + self.origin_mm[1],
            r[2] + self.origin_mm[2],
        ]
    }

    /// A base-frame direction (or force) in the world frame (the inverse
    /// of [`Self::rotate_to_base`]).
    pub fn rotate_to_world(&self, base: [f64; 3]) -> [f64; 3] {
        let (s, c) = self.yaw_deg.to_radians().sin_cos();
        [
            c * base[0] + s * base[1],
            -s * base[0] + c * base[1],
            base[2],
        ]
    }

    /// A base-frame point in the world frame (the inverse of [`Self::to_base`]).
    pub fn to_world(&self, base_mm: [f64; 3]) -> [f64; 3] {
        self.rotate_to_world([
            base_mm[0] - self.origin_mm[0],
            base_mm[1] - self.origin_mm[1],
            base_mm[2] - self.origin_mm[2],
        ])
    }

    /// The demonstration with positions and forces in the base frame.
    pub fn apply(&self, demo: &Demonstration) -> Demonstration {
        Demonstration {
            name: demo.name.clone(),
            samples: demo
                .samples
                .iter()
                .map(|s| Sample {
                    position_mm: self.to_base(s.position_mm),
                    force_n: self.rotate_to_base(s.force_n),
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
    fn a_quarter_turn_maps_x_to_y_keeps_gravity_and_inverts() {
        let p = Placement {
            origin_mm: [300.0, -220.0, 70.0],
            yaw_deg: 90.0,
        };
        let a = p.to_base([0.0, 0.0, 50.0]);
        let b = p.to_base([440.0, 0.0, 50.0]);
        assert!((a[0] - 300.0).abs() < 1e-9 && (a[1] + 220.0).abs() < 1e-9 && a[2] == 120.0);
        assert!((b[0] - 300.0).abs() < 1e-9 && (b[1] - 220.0).abs() < 1e-9);
        let g = p.rotate_to_base([0.0, 0.0, -9.81]);
        assert!(g[0].abs() < 1e-12 && g[1].abs() < 1e-12 && g[2] == -9.81);
        let w = [12.0, -34.0, 56.0];
        let back = p.to_world(p.to_base(w));
        assert!((0..3).all(|i| (back[i] - w[i]).abs() < 1e-9), "{back:?}");
    }

    /// Independent truth: in the plane a rotation by yaw is multiplication
    /// by e^{i·yaw}, so (x + iy)(cos + i sin) + origin is the base point.
    #[test]
    fn the_transform_is_a_rotation_about_z_then_a_translation_and_inverts() {
        let origin_mm = [325.0, 120.0, -3.0];
        for yaw_deg in [0.0, 37.5, 90.0, 180.0, -121.0, 300.0] {
            let p = Placement { origin_mm, yaw_deg };
            let (re, im) = (yaw_deg.to_radians().cos(), yaw_deg.to_radians().sin());
            for w in [[1.0, 0.0, 0.0], [12.0, -34.0, 56.0], [-250.0, 410.0, 0.5]] {
                let expected = [
                    w[0] * re - w[1] * im + origin_mm[0],
                    w[0] * im + w[1] * re + origin_mm[1],
                    w[2] + origin_mm[2],
                ];
                let b = p.to_base(w);
                assert!(
                    (0..3).all(|i| (b[i] - expected[i]).abs() < 1e-9),
                    "{yaw_deg}: {b:?}"
                );
                let back = p.to_world(b);
                assert!(
                    (0..3).all(|i| (back[i] - w[i]).abs() < 1e-9),
                    "{yaw_deg}: {back:?}"
                );
                let d = p.rotate_to_world(p.rotate_to_base(w));
                assert!(
                    (0..3).all(|i| (d[i] - w[i]).abs() < 1e-9),
                    "{yaw_deg}: {d:?}"
                );
                // A rotation keeps lengths.
                let r = p.rotate_to_base(w);
                let norm = |v: [f64; 3]| (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
                assert!((norm(r) - norm(w)).abs() < 1e-9);
            }
        }
    }

    #[test]
    fn an_override_replaces_only_the_parts_given() {
        let world = Placement {
            origin_mm: [1.0, 2.0, 3.0],
            yaw_deg: 90.0,
        };
        assert_eq!(PlacementOverride::default().over(world), world);
        let yaw = PlacementOverride {
            yaw_deg: Some(-30.0),
            ..PlacementOverride::default()
        };
        assert_eq!(yaw.over(world).origin_mm, [1.0, 2.0, 3.0]);
        assert_eq!(yaw.over(world).yaw_deg, -30.0);
        let origin = PlacementOverride {
            origin_mm: Some([5.0, 0.0, 0.0]),
            yaw_deg: None,
        };
        assert_eq!(origin.over(world).origin_mm, [5.0, 0.0, 0.0]);
        assert_eq!(origin.over(world).yaw_deg, 90.0);
    }
}
