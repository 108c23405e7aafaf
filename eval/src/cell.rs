//! The work cell of an evaluation: a world, where it lies in the robot base
//! frame, and the misalignment range its trials draw from.

use nalgebra::Vector3;
use phd_demo::Misalignment;
use phd_sim::world::PlacementSpec;
use phd_sim::World;

use crate::sim_robot::{SimRobot, SimRobotConfig};

/// The work cell: a world and where it lies in the robot base frame.
#[derive(Debug, Clone)]
pub struct Cell {
    pub world: World,
    pub placement: PlacementSpec,
    /// Trials draw their misalignment in these per-axis intervals (the
    /// range the demonstrations spanned) instead of ± the world's ranges.
    pub range: Option<MisalignmentRange>,
}

/// Per-axis intervals of misalignment, relative to the world's nominal
/// workpiece pose.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MisalignmentRange {
    pub low: Misalignment,
    pub high: Misalignment,
}

impl MisalignmentRange {
    /// ± the world's ranges on every axis.
    pub fn symmetric(range: &phd_sim::world::PoseSpec) -> MisalignmentRange {
        let high = Misalignment {
            translation_mm: range.translation_mm,
            rotation_deg: range.rotation_deg,
        };
        let low = Misalignment {
            translation_mm: high.translation_mm.map(|v| -v),
            rotation_deg: high.rotation_deg.map(|v| -v),
        };
        MisalignmentRange { low, high }
    }

    /// The smallest per-axis intervals holding every misalignment (None
    /// for none). The thesis's analysis holds for misalignment no larger
    /// than the demonstrations saw, measured from their mean (§3.4): a
    /// symmetric ± of the largest would reach beyond what was shown.
    pub fn spanned(ms: &[Misalignment]) -> Option<MisalignmentRange> {
        let first = *ms.first()?;
        let mut r = MisalignmentRange {
            low: first,
            high: first,
        };
        for m in ms {
            for i in 0..3 {
                r.low.translation_mm[i] = r.low.translation_mm[i].min(m.translation_mm[i]);
                r.high.translation_mm[i] = r.high.translation_mm[i].max(m.translation_mm[i]);
                r.low.rotation_deg[i] = r.low.rotation_deg[i].min(m.rotation_deg[i]);
                r.high.rotation_deg[i] = r.high.rotation_deg[i].max(m.rotation_deg[i]);
            }
        }
        Some(r)
    }

    /// A misalignment uniform in the intervals, from `seed`.
    pub fn draw(&self, seed: u64) -> Misalignment {
        use rand::{Rng, SeedableRng};
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
        let mut pick = |lo: f64, hi: f64| {
            if hi > lo {
                rng.random_range(lo..=hi)
            } else {
                lo
            }
        };
        let mut m = Misalignment::default();
        for i in 0..3 {
            m.translation_mm[i] = pick(self.low.translation_mm[i], self.high.translation_mm[i]);
        }
        for i in 0..3 {
            m.rotation_deg[i] = pick(self.low.rotation_deg[i], self.high.rotation_deg[i]);
        }
        m
    }
}

impl Cell {
    /// The world at its own `[placement]`.
    pub fn of(world: World) -> Cell {
        let placement = world.spec.placement;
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
                world_origin_mm: self.placement.origin_mm,
                world_yaw_deg: self.placement.yaw_deg,
                ..SimRobotConfig::default()
            },
        )
    }

    /// The misalignment of trial seed `seed`: uniform in the cell's
    /// [`MisalignmentRange`] if it has one, else in ± the world's ranges,
    /// drawn exactly as `phd sim-robot --seed` draws it.
    pub fn misalignment(&self, seed: u64) -> Misalignment {
        if let Some(range) = &self.range {
            return range.draw(seed);
        }
        SimRobot::new(
            &self.world,
            SimRobotConfig {
                seed,
                ..SimRobotConfig::default()
            },
        )
        .misalignment()
    }

    /// A world-frame point in the goal's frame (the misaligned workpiece
    /// frame for a `goal_frame = "workpiece"` goal).
    pub fn in_goal_frame_mm(&self, world_mm: Vector3<f64>, m: &Misalignment) -> Vector3<f64> {
        if self.world.spec.task.goal_frame == "workpiece" {
            let pose = self.world.workpiece_pose(m);
            pose.rotation.transpose() * (world_mm - pose.translation)
        } else {
            world_mm
        }
    }

    /// The goal of the sphere centre, world frame, for a misalignment.
    pub fn goal_world_mm(&self, misalignment: &Misalignment) -> Vector3<f64> {
        let task = &self.world.spec.task;
        let goal = Vector3::from(task.goal);
        if task.goal_frame == "workpiece" {
            self.world.workpiece_pose(misalignment).apply(&goal)
        } else {
            goal
        }
    }
}
