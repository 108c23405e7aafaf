//! The placement flags shared by the commands that place a world in a
//! robot's base frame (`phd analyze`, `phd scene`, `phd sim-robot`): each
//! flag given replaces that part of the world's placement for the robot
//! (`phd_sim::WorldSpec::placement_for`), the other part stays the world's.

use anyhow::Result;
use phd::pipeline::coded::bad_argument;
use phd_demo::PlacementOverride;

#[derive(clap::Args, Debug, Clone, Default)]
pub struct PlacementArgs {
    /// Where the world's origin lies in the robot base frame, mm; default:
    /// the world's placement for the robot (`[placements.ROBOT]`, else
    /// `[placement]`).
    #[arg(long, value_delimiter = ',', allow_negative_numbers = true)]
    pub world_origin_mm: Option<Vec<f64>>,
    /// The world's rotation about the base z axis, degrees, before the
    /// origin; default: the world's placement for the robot.
    #[arg(long, allow_negative_numbers = true)]
    pub world_yaw_deg: Option<f64>,
}

impl PlacementArgs {
    /// The flags, checked.
    pub fn parse(&self) -> Result<PlacementOverride> {
        let origin_mm = match &self.world_origin_mm {
            Some(v) => Some(
                <[f64; 3]>::try_from(v.as_slice())
                    .ok()
                    .filter(|p| p.iter().all(|x| x.is_finite()))
                    .ok_or_else(|| {
                        bad_argument(
                            "--world-origin-mm",
                            format!("needs 3 finite coordinates, not {v:?}"),
                        )
                    })?,
            ),
            None => None,
        };
        if self.world_yaw_deg.is_some_and(|y| !y.is_finite()) {
            return Err(bad_argument("--world-yaw-deg", "must be a finite number"));
        }
        Ok(PlacementOverride {
            origin_mm,
            yaw_deg: self.world_yaw_deg,
        })
    }
}
