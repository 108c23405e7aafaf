//! A world's scene for another physics engine (the Drake peer,
//! runtime/peers/drake_iiwa.py): every convex piece placed as `phd sim`
//! places it for a misalignment, then moved into the robot base frame by
//! the work cell's placement, with the task's start and goal there too.
//! Pieces are given as vertices and faces (vertex indices, counter-clockwise
//! seen from outside), which is what a mesh file of a convex hull holds.

use crate::geometry::{ConvexPolyhedron, NotSolid, Vec3};
use crate::world::World;
use phd_demo::{Misalignment, Placement};
use serde::{Deserialize, Serialize};

/// The format's name and version, written first so readers can refuse
/// what they do not know.
pub const FORMAT: &str = "phd-scene 1";

/// A world's scene in the robot base frame (lengths in mm).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SceneExport {
    pub format: String,
    pub world: String,
    pub misalignment: Misalignment,
    pub placement: Placement,
    pub sphere_radius_mm: f64,
    /// Coulomb friction coefficient μ of the sphere on every piece.
    pub friction: f64,
    pub tool_mass_kg: f64,
    /// Gravity in the base frame (the placement only turns about z).
    pub gravity_m_per_s2: [f64; 3],
    pub pieces: Vec<ScenePiece>,
    /// Where the sphere centre starts and should end, base frame.
    pub start_mm: [f64; 3],
    pub goal_mm: [f64; 3],
    pub goal_tolerance_mm: f64,
}

/// One convex piece, base frame.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ScenePiece {
    pub name: String,
    pub group: String,
    /// Moves with the workpiece (false: a fixed obstacle).
    pub on_workpiece: bool,
    pub vertices_mm: Vec<[f64; 3]>,
    /// Each face's vertices as indices into `vertices_mm`.
    pub faces: Vec<Vec<usize>>,
}

impl ScenePiece {
    /// The piece as phd-sim's polyhedron again (the hull of its vertices).
    pub fn polyhedron(&self) -> Result<ConvexPolyhedron, NotSolid> {
        let points: Vec<Vec3> = self.vertices_mm.iter().map(|v| Vec3::from(*v)).collect();
        ConvexPolyhedron::hull(&points)
    }
}

/// The scene of `world` with its workpiece at `misalignment`, placed in the
/// base frame by `placement` (x_base = Rz(yaw) x_world + origin).
pub fn scene(world: &World, misalignment: &Misalignment, placement: &Placement) -> SceneExport {
    let pose = world.workpiece_pose(misalignment);
    let placed = world.placed_pieces(&pose);
    let pieces = world
        .pieces
        .iter()
        .zip(&placed)
        .map(|(piece, shape)| piece_in_base(piece, shape, placement))
        .collect();
    let task = &world.spec.task;
    let goal_world = world.goal_world_mm(misalignment);
    SceneExport {
        format: FORMAT.into(),
        world: world.spec.name.clone(),
        misalignment: *misalignment,
        placement: *placement,
        sphere_radius_mm: world.spec.sphere_radius_mm,
        friction: world.spec.friction,
        tool_mass_kg: world.spec.tool_mass_kg,
        gravity_m_per_s2: placement.rotate_to_base(world.spec.gravity_m_per_s2),
        pieces,
        start_mm: placement.to_base(task.start),
        goal_mm: placement.to_base(goal_world.into()),
        goal_tolerance_mm: task.goal_tolerance_mm,
    }
}

fn piece_in_base(
    piece: &crate::world::Piece,
    shape: &ConvexPolyhedron,
    placement: &Placement,
) -> ScenePiece {
    let vertices_mm: Vec<[f64; 3]> = shape
        .vertices
        .iter()
        .map(|v| placement.to_base((*v).into()))
        .collect();
    let faces = shape
        .faces
        .iter()
        .map(|f| {
            f.vertices
                .iter()
                .map(|v| nearest(&shape.vertices, v))
                .collect()
        })
        .collect();
    ScenePiece {
        name: piece.name.clone(),
        group: piece.group.clone(),
        on_workpiece: piece.on_workpiece,
        vertices_mm,
        faces,
    }
}

/// Index of the vertex nearest `v`: a face's vertices are copies of the
/// polyhedron's, so the nearest is the same point.
fn nearest(vertices: &[Vec3], v: &Vec3) -> usize {
    let mut best = (0, f64::INFINITY);
    for (i, w) in vertices.iter().enumerate() {
        let d = (w - v).norm_squared();
        if d < best.1 {
            best = (i, d);
        }
    }
    best.0
}

mod mjcf;
pub use mjcf::{mjcf, MjcfOptions};
