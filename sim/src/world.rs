//! Worlds: the workpiece (convex pieces that move with the per-demonstration
//! misalignment), fixed obstacles, friction, the held sphere, sensor noise
//! and the task the simulated human performs. Parsed from TOML; the format
//! is documented in examples/worlds/README.md.

use crate::error::WorldError;
use crate::geometry::{rotation_xyz_deg, ConvexPolyhedron, Vec3};
use crate::task::{Frame, TaskSpec};
use nalgebra::Matrix3;
use phd_demo::{Misalignment, Placement};
use serde::Deserialize;
use std::collections::BTreeMap;

/// A world file as written (TOML).
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct WorldSpec {
    pub name: String,
    #[serde(default)]
    pub description: String,
    pub sample_rate_hz: f64,
    pub sphere_radius_mm: f64,
    pub tool_mass_kg: f64,
    #[serde(default = "default_gravity")]
    pub gravity_m_per_s2: [f64; 3],
    /// Coulomb friction coefficient μ.
    pub friction: f64,
    /// Stiffness of the demonstrator's arm holding the gripper, N/mm.
    #[serde(default = "default_hand_stiffness")]
    pub hand_stiffness_n_per_mm: f64,
    /// How widely the demonstrators' free routes vary: scales every free
    /// path's via-point spread and wiggle (1 = as the phases say). People
    /// who are told not to worry about unnecessary motion (thesis §2.3)
    /// spread far more than the phases' nominal figures.
    #[serde(default = "default_variability")]
    pub variability: f64,
    pub noise: NoiseSpec,
    /// Names of the contact states; phases label samples by index.
    pub contact_states: Vec<String>,
    #[serde(default)]
    pub workpiece: WorkpieceSpec,
    #[serde(default, rename = "obstacle")]
    pub obstacles: Vec<PieceSpec>,
    pub task: TaskSpec,
    /// Where the world lies in the robot's base frame (the work cell):
    /// demonstrations are recorded in the world frame; `phd analyze` writes
    /// the script in the base frame through it, and the simulated robot
    /// places the world with it. It is the cell of the world's own robot
    /// (the RV-M1); other arms have theirs in `placements`.
    #[serde(default)]
    pub placement: Placement,
    /// Per robot (keyed by its URDF's robot name, which is also a script's
    /// `robot` statement): where the world lies in that robot's base
    /// frame, `[placements.lbr_iiwa]`. A robot not listed gets `placement`.
    #[serde(default)]
    pub placements: BTreeMap<String, Placement>,
}

impl WorldSpec {
    /// Where the world lies in the base frame of `robot` (a URDF robot
    /// name, as a script's `robot` statement writes it): its entry in
    /// `[placements]`, else `[placement]` (also for `None`).
    pub fn placement_for(&self, robot: Option<&str>) -> Placement {
        robot
            .and_then(|r| self.placements.get(r))
            .copied()
            .unwrap_or(self.placement)
    }
}

fn default_gravity() -> [f64; 3] {
    [0.0, 0.0, -9.81]
}

fn default_hand_stiffness() -> f64 {
    1.0
}

fn default_variability() -> f64 {
    1.0
}

/// Sensor noise.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct NoiseSpec {
    /// Position noise: half-width (uniform) or standard deviation (gaussian), mm.
    pub position_mm: f64,
    #[serde(default)]
    pub position_kind: NoiseKind,
    /// Force noise standard deviation, N.
    pub force_n: f64,
}

/// The law of the position noise.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum NoiseKind {
    /// Uniform in ± `position_mm` (the thesis's ±2 mm sensor).
    #[default]
    Uniform,
    /// Normal with standard deviation `position_mm`.
    Gaussian,
}

/// The kind of a convex piece.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Shape {
    /// An axis-aligned box from `min` to `max`.
    Box,
    /// A convex polygon in the plane across `axis`, extruded over `extrude`.
    Prism,
    /// The convex hull of `vertices`.
    Hull,
}

/// A coordinate axis.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Axis {
    X,
    Y,
    Z,
}

/// The workpiece: its nominal pose, misalignment ranges and convex pieces.
#[derive(Debug, Clone, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct WorkpieceSpec {
    #[serde(default)]
    pub pose: PoseSpec,
    /// Per-demonstration misalignment, uniform in ±these (about the
    /// workpiece origin, after the nominal pose).
    #[serde(default)]
    pub misalignment: PoseSpec,
    #[serde(default, rename = "piece")]
    pub pieces: Vec<PieceSpec>,
}

#[derive(Debug, Clone, Copy, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PoseSpec {
    #[serde(default)]
    pub translation_mm: [f64; 3],
    #[serde(default)]
    pub rotation_deg: [f64; 3],
}

/// One convex piece: `box` (min, max), `prism` (a convex polygon in the
/// plane across `axis`, extruded over `extrude`) or `hull` (vertices).
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PieceSpec {
    pub name: String,
    /// Group name used by task phases (`until_contact = "floor"`); defaults
    /// to the name.
    #[serde(default)]
    pub group: Option<String>,
    pub shape: Shape,
    #[serde(default)]
    pub min: Option<[f64; 3]>,
    #[serde(default)]
    pub max: Option<[f64; 3]>,
    /// Prism axis: `x` (polygon in y,z), `y` (polygon in x,z), `z` (x,y).
    #[serde(default)]
    pub axis: Option<Axis>,
    #[serde(default)]
    pub polygon: Option<Vec<[f64; 2]>>,
    #[serde(default)]
    pub extrude: Option<[f64; 2]>,
    #[serde(default)]
    pub vertices: Option<Vec<[f64; 3]>>,
}

/// A convex piece, built.
#[derive(Debug, Clone)]
pub struct Piece {
    pub name: String,
    pub group: String,
    /// In the frame it is specified in (workpiece frame or world).
    pub shape: ConvexPolyhedron,
    /// Moves with the workpiece (false: a fixed obstacle).
    pub on_workpiece: bool,
}

/// A parsed and validated world.
#[derive(Debug, Clone)]
pub struct World {
    pub spec: WorldSpec,
    pub pieces: Vec<Piece>,
}

/// A rigid pose: `x_world = rotation · x_workpiece + translation`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Pose {
    pub rotation: Matrix3<f64>,
    pub translation: Vec3,
}

impl Pose {
    pub fn apply(&self, p: &Vec3) -> Vec3 {
        self.rotation * p + self.translation
    }
}

impl World {
    /// Parses a world; `file` names it in errors, which give the line
    /// and column of what is wrong.
    pub fn from_toml_str(text: &str, file: &str) -> Result<World, WorldError> {
        let spec: WorldSpec = toml::from_str(text).map_err(|e| {
            let offset = e.span().map(|s| s.start);
            let message = e.message().trim_end().to_string();
            // The whole line the parser points into, so the key shows.
            let shown = offset
                .and_then(|o| {
                    let start = text.get(..o)?.rfind('\n').map_or(0, |i| i + 1);
                    text[start..].lines().next()
                })
                .unwrap_or("");
            let message = if shown.is_empty() {
                message
            } else {
                format!("{message}: `{}`", shown.trim())
            };
            WorldError::syntax(text, file, offset, message)
        })?;
        let mut pieces = Vec::new();
        for (list, on_workpiece) in [(&spec.workpiece.pieces, true), (&spec.obstacles, false)] {
            for p in list {
                let shape = build_shape(p).map_err(|e| {
                    let offset = find(text, &format!("name = \"{}\"", p.name), 0)
                        .or_else(|| find(text, &format!("\"{}\"", p.name), 0));
                    WorldError::at(text, file, offset, format!("piece `{}`: {e}", p.name))
                })?;
                pieces.push(Piece {
                    name: p.name.clone(),
                    group: p.group.clone().unwrap_or_else(|| p.name.clone()),
                    shape,
                    on_workpiece,
                });
            }
        }
        let world = World { spec, pieces };
        world.validate().map_err(|(at, e)| {
            WorldError::at(text, file, locate(text, &at), format!("{at}: {e}"))
        })?;
        Ok(world)
    }

    /// What the types cannot say; the error names the key or table.
    fn validate(&self) -> Result<(), (String, String)> {
        let s = &self.spec;
        let positive = [
            ("sample_rate_hz", s.sample_rate_hz),
            ("sphere_radius_mm", s.sphere_radius_mm),
            ("hand_stiffness_n_per_mm", s.hand_stiffness_n_per_mm),
        ];
        for (name, v) in positive {
            if !(v.is_finite() && v > 0.0) {
                return Err((name.into(), format!("must be a positive number, not {v}")));
            }
        }
        if !(s.variability.is_finite() && s.variability >= 0.0) {
            return Err((
                "variability".into(),
                format!("must be a number ≥ 0, not {}", s.variability),
            ));
        }
        if !(s.friction.is_finite() && s.friction >= 0.0) {
            return Err(("friction".into(), "must be a finite number >= 0".into()));
        }
        if !(s.tool_mass_kg.is_finite() && s.tool_mass_kg >= 0.0) {
            return Err((
                "tool_mass_kg".into(),
                format!("must be a finite number >= 0, not {}", s.tool_mass_kg),
            ));
        }
        if !s.gravity_m_per_s2.iter().all(|g| g.is_finite()) {
            return Err(("gravity_m_per_s2".into(), "must be finite numbers".into()));
        }
        let placements = std::iter::once(("placement".to_string(), &s.placement)).chain(
            s.placements
                .iter()
                .map(|(r, p)| (format!("placements.{r}"), p)),
        );
        for (at, p) in placements {
            if !(p.origin_mm.iter().all(|v| v.is_finite()) && p.yaw_deg.is_finite()) {
                return Err((at, "origin_mm and yaw_deg must be finite numbers".into()));
            }
        }
        s.task.validate(self)
    }

    /// Whether any piece has this group name.
    pub fn has_group(&self, group: &str) -> bool {
        self.pieces.iter().any(|p| p.group == group)
    }

    /// Pose of the workpiece for a misalignment: nominal pose, then the
    /// misalignment rotation about the workpiece origin and translation.
    pub fn workpiece_pose(&self, m: &Misalignment) -> Pose {
        let nominal = &self.spec.workpiece.pose;
        let r0 = rotation_xyz_deg(nominal.rotation_deg);
        let rm = rotation_xyz_deg(m.rotation_deg);
        let t0 = Vec3::from(nominal.translation_mm);
        Pose {
            rotation: rm * r0,
            translation: t0 + Vec3::from(m.translation_mm),
        }
    }

    /// The goal of the sphere centre, world frame, for a misalignment: a
    /// `goal_frame = "workpiece"` goal moves with the workpiece.
    pub fn goal_world_mm(&self, m: &Misalignment) -> Vec3 {
        let task = &self.spec.task;
        let goal = Vec3::from(task.goal);
        match task.goal_frame {
            Frame::Workpiece => self.workpiece_pose(m).apply(&goal),
            Frame::World => goal,
        }
    }

    /// A world-frame point in the goal's frame (the misaligned workpiece
    /// frame for a `goal_frame = "workpiece"` goal), as the goal is written.
    pub fn in_goal_frame_mm(&self, world_mm: Vec3, m: &Misalignment) -> Vec3 {
        match self.spec.task.goal_frame {
            Frame::Workpiece => {
                let pose = self.workpiece_pose(m);
                pose.rotation.transpose() * (world_mm - pose.translation)
            }
            Frame::World => world_mm,
        }
    }

    /// The pieces in the world frame for a workpiece pose.
    pub fn placed_pieces(&self, pose: &Pose) -> Vec<ConvexPolyhedron> {
        self.pieces
            .iter()
            .map(|p| {
                if p.on_workpiece {
                    p.shape.transformed(&pose.rotation, &pose.translation)
                } else {
                    p.shape.clone()
                }
            })
            .collect()
    }
}

fn build_shape(p: &PieceSpec) -> Result<ConvexPolyhedron, String> {
    match p.shape {
        Shape::Box => {
            let (Some(min), Some(max)) = (p.min, p.max) else {
                return Err("a `box` needs `min` and `max`".into());
            };
            if (0..3).any(|k| min[k] >= max[k]) {
                return Err(format!("box `min` {min:?} must be below `max` {max:?}"));
            }
            ConvexPolyhedron::cuboid(Vec3::from(min), Vec3::from(max)).map_err(|e| e.to_string())
        }
        Shape::Prism => {
            let (Some(axis), Some(poly), Some(ext)) = (p.axis, &p.polygon, p.extrude) else {
                return Err("a `prism` needs `axis`, `polygon` and `extrude`".into());
            };
            if ext[0] >= ext[1] {
                return Err(format!("prism `extrude` {ext:?} must increase"));
            }
            let lift = |q: &[f64; 2], e: f64| match axis {
                Axis::X => Vec3::new(e, q[0], q[1]),
                Axis::Y => Vec3::new(q[0], e, q[1]),
                Axis::Z => Vec3::new(q[0], q[1], e),
            };
            let mut pts = Vec::new();
            for q in poly {
                pts.push(lift(q, ext[0]));
                pts.push(lift(q, ext[1]));
            }
            check_convex(poly)?;
            ConvexPolyhedron::hull(&pts).map_err(|e| e.to_string())
        }
        Shape::Hull => {
            let Some(v) = &p.vertices else {
                return Err("a `hull` needs `vertices`".into());
            };
            let pts: Vec<Vec3> = v.iter().map(|a| Vec3::from(*a)).collect();
            ConvexPolyhedron::hull(&pts).map_err(|e| e.to_string())
        }
    }
}

/// Byte offset of `needle` in `text` at or after `from`.
fn find(text: &str, needle: &str, from: usize) -> Option<usize> {
    text.get(from..)?.find(needle).map(|i| from + i)
}

/// Where the key or table a check names is written: a top-level key's
/// line, a `[table]` header, or the header of `[[task.phase]]` number i; None for the task as
/// a whole.
fn locate(text: &str, at: &str) -> Option<usize> {
    if let Some(i) = at
        .strip_prefix("task.phase[")
        .and_then(|r| r.strip_suffix(']'))
        .and_then(|i| i.parse::<usize>().ok())
    {
        let mut offset = 0;
        for _ in 0..=i {
            offset = find(text, "[[task.phase]]", offset)? + 1;
        }
        return Some(offset - 1);
    }
    let mut offset = 0;
    for line in text.split_inclusive('\n') {
        let key = line.split('=').next().unwrap_or("").trim();
        let header = line.split('#').next().unwrap_or("").trim();
        if key == at || header == format!("[{at}]") {
            return Some(offset + line.len() - line.trim_start().len());
        }
        offset += line.len();
    }
    None
}

/// A prism whose polygon is not convex would silently become its hull.
fn check_convex(poly: &[[f64; 2]]) -> Result<(), String> {
    let n = poly.len();
    if n < 3 {
        return Err(format!("a prism polygon needs at least 3 points, not {n}"));
    }
    let mut sign = 0.0;
    for i in 0..n {
        let (a, b, c) = (poly[i], poly[(i + 1) % n], poly[(i + 2) % n]);
        let turn = (b[0] - a[0]) * (c[1] - b[1]) - (b[1] - a[1]) * (c[0] - b[0]);
        if turn.abs() < 1e-9 {
            continue;
        }
        if sign == 0.0 {
            sign = turn.signum();
        } else if turn.signum() != sign {
            return Err(format!(
                "polygon is not convex (it turns the other way at {b:?})"
            ));
        }
    }
    if sign == 0.0 {
        return Err("polygon points are all on one line".into());
    }
    Ok(())
}
