//! Detectable workpiece misalignment of each demonstration (thesis
//! §3.4.3–3.4.5): the nominal surface (eq. 3.9, 3.10), the rotation that
//! takes it to each demonstration's detected surface (axis eq. 3.11/3.16,
//! angle 3.12/3.17, matrix 3.14/3.19), and the demonstrations moved into the
//! detected frame: paths on the surface for X_A (3.15) and the force
//! direction θ(s) for F_A (3.20, 3.21).

use nalgebra::{Matrix3, Vector3};

/// A right-handed frame aligned with the nominal surface, axes in world
/// coordinates. One surface: `y` is the normal f̂_cⁿ. Two surfaces: `x` is
/// the direction of motion v̂ⁿ and `y` the nominal constraint force.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SurfaceFrame {
    pub x: Vector3<f64>,
    pub y: Vector3<f64>,
    pub z: Vector3<f64>,
}

impl SurfaceFrame {
    /// `y` along `normal`; `x` along `in_plane` projected onto the surface
    /// (any perpendicular when it is parallel to the normal).
    pub fn with_normal(normal: Vector3<f64>, in_plane: Vector3<f64>) -> SurfaceFrame {
        let y = normal.normalize();
        let x = orthogonal_part(in_plane, y);
        SurfaceFrame {
            x,
            y,
            z: x.cross(&y),
        }
    }

    /// `x` along `direction`; `y` along `force` made perpendicular to it.
    pub fn with_direction(direction: Vector3<f64>, force: Vector3<f64>) -> SurfaceFrame {
        let x = direction.normalize();
        let y = orthogonal_part(force, x);
        SurfaceFrame {
            x,
            y,
            z: x.cross(&y),
        }
    }

    /// Rows are the axes: world → frame.
    pub fn world_to_frame(&self) -> Matrix3<f64> {
        Matrix3::from_rows(&[self.x.transpose(), self.y.transpose(), self.z.transpose()])
    }

    pub fn to_frame(&self, v: Vector3<f64>) -> Vector3<f64> {
        self.world_to_frame() * v
    }
}

/// The unit part of `v` perpendicular to unit `axis`; a fixed perpendicular
/// when `v` has none.
fn orthogonal_part(v: Vector3<f64>, axis: Vector3<f64>) -> Vector3<f64> {
    let p = v - v.dot(&axis) * axis;
    p.try_normalize(1e-9).unwrap_or_else(|| {
        let helper = if axis.x.abs() < 0.9 {
            Vector3::x()
        } else {
            Vector3::y()
        };
        (helper - helper.dot(&axis) * axis).normalize()
    })
}

/// eq. 3.9 / 3.10: the normalised sum of per-demonstration unit directions.
pub fn nominal_direction(directions: &[Vector3<f64>]) -> Option<Vector3<f64>> {
    directions
        .iter()
        .map(|d| d.normalize())
        .sum::<Vector3<f64>>()
        .try_normalize(1e-9)
}

/// The detected misalignment of one demonstration.
#[derive(Debug, Clone, PartialEq)]
pub struct DemoMisalignment {
    pub demo: String,
    /// The demonstration's detected direction (f̂_c,i or v̂_i), world frame.
    pub detected: Vector3<f64>,
    /// Unit rotation axis r̂_i, world frame (zero when φ_i = 0).
    pub axis_world: Vector3<f64>,
    /// φ_i, radians (eq. 3.12 / 3.17).
    pub angle_rad: f64,
    /// α of eq. 3.13 / 3.18: where the axis lies in the surface frame.
    pub alpha_rad: f64,
    /// R_wp in the surface frame (eq. 3.14 / 3.19).
    pub rotation: Matrix3<f64>,
}

/// One surface (eq. 3.11–3.14): the rotation taking the nominal normal
/// (frame `y`) to the detected normal `n_i`.
pub fn one_surface(frame: &SurfaceFrame, demo: &str, n_i: Vector3<f64>) -> DemoMisalignment {
    let n_i = n_i.normalize();
    let r = frame.y.cross(&n_i); // eq. 3.11
    let phi = frame.y.dot(&n_i).clamp(-1.0, 1.0).acos(); // eq. 3.12
    let r_f = frame.to_frame(r);
    // eq. 3.13: r̂ = (−sin α, 0, cos α) in the surface frame
    let alpha = if r_f.norm() > 1e-15 {
        (-r_f.x).atan2(r_f.z)
    } else {
        0.0
    };
    DemoMisalignment {
        demo: demo.to_string(),
        detected: n_i,
        axis_world: r.try_normalize(1e-15).unwrap_or_else(Vector3::zeros),
        angle_rad: phi,
        alpha_rad: alpha,
        rotation: rotation_one_surface(phi, alpha),
    }
}

/// Two surfaces (eq. 3.16–3.19): the rotation taking the nominal direction
/// of motion (frame `x`) to the detected direction `v_i`.
pub fn two_surfaces(frame: &SurfaceFrame, demo: &str, v_i: Vector3<f64>) -> DemoMisalignment {
    let v_i = v_i.normalize();
    let r = frame.x.cross(&v_i); // eq. 3.16
    let phi = frame.x.dot(&v_i).clamp(-1.0, 1.0).acos(); // eq. 3.17
    let r_f = frame.to_frame(r);
    // eq. 3.18: r̂ = (0, sin α, cos α) in the surface frame
    let alpha = if r_f.norm() > 1e-15 {
        r_f.y.atan2(r_f.z)
    } else {
        0.0
    };
    DemoMisalignment {
        demo: demo.to_string(),
        detected: v_i,
        axis_world: r.try_normalize(1e-15).unwrap_or_else(Vector3::zeros),
        angle_rad: phi,
        alpha_rad: alpha,
        rotation: rotation_two_surfaces(phi, alpha),
    }
}

/// eq. 3.14: rotation by φ about (−sin α, 0, cos α).
pub fn rotation_one_surface(phi: f64, alpha: f64) -> Matrix3<f64> {
    let (sp, cp) = phi.sin_cos();
    let (sa, ca) = alpha.sin_cos();
    Matrix3::new(
        cp + (1.0 - cp) * sa * sa,
        -sp * ca,
        -(1.0 - cp) * sa * ca,
        sp * ca,
        cp,
        sp * sa,
        -(1.0 - cp) * sa * ca,
        -sp * sa,
        cp + (1.0 - cp) * ca * ca,
    )
}

/// eq. 3.19: rotation by φ about (0, sin α, cos α).
pub fn rotation_two_surfaces(phi: f64, alpha: f64) -> Matrix3<f64> {
    let (sp, cp) = phi.sin_cos();
    let (sa, ca) = alpha.sin_cos();
    Matrix3::new(
        cp,
        -sp * ca,
        sp * sa,
        sp * ca,
        cp + (1.0 - cp) * sa * sa,
        (1.0 - cp) * sa * ca,
        -sp * sa,
        (1.0 - cp) * sa * ca,
        cp + (1.0 - cp) * ca * ca,
    )
}

/// eq. 3.15: x'_i(s) = R_wpᵀ [x_i(s) − x_i(0)] in the surface frame. Returns
/// every sample as (x', y', z'); y' is the residual off the detected surface.
pub fn into_detected_frame(
    frame: &SurfaceFrame,
    m: &DemoMisalignment,
    positions: &[Vector3<f64>],
) -> Vec<Vector3<f64>> {
    let Some(start) = positions.first().copied() else {
        return Vec::new();
    };
    let to_detected = m.rotation.transpose() * frame.world_to_frame();
    positions
        .iter()
        .map(|p| to_detected * (p - start))
        .collect()
}

/// eq. 3.20–3.21: the direction θ = atan2(f'_z, f'_y) of a constraint force
/// in the detected frame of a two-surface demonstration.
pub fn force_angle(
    frame: &SurfaceFrame,
    m: &DemoMisalignment,
    constraint_force: Vector3<f64>,
) -> f64 {
    let f = m.rotation.transpose() * frame.to_frame(constraint_force);
    f.z.atan2(f.y)
}

/// Rotations about each axis of the frame of an ambiguous state (x = v̂ⁿ,
/// y = f̂_cⁿ), from one demonstration's f̂_c and v̂ (§3.5.2.3). For a small
/// rotation, R e_y ≈ (−φ_z, 1, φ_x) and R e_x ≈ (1, φ_z, −φ_y).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AxisAngles {
    pub phi_x_rad: f64,
    pub phi_y_rad: f64,
    pub phi_z_rad: f64,
}

pub fn axis_angles(
    frame: &SurfaceFrame,
    force_dir: Vector3<f64>,
    motion_dir: Vector3<f64>,
) -> AxisAngles {
    let f = frame.to_frame(force_dir);
    let v = frame.to_frame(motion_dir);
    // φ_z moves both directions: average what each detects.
    let phi_z_from_f = (-f.x).atan2(f.y);
    let phi_z_from_v = v.y.atan2(v.x);
    AxisAngles {
        phi_x_rad: f.z.atan2(f.y),
        phi_y_rad: (-v.z).atan2(v.x),
        phi_z_rad: 0.5 * (phi_z_from_f + phi_z_from_v),
    }
}
