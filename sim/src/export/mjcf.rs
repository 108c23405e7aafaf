//! A scene as MJCF, MuJoCo's model format: every convex piece a fixed geom
//! (a `box` when it is one, else a `mesh` of its vertices, which MuJoCo
//! collides as their convex hull), and the held sphere on three slide
//! joints driven by position actuators, which is the compliant robot's
//! impedance law `f = K (x_ref − x) − D ẋ` (eq. 3.22, critically damped,
//! the tool's weight compensated as the robot does). Lengths in metres, as
//! MuJoCo's defaults assume; the control reference is the actuators' `ctrl`.

use super::{SceneExport, ScenePiece};
use crate::geometry::Vec3;
use nalgebra::{Matrix3, Rotation3, UnitQuaternion};
use std::fmt::Write;

/// How the exported robot holds the sphere.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MjcfOptions {
    /// Stiffness of the impedance law along each axis, N/mm.
    pub stiffness_n_per_mm: f64,
    /// Simulation step, s (the control loop's 1 ms by default).
    pub timestep_s: f64,
}

impl Default for MjcfOptions {
    fn default() -> Self {
        MjcfOptions {
            stiffness_n_per_mm: 1.0,
            timestep_s: 0.001,
        }
    }
}

const M_PER_MM: f64 = 1e-3;

/// The MJCF text of `scene`.
pub fn mjcf(scene: &SceneExport, options: &MjcfOptions) -> String {
    let mut assets = String::new();
    let mut geoms = String::new();
    for piece in &scene.pieces {
        match as_box(piece) {
            Some(b) => geoms += &b.geom(&piece.name),
            None => {
                let _ = writeln!(
                    assets,
                    r#"    <mesh name="{}" vertex="{}"/>"#,
                    piece.name,
                    join(
                        piece
                            .vertices_mm
                            .iter()
                            .flat_map(|v| v.map(|c| c * M_PER_MM))
                    )
                );
                let _ = writeln!(
                    geoms,
                    r#"    <geom name="{0}" type="mesh" mesh="{0}"/>"#,
                    piece.name
                );
            }
        }
    }
    let k_n_per_m = options.stiffness_n_per_mm * 1e3;
    let damping = 2.0 * (k_n_per_m * scene.tool_mass_kg).sqrt();
    let mut out = String::new();
    let _ = writeln!(out, r#"<mujoco model="phd {}">"#, scene.world);
    let _ = writeln!(
        out,
        r#"  <option timestep="{}" gravity="{}"/>"#,
        options.timestep_s,
        join(scene.gravity_m_per_s2)
    );
    let _ = writeln!(
        out,
        r#"  <default><geom condim="3" friction="{} 0.005 0.0001"/></default>"#,
        scene.friction
    );
    let _ = writeln!(out, "  <asset>\n{assets}  </asset>\n  <worldbody>\n{geoms}");
    let _ = writeln!(
        out,
        r#"    <body name="tool" pos="{}" gravcomp="1">"#,
        join(scene.start_mm.map(|c| c * M_PER_MM))
    );
    for (axis, dir) in ["x", "y", "z"].iter().zip(["1 0 0", "0 1 0", "0 0 1"]) {
        let _ = writeln!(
            out,
            r#"      <joint name="{axis}" type="slide" axis="{dir}" damping="{damping}"/>"#
        );
    }
    let _ = writeln!(
        out,
        r#"      <geom name="sphere" type="sphere" size="{}" mass="{}"/>"#,
        scene.sphere_radius_mm * M_PER_MM,
        scene.tool_mass_kg
    );
    out += "    </body>\n  </worldbody>\n  <actuator>\n";
    for axis in ["x", "y", "z"] {
        let _ = writeln!(
            out,
            r#"    <position name="{axis}" joint="{axis}" kp="{k_n_per_m}" ctrllimited="false"/>"#
        );
    }
    out += "  </actuator>\n</mujoco>\n";
    out
}

/// A box: centre, half sizes along its axes (m) and its orientation.
#[derive(Debug, Clone, Copy, PartialEq)]
struct BoxGeom {
    centre_m: Vec3,
    half_m: Vec3,
    rotation: UnitQuaternion<f64>,
}

impl BoxGeom {
    fn geom(&self, name: &str) -> String {
        let q = self.rotation.quaternion();
        format!(
            "    <geom name=\"{name}\" type=\"box\" pos=\"{}\" size=\"{}\" quat=\"{}\"/>\n",
            join(self.centre_m.iter().copied()),
            join(self.half_m.iter().copied()),
            join([q.w, q.i, q.j, q.k])
        )
    }
}

/// The piece as a box if it is one: eight vertices, six faces whose
/// normals are three orthogonal directions and their opposites.
fn as_box(piece: &ScenePiece) -> Option<BoxGeom> {
    if piece.vertices_mm.len() != 8 || piece.faces.len() != 6 {
        return None;
    }
    let vertices: Vec<Vec3> = piece.vertices_mm.iter().map(|v| Vec3::from(*v)).collect();
    let normal = |face: &[usize]| -> Option<Vec3> {
        let [a, b, c] = [*face.first()?, *face.get(1)?, *face.get(2)?].map(|i| vertices.get(i));
        let (a, b, c) = (a?, b?, c?);
        let n = (b - a).cross(&(c - a));
        (n.norm() > 1e-9).then(|| n.normalize())
    };
    let mut axes: Vec<Vec3> = Vec::new();
    for face in &piece.faces {
        let n = normal(face)?;
        if axes.iter().all(|a| a.dot(&n).abs() < 1.0 - 1e-9) {
            axes.push(n);
        }
    }
    let orthogonal =
        axes.len() == 3 && (0..3).all(|i| (i + 1..3).all(|j| axes[i].dot(&axes[j]).abs() < 1e-9));
    if !orthogonal {
        return None;
    }
    let z = axes[0].cross(&axes[1]);
    let frame = Matrix3::from_columns(&[axes[0], axes[1], z]);
    let centre = vertices.iter().sum::<Vec3>() / 8.0;
    let mut half = Vec3::zeros();
    for (i, axis) in frame.column_iter().enumerate() {
        let along = vertices.iter().map(|v| (v - centre).dot(&axis));
        let (lo, hi) = along.fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), s| {
            (lo.min(s), hi.max(s))
        });
        half[i] = 0.5 * (hi - lo);
    }
    Some(BoxGeom {
        centre_m: centre * M_PER_MM,
        half_m: half * M_PER_MM,
        rotation: UnitQuaternion::from_rotation_matrix(&Rotation3::from_matrix_unchecked(frame)),
    })
}

fn join(values: impl IntoIterator<Item = f64>) -> String {
    let parts: Vec<String> = values.into_iter().map(|v| v.to_string()).collect();
    parts.join(" ")
}
