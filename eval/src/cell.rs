//! The work cell of an evaluation: a world, where it lies in the robot base
//! frame, and the misalignment range its trials draw from.

use nalgebra::Vector3;
use phd_demo::{Misalignment, Placement};
use phd_sim::{MisalignmentRange, World};

use crate::measures::Release;
use crate::sim_robot::{SimRobot, SimRobotConfig};

/// The work cell: a world and where it lies in the robot base frame.
#[derive(Debug, Clone)]
pub struct Cell {
    pub world: World,
    pub placement: Placement,
    /// Trials draw their misalignment in these per-axis intervals (the
    /// range the demonstrations spanned) instead of ± the world's ranges.
    pub range: Option<MisalignmentRange>,
}

impl Cell {
    /// The world at its own `[placement]`.
    pub fn of(world: World) -> Cell {
        Cell::for_robot(world, None)
    }

    /// The world placed for `robot` (a URDF robot name, as a script's
    /// `robot` statement writes it): `WorldSpec::placement_for`.
    pub fn for_robot(world: World, robot: Option<&str>) -> Cell {
        let placement = world.spec.placement_for(robot);
        Cell {
            world,
            placement,
            range: None,
        }
    }

    /// A simulated robot in this cell on a workpiece with `misalignment`.
    pub fn robot(&self, misalignment: Misalignment) -> SimRobot {
        SimRobot::new(
            &self.world,
            SimRobotConfig {
                misalignment: Some(misalignment),
                placement: self.placement,
                ..SimRobotConfig::default()
            },
        )
    }

    /// The misalignment of trial seed `seed`: uniform in the cell's
    /// [`MisalignmentRange`] if it has one, else in ± the world's ranges,
    /// drawn exactly as `phd sim-robot --seed` draws it.
    pub fn misalignment(&self, seed: u64) -> Misalignment {
        self.range
            .unwrap_or_else(|| MisalignmentRange::of_world(&self.world))
            .draw(seed)
    }

    /// Where the run left the part (where the gripper let it go, else at
    /// the tool), judged against the goal for `misalignment`: the one goal
    /// test of the task trials, the replay baseline and `phd demo`'s run.
    pub fn end(&self, robot: &SimRobot, release: &Release, misalignment: &Misalignment) -> End {
        self.end_at(release.part_mm(robot.position_mm()), misalignment)
    }

    /// [`Cell::end`] of a part left at `part_mm` (base frame), by any robot.
    pub fn end_at(&self, part_mm: Vector3<f64>, misalignment: &Misalignment) -> End {
        let world_mm = Vector3::from(self.placement.to_world(part_mm.into()));
        End {
            world_mm,
            goal_error_mm: (world_mm - self.world.goal_world_mm(misalignment)).norm(),
            in_goal_frame_mm: self.world.in_goal_frame_mm(world_mm, misalignment).into(),
        }
    }
}

/// Where a run left the part.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct End {
    /// World frame, mm.
    pub world_mm: Vector3<f64>,
    /// Distance from the goal, mm.
    pub goal_error_mm: f64,
    /// In the goal's frame (as the world's `[task] goal` is written), mm.
    pub in_goal_frame_mm: [f64; 3],
}
