//! Worlds: the workpiece (convex pieces that move with the per-demonstration
//! misalignment), fixed obstacles, friction, the held sphere, sensor noise
//! and the task the simulated human performs. Parsed from TOML; the format
//! is documented in examples/worlds/README.md.

use crate::geometry::{rotation_xyz_deg, ConvexPolyhedron, Vec3};
use crate::task::TaskSpec;
use nalgebra::Matrix3;
use phd_demo::Misalignment;
use serde::Deserialize;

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
    pub noise: NoiseSpec,
    /// Names of the contact states; phases label samples by index.
    pub contact_states: Vec<String>,
    #[serde(default)]
    pub workpiece: WorkpieceSpec,
    #[serde(default, rename = "obstacle")]
    pub obstacles: Vec<PieceSpec>,
    pub task: TaskSpec,
    /// Where the world lies in the robot's base frame (the work cell).
    #[serde(default)]
    pub placement: PlacementSpec,
}

/// The pose of the world frame in the robot base frame (phd-demo's
/// [`phd_demo::Placement`]): demonstrations are recorded in the world frame;
/// `phd analyze` writes the script in the base frame through it, and the
/// simulated robot places the world with it.
pub use phd_demo::Placement as PlacementSpec;

fn default_gravity() -> [f64; 3] {
    [0.0, 0.0, -9.81]
}

fn default_hand_stiffness() -> f64 {
    1.0
}

/// Sensor noise.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct NoiseSpec {
    /// Position noise: half-width (uniform) or standard deviation (gaussian), mm.
    pub position_mm: f64,
    /// `uniform` (the thesis's ±2 mm sensor) or `gaussian`.
    #[serde(default = "default_kind")]
    pub position_kind: String,
    /// Force noise standard deviation, N.
    pub force_n: f64,
}

fn default_kind() -> String {
    "uniform".into()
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
    pub shape: String,
    #[serde(default)]
    pub min: Option<[f64; 3]>,
    #[serde(default)]
    pub max: Option<[f64; 3]>,
    /// Prism axis: `x` (polygon in y,z), `y` (polygon in x,z), `z` (x,y).
    #[serde(default)]
    pub axis: Option<String>,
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
    /// Parses a world; `file` names it in errors.
    pub fn from_toml_str(text: &str, file: &str) -> Result<World, String> {
        let spec: WorldSpec = toml::from_str(text).map_err(|e| format!("{file}: {e}"))?;
        let mut pieces = Vec::new();
        for (list, on_workpiece) in [(&spec.workpiece.pieces, true), (&spec.obstacles, false)] {
            for p in list {
                let shape =
                    build_shape(p).map_err(|e| format!("{file}: piece `{}`: {e}", p.name))?;
                pieces.push(Piece {
                    name: p.name.clone(),
                    group: p.group.clone().unwrap_or_else(|| p.name.clone()),
                    shape,
                    on_workpiece,
                });
            }
        }
        let world = World { spec, pieces };
        world.validate().map_err(|e| format!("{file}: {e}"))?;
        Ok(world)
    }

    fn validate(&self) -> Result<(), String> {
        let s = &self.spec;
        let positive = [
            ("sample_rate_hz", s.sample_rate_hz),
            ("sphere_radius_mm", s.sphere_radius_mm),
            ("hand_stiffness_n_per_mm", s.hand_stiffness_n_per_mm),
        ];
        for (name, v) in positive {
            if !(v.is_finite() && v > 0.0) {
                return Err(format!("`{name}` must be a positive number, not {v}"));
            }
        }
        if !(s.friction >= 0.0 && s.tool_mass_kg >= 0.0) {
            return Err("`friction` and `tool_mass_kg` must not be negative".into());
        }
        if !matches!(s.noise.position_kind.as_str(), "uniform" | "gaussian") {
            return Err(format!(
                "`noise.position_kind` must be `uniform` or `gaussian`, not `{}`",
                s.noise.position_kind
            ));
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
    match p.shape.as_str() {
        "box" => {
            let (Some(min), Some(max)) = (p.min, p.max) else {
                return Err("a `box` needs `min` and `max`".into());
            };
            if (0..3).any(|k| min[k] >= max[k]) {
                return Err(format!("box `min` {min:?} must be below `max` {max:?}"));
            }
            ConvexPolyhedron::cuboid(Vec3::from(min), Vec3::from(max))
        }
        "prism" => {
            let (Some(axis), Some(poly), Some(ext)) = (&p.axis, &p.polygon, p.extrude) else {
                return Err("a `prism` needs `axis`, `polygon` and `extrude`".into());
            };
            if ext[0] >= ext[1] {
                return Err(format!("prism `extrude` {ext:?} must increase"));
            }
            let lift = |q: &[f64; 2], e: f64| -> Result<Vec3, String> {
                Ok(match axis.as_str() {
                    "x" => Vec3::new(e, q[0], q[1]),
                    "y" => Vec3::new(q[0], e, q[1]),
                    "z" => Vec3::new(q[0], q[1], e),
                    other => return Err(format!("prism `axis` must be x, y or z, not `{other}`")),
                })
            };
            let mut pts = Vec::new();
            for q in poly {
                pts.push(lift(q, ext[0])?);
                pts.push(lift(q, ext[1])?);
            }
            check_convex(poly)?;
            ConvexPolyhedron::hull(&pts)
        }
        "hull" => {
            let Some(v) = &p.vertices else {
                return Err("a `hull` needs `vertices`".into());
            };
            let pts: Vec<Vec3> = v.iter().map(|a| Vec3::from(*a)).collect();
            ConvexPolyhedron::hull(&pts)
        }
        other => Err(format!("`shape` must be box, prism or hull, not `{other}`")),
    }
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
