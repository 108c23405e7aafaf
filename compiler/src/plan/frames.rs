//! Constraint frames from their defining vectors (grammar/LANGUAGE.md,
//! Frames): in a surface frame y is the normal, in an edge frame x is the
//! free direction; z = x × y completes a right-handed frame.

use super::FrameKind;
use nalgebra::{Rotation3, Unit, Vector3};

/// The component of `v` perpendicular to `axis`, normalised; `None` when
/// `v` is (nearly) parallel to it.
fn perpendicular(v: Vector3<f64>, axis: &Unit<Vector3<f64>>) -> Option<Unit<Vector3<f64>>> {
    Unit::try_new(v - axis.as_ref() * axis.dot(&v), 1e-6)
}

/// A reference axis perpendicular to `axis`: `first` projected, or
/// `second` when `axis` is within 45° of `first`.
fn reference(
    axis: &Unit<Vector3<f64>>,
    first: Vector3<f64>,
    second: Vector3<f64>,
) -> Unit<Vector3<f64>> {
    let pick = if axis.dot(&first).abs() > std::f64::consts::FRAC_1_SQRT_2 {
        second
    } else {
        first
    };
    // `pick` is at least 45° from `axis`, so the projection exists.
    perpendicular(pick, axis).unwrap_or(Vector3::x_axis())
}

/// The rotation whose columns are the frame's x, y, z axes in world
/// coordinates.
pub fn constraint_frame(
    kind: FrameKind,
    normal: Option<Vector3<f64>>,
    direction: Option<Vector3<f64>>,
) -> Rotation3<f64> {
    let (x, y) = match kind {
        FrameKind::World | FrameKind::Tool => return Rotation3::identity(),
        FrameKind::Surface => {
            let y = Unit::new_normalize(normal.unwrap_or(Vector3::y()));
            let x = direction
                .and_then(|d| perpendicular(d, &y))
                .unwrap_or_else(|| reference(&y, Vector3::x(), Vector3::y()));
            (x, y)
        }
        FrameKind::Edge => {
            let x = Unit::new_normalize(direction.unwrap_or(Vector3::x()));
            let y = normal
                .and_then(|n| perpendicular(n, &x))
                .unwrap_or_else(|| reference(&x, -Vector3::z(), Vector3::y()));
            (x, y)
        }
    };
    let z = x.cross(&y);
    Rotation3::from_basis_unchecked(&[x.into_inner(), y.into_inner(), z])
}

#[cfg(test)]
mod tests {
    use super::*;

    fn orthonormal(r: &Rotation3<f64>) {
        let m = r.matrix();
        assert!((m.transpose() * m - nalgebra::Matrix3::identity()).norm() < 1e-12);
        assert!((m.determinant() - 1.0).abs() < 1e-12);
    }

    #[test]
    fn surface_frame_has_the_normal_as_y() {
        let n = Vector3::new(0.01, -0.03, -1.0).normalize();
        let r = constraint_frame(FrameKind::Surface, Some(n), None);
        orthonormal(&r);
        assert!((r * Vector3::y() - n).norm() < 1e-12);
        // x is world x projected onto the surface.
        let x = r * Vector3::x();
        assert!(x.x > 0.99 && x.dot(&n).abs() < 1e-12);
    }

    #[test]
    fn surface_normal_near_world_x_uses_world_y() {
        let r = constraint_frame(FrameKind::Surface, Some(Vector3::x()), None);
        orthonormal(&r);
        assert!((r * Vector3::x() - Vector3::y()).norm() < 1e-12);
    }

    #[test]
    fn edge_frame_has_the_direction_as_x_and_presses_down_without_a_normal() {
        let d = Vector3::new(1.0, -0.03, 0.02).normalize();
        let r = constraint_frame(FrameKind::Edge, None, Some(d));
        orthonormal(&r);
        assert!((r * Vector3::x() - d).norm() < 1e-12);
        assert!((r * Vector3::y()).z < -0.99);
    }
}
