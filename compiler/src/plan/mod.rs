//! The plan: a checked script lowered for the backends. Units are resolved
//! to the thesis's base units (mm, N, s, rad, N/mm, mm/s, in the names),
//! frames are resolved to rotations, directions to world unit vectors.
//! The Movemaster backend and the runtime executor consume only this.

mod contact;
mod frames;
mod lower;

pub use contact::CONTACT_LOSS_MAX_ANGLE_DEG;
pub use frames::constraint_frame;
pub use lower::{lower, LowerError};

use nalgebra::{Rotation3, Vector3};
use serde::Serialize;
use std::collections::BTreeMap;

/// Where a plan element came from in the script.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Source {
    /// 1-based line of the statement.
    pub line: u32,
    pub start: u32,
    pub end: u32,
}

#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Plan {
    pub task: String,
    pub robot: Option<String>,
    /// The tool point in the flange frame.
    pub tool_offset_mm: Vector3<f64>,
    pub supervision: Supervision,
    pub steps: Vec<Step>,
    /// The task's `on failure`: for subtasks without one of their own.
    pub recovery: Option<Recovery>,
}

impl Plan {
    /// The recovery that runs when `subtask` fails: its own, else the task's.
    pub fn recovery_for<'p>(&'p self, subtask: &'p Subtask) -> Option<&'p Recovery> {
        subtask.recovery.as_ref().or(self.recovery.as_ref())
    }
}

/// The safety envelope: exceeding either stops the task.
#[derive(Debug, Clone, Default, PartialEq, Serialize)]
pub struct Supervision {
    pub max_force_n: Option<f64>,
    pub max_speed_mm_s: Option<f64>,
    /// `workspace [..] to [..] mm`: the box every motion stays inside.
    pub workspace: Option<WorkspaceBox>,
}

/// An axis-aligned box in the base frame, mm: its least and greatest corners.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct WorkspaceBox {
    pub min_mm: Vector3<f64>,
    pub max_mm: Vector3<f64>,
}

impl WorkspaceBox {
    /// Inside or on the wall.
    pub fn contains(&self, p: &Vector3<f64>) -> bool {
        (0..3).all(|i| p[i] >= self.min_mm[i] && p[i] <= self.max_mm[i])
    }
}

// A plan holds a few dozen steps at most: boxing the subtask would save
// nothing worth an indirection in every match over the plan.
#[allow(clippy::large_enum_variant)]
#[derive(Debug, Clone, PartialEq, Serialize)]
pub enum Step {
    Subtask(Subtask),
    Grip { close: bool, source: Source },
}

#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Subtask {
    pub name: String,
    pub source: Source,
    pub motion: Motion,
    pub speed_mm_s: Option<f64>,
    pub compliance: Option<Compliance>,
    /// Ends the subtask when any holds; empty means "when the motion ends".
    pub until: Vec<Termination>,
    /// Evidence values in base units (counts and ratios as they are).
    pub evidence: BTreeMap<String, f64>,
    /// The subtask's own `on failure`.
    pub recovery: Option<Recovery>,
    /// `limit distance`: the distance from the subtask's start at which it
    /// fails (into its recovery), mm.
    pub distance_limit_mm: Option<f64>,
}

/// `on failure { … }`, lowered: actions in order, each a motion the robot
/// can always make (LANGUAGE.md, `on failure`).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Recovery {
    pub source: Source,
    pub actions: Vec<RecoveryAction>,
}

#[derive(Debug, Clone, PartialEq, Serialize)]
pub enum RecoveryAction {
    /// A straight retreat from where the failure left the tool.
    RetractAlong {
        /// World unit vector (a `-` in the script already applied).
        direction: Vector3<f64>,
        distance_mm: f64,
        speed_mm_s: f64,
        source: Source,
    },
    /// A straight retreat to a point.
    RetractTo {
        target: RetractPoint,
        speed_mm_s: f64,
        source: Source,
    },
    Grip {
        close: bool,
        source: Source,
    },
    /// Hold still with no force.
    Wait {
        duration_s: f64,
        source: Source,
    },
    /// End the recovery.
    Stop {
        source: Source,
    },
}

#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub enum RetractPoint {
    World {
        point_mm: Vector3<f64>,
    },
    /// Where the failed subtask began, as reached in this run.
    SubtaskStart,
}

/// Where points of a motion are given.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub enum PointFrame {
    World,
    /// In the subtask's constraint frame, relative to where the subtask
    /// starts: only known at run time.
    Constraint,
}

#[derive(Debug, Clone, PartialEq, Serialize)]
pub enum Motion {
    /// No motion: the subtask holds its position (e.g. waits for a force).
    Hold,
    /// Through the points in order; past the last one, on along the last
    /// segment until a termination holds (LANGUAGE.md, `path`).
    Path {
        frame: PointFrame,
        points_mm: Vec<Vector3<f64>>,
        buffer_mm: f64,
    },
    /// In a straight line along a world direction.
    Along { direction: Vector3<f64> },
    /// In a straight line to a point.
    To {
        frame: PointFrame,
        point_mm: Vector3<f64>,
    },
}

/// Bounds on one diagonal entry of K, N/mm; `None` is unbounded.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize)]
pub struct StiffnessRange {
    pub min_n_per_mm: Option<f64>,
    pub max_n_per_mm: Option<f64>,
}

impl StiffnessRange {
    pub fn contains(&self, k_n_per_mm: f64) -> bool {
        self.min_n_per_mm.is_none_or(|lo| k_n_per_mm >= lo)
            && self.max_n_per_mm.is_none_or(|hi| k_n_per_mm <= hi)
    }

    /// A value inside the range: the geometric middle when both ends are
    /// finite, else one end (or 1 N/mm when unbounded).
    pub fn pick(&self) -> f64 {
        match (self.min_n_per_mm, self.max_n_per_mm) {
            (Some(lo), Some(hi)) if lo > 0.0 => (lo * hi).sqrt(),
            (Some(lo), Some(hi)) => (lo + hi) / 2.0,
            (Some(lo), None) => lo,
            (None, Some(hi)) => hi,
            (None, None) => 1.0,
        }
    }
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
pub enum FrameKind {
    World,
    Tool,
    /// One constraint surface; y is the normal.
    Surface,
    /// Two constraints; x is the free direction.
    Edge,
}

/// Compliance in a constraint frame (thesis §3.5, eq. 3.22–3.23).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Compliance {
    pub frame: FrameKind,
    /// Columns are the frame's x, y, z axes in world coordinates.
    pub rotation: Rotation3<f64>,
    /// Along the frame's x, y, z axes.
    pub stiffness: [StiffnessRange; 3],
    /// The nominal force fⁿ, world frame.
    pub nominal_force_n: Option<Vector3<f64>>,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
pub enum Comparison {
    Below,
    AtMost,
    Above,
    AtLeast,
}

impl Comparison {
    pub fn holds(self, value: f64, threshold: f64) -> bool {
        match self {
            Comparison::Below => value < threshold,
            Comparison::AtMost => value <= threshold,
            Comparison::Above => value > threshold,
            Comparison::AtLeast => value >= threshold,
        }
    }
}

/// A termination predicate (thesis §5.2).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub enum Termination {
    /// The force component along a world direction, or the magnitude;
    /// with `after_mm`, only once the robot is that far from the start.
    Force {
        direction: Option<Vector3<f64>>,
        comparison: Comparison,
        threshold_n: f64,
        after_mm: Option<f64>,
    },
    /// The velocity component along a world direction, or the speed.
    Velocity {
        direction: Option<Vector3<f64>>,
        comparison: Comparison,
        threshold_mm_s: f64,
        after_mm: Option<f64>,
    },
    /// Distance travelled since the subtask started.
    Distance {
        comparison: Comparison,
        threshold_mm: f64,
    },
    /// Time since the subtask started.
    Time {
        comparison: Comparison,
        threshold_s: f64,
    },
    /// Within a radius of a world point: the target region (type 2).
    Within {
        center_mm: Vector3<f64>,
        radius_mm: f64,
    },
}

/// How far back from a path's end the direction it goes on along is taken
/// from, mm: a last segment of a micrometre (a vertex printed twice to the
/// micrometre) has a direction that is only rounding.
pub const EXTENSION_BASIS_MM: f64 = 1.0;

/// The direction a guarded path goes on along past its last point: from
/// the last vertex at least [`EXTENSION_BASIS_MM`] before the end (the
/// first vertex if none is that far) to the end. None for a path of one
/// point or of points that all coincide.
pub fn extension_direction(points_mm: &[Vector3<f64>]) -> Option<Vector3<f64>> {
    let end = *points_mm.last()?;
    let from = points_mm
        .iter()
        .rev()
        .find(|p| (end - **p).norm() >= EXTENSION_BASIS_MM)
        .or(points_mm.first())?;
    (end - from).try_normalize(1e-12)
}

#[cfg(test)]
mod extension_tests {
    use super::*;

    #[test]
    fn a_micrometre_last_segment_does_not_turn_the_extension() {
        // Along +y to the end, then 1 µm along −x (the corner script's
        // on_surface_5: it went on along −x, away from the back wall).
        let path = [
            Vector3::new(0.0, 0.0, 0.0),
            Vector3::new(-61.685, 162.332, 0.0),
            Vector3::new(-61.686, 162.332, 0.0),
        ];
        let d = extension_direction(&path).expect("a direction");
        let expected = (path[1] - path[0]).normalize();
        assert!(d.angle(&expected) < 1e-4, "{d}");
        assert_eq!(extension_direction(&path[..1]), None);
    }
}
