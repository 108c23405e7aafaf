//! Convex polyhedra and exact closest points: the workpiece and obstacles
//! are unions of convex polyhedra, the held part a sphere (thesis §3.1).
//!
//! Written here rather than taken from parry3d because the sim needs only
//! one query, point-to-convex-polyhedron distance, exactly and in f64; the
//! brute-force hull is fine for the few vertices a workpiece piece has.

use nalgebra::{Matrix3, Vector3};

pub type Vec3 = Vector3<f64>;

/// Tolerance of the hull construction, millimetres.
const HULL_EPS_MM: f64 = 1e-7;

/// A planar face of a convex polyhedron: outward unit normal, offset
/// (`normal·x = offset` on the face) and its vertices in counter-clockwise
/// order seen from outside.
#[derive(Debug, Clone, PartialEq)]
pub struct Face {
    pub normal: Vec3,
    pub offset: f64,
    pub vertices: Vec<Vec3>,
}

/// A convex polyhedron given by its faces.
#[derive(Debug, Clone, PartialEq)]
pub struct ConvexPolyhedron {
    pub faces: Vec<Face>,
    pub vertices: Vec<Vec3>,
}

/// Closest point of a polyhedron to a query point.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Closest {
    pub point: Vec3,
    /// Signed distance: positive outside, negative inside (depth).
    pub distance: f64,
    /// Unit direction from the polyhedron towards the query point (the
    /// outward face normal of the deepest face if inside).
    pub normal: Vec3,
}

/// Points whose hull has no volume.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct NotSolid {
    pub points: usize,
}

impl std::fmt::Display for NotSolid {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "{} points do not span a solid (need at least four points not in one plane)",
            self.points
        )
    }
}

impl std::error::Error for NotSolid {}

impl ConvexPolyhedron {
    /// The convex hull of `points` (at least four, not coplanar).
    pub fn hull(points: &[Vec3]) -> Result<ConvexPolyhedron, NotSolid> {
        let n = points.len();
        let mut faces: Vec<Face> = Vec::new();
        for i in 0..n {
            for j in i + 1..n {
                for k in j + 1..n {
                    let raw = (points[j] - points[i]).cross(&(points[k] - points[i]));
                    if raw.norm() < 1e-9 {
                        continue;
                    }
                    let mut normal = raw.normalize();
                    let mut offset = normal.dot(&points[i]);
                    let (mut above, mut below) = (false, false);
                    for p in points {
                        let s = normal.dot(p) - offset;
                        above |= s > HULL_EPS_MM;
                        below |= s < -HULL_EPS_MM;
                    }
                    if above && below {
                        continue;
                    }
                    if above {
                        normal = -normal;
                        offset = -offset;
                    }
                    let duplicate = faces.iter().any(|f| {
                        (f.normal - normal).norm() < 1e-9 && (f.offset - offset).abs() < 1e-6
                    });
                    if duplicate {
                        continue;
                    }
                    let on: Vec<Vec3> = dedupe(
                        points
                            .iter()
                            .copied()
                            .filter(|p| (normal.dot(p) - offset).abs() <= HULL_EPS_MM)
                            .collect(),
                    );
                    faces.push(Face {
                        normal,
                        offset,
                        vertices: order_ccw(on, normal),
                    });
                }
            }
        }
        if faces.len() < 4 {
            return Err(NotSolid { points: n });
        }
        Ok(ConvexPolyhedron {
            faces,
            vertices: dedupe(points.to_vec()),
        })
    }

    /// An axis-aligned box.
    pub fn cuboid(min: Vec3, max: Vec3) -> Result<ConvexPolyhedron, NotSolid> {
        let mut pts = Vec::with_capacity(8);
        for &x in &[min.x, max.x] {
            for &y in &[min.y, max.y] {
                for &z in &[min.z, max.z] {
                    pts.push(Vec3::new(x, y, z));
                }
            }
        }
        ConvexPolyhedron::hull(&pts)
    }

    /// The polyhedron moved by `x -> rotation * x + translation`.
    pub fn transformed(&self, rotation: &Matrix3<f64>, translation: &Vec3) -> ConvexPolyhedron {
        let map = |p: &Vec3| rotation * p + translation;
        ConvexPolyhedron {
            faces: self
                .faces
                .iter()
                .map(|f| {
                    let normal = rotation * f.normal;
                    let vertices: Vec<Vec3> = f.vertices.iter().map(map).collect();
                    Face {
                        normal,
                        offset: normal.dot(&vertices[0]),
                        vertices,
                    }
                })
                .collect(),
            vertices: self.vertices.iter().map(map).collect(),
        }
    }

    /// Exact closest point to `q` (on the boundary), with signed distance.
    pub fn closest(&self, q: &Vec3) -> Closest {
        let mut deepest: Option<(f64, &Face)> = None;
        for f in &self.faces {
            let s = f.normal.dot(q) - f.offset;
            if deepest.is_none_or(|(d, _)| s > d) {
                deepest = Some((s, f));
            }
        }
        if let Some((s, f)) = deepest {
            if s <= 0.0 {
                // Inside (or on the boundary): the nearest face is the one
                // with the largest signed plane distance.
                return Closest {
                    point: q - f.normal * s,
                    distance: s,
                    normal: f.normal,
                };
            }
        }
        let mut best = Closest {
            point: *q,
            distance: f64::INFINITY,
            normal: Vec3::z(),
        };
        for f in &self.faces {
            let s = f.normal.dot(q) - f.offset;
            if s <= 0.0 {
                continue; // a point outside is closest to a face it is outside of
            }
            let p = closest_on_face(f, q);
            let d = (q - p).norm();
            if d < best.distance {
                best = Closest {
                    point: p,
                    distance: d,
                    normal: (q - p) / d,
                };
            }
        }
        best
    }

    /// [`ConvexPolyhedron::closest`] unless `q` is at least `limit` away:
    /// every face plane bounds the polyhedron, so the largest signed plane
    /// distance is a lower bound of the distance, found without the face
    /// search.
    pub fn closest_within(&self, q: &Vec3, limit: f64) -> Option<Closest> {
        let bound = self
            .faces
            .iter()
            .map(|f| f.normal.dot(q) - f.offset)
            .fold(f64::NEG_INFINITY, f64::max);
        (bound < limit).then(|| self.closest(q))
    }

    /// Whether `q` lies inside (or on) the polyhedron, within `tol`.
    pub fn contains(&self, q: &Vec3, tol: f64) -> bool {
        self.faces.iter().all(|f| f.normal.dot(q) - f.offset <= tol)
    }
}

fn dedupe(points: Vec<Vec3>) -> Vec<Vec3> {
    let mut out: Vec<Vec3> = Vec::with_capacity(points.len());
    for p in points {
        if !out.iter().any(|o| (o - p).norm() < 1e-9) {
            out.push(p);
        }
    }
    out
}

/// Orders coplanar points counter-clockwise about `normal`.
fn order_ccw(mut pts: Vec<Vec3>, normal: Vec3) -> Vec<Vec3> {
    let centre = pts.iter().sum::<Vec3>() / pts.len() as f64;
    let u = (pts[0] - centre).normalize();
    let v = normal.cross(&u);
    pts.sort_by(|a, b| {
        let aa = (a - centre).dot(&v).atan2((a - centre).dot(&u));
        let ab = (b - centre).dot(&v).atan2((b - centre).dot(&u));
        aa.total_cmp(&ab)
    });
    pts
}

/// Closest point of a convex planar polygon to `q`.
fn closest_on_face(f: &Face, q: &Vec3) -> Vec3 {
    let projected = q - f.normal * (f.normal.dot(q) - f.offset);
    let n = f.vertices.len();
    let inside = (0..n).all(|i| {
        let a = f.vertices[i];
        let b = f.vertices[(i + 1) % n];
        (b - a).cross(&(projected - a)).dot(&f.normal) >= 0.0
    });
    if inside {
        return projected;
    }
    (0..n)
        .map(|i| closest_on_segment(&f.vertices[i], &f.vertices[(i + 1) % n], q))
        .min_by(|a, b| (a - q).norm().total_cmp(&(b - q).norm()))
        .unwrap_or(projected)
}

/// Closest point of the segment `a`–`b` to `q`.
pub fn closest_on_segment(a: &Vec3, b: &Vec3, q: &Vec3) -> Vec3 {
    let ab = b - a;
    let len2 = ab.norm_squared();
    if len2 == 0.0 {
        return *a;
    }
    let t = ((q - a).dot(&ab) / len2).clamp(0.0, 1.0);
    a + ab * t
}

/// Rotation `Rz·Ry·Rx` from angles about x, y, z in degrees.
pub fn rotation_xyz_deg(angles_deg: [f64; 3]) -> Matrix3<f64> {
    let [ax, ay, az] = angles_deg.map(f64::to_radians);
    let rx = nalgebra::Rotation3::from_axis_angle(&Vec3::x_axis(), ax);
    let ry = nalgebra::Rotation3::from_axis_angle(&Vec3::y_axis(), ay);
    let rz = nalgebra::Rotation3::from_axis_angle(&Vec3::z_axis(), az);
    (rz * ry * rx).into_inner()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn unit_cube() -> ConvexPolyhedron {
        ConvexPolyhedron::cuboid(Vec3::zeros(), Vec3::new(1.0, 1.0, 1.0)).expect("cube")
    }

    #[test]
    fn cube_has_six_square_faces() {
        let c = unit_cube();
        assert_eq!(c.faces.len(), 6);
        assert!(c.faces.iter().all(|f| f.vertices.len() == 4));
    }

    #[test]
    fn closest_point_regions_of_a_cube() {
        let c = unit_cube();
        // Face region: straight above the top face.
        let a = c.closest(&Vec3::new(0.3, 0.4, 3.0));
        assert!(
            (a.distance - 2.0).abs() < 1e-12 && (a.point - Vec3::new(0.3, 0.4, 1.0)).norm() < 1e-12
        );
        // Edge region: closest point on the edge x=1, z=1.
        let b = c.closest(&Vec3::new(2.0, 0.5, 2.0));
        assert!((b.distance - 2f64.sqrt()).abs() < 1e-12);
        // Vertex region.
        let v = c.closest(&Vec3::new(2.0, 2.0, 2.0));
        assert!((v.distance - 3f64.sqrt()).abs() < 1e-12);
        // Inside: depth to the nearest face, negative.
        let i = c.closest(&Vec3::new(0.5, 0.5, 0.9));
        assert!((i.distance + 0.1).abs() < 1e-12 && (i.normal - Vec3::z()).norm() < 1e-12);
    }

    #[test]
    fn closest_point_matches_brute_force_sampling() {
        // Independent truth: the minimum distance over a dense grid of points
        // on the boundary of a tetrahedron is never below the exact answer,
        // and comes within the grid spacing of it.
        let t = ConvexPolyhedron::hull(&[
            Vec3::new(0.0, 0.0, 0.0),
            Vec3::new(4.0, 0.0, 0.0),
            Vec3::new(0.0, 3.0, 0.0),
            Vec3::new(1.0, 1.0, 5.0),
        ])
        .expect("tetrahedron");
        assert_eq!(t.faces.len(), 4);
        let queries = [
            Vec3::new(3.0, 3.0, 3.0),
            Vec3::new(-1.0, -2.0, 0.5),
            Vec3::new(1.0, 1.0, -2.0),
        ];
        for q in queries {
            let exact = t.closest(&q).distance;
            let mut best = f64::INFINITY;
            for f in &t.faces {
                let (a, b, c) = (f.vertices[0], f.vertices[1], f.vertices[2]);
                let steps = 200;
                for i in 0..=steps {
                    for j in 0..=steps - i {
                        let p = a
                            + (b - a) * (i as f64 / steps as f64)
                            + (c - a) * (j as f64 / steps as f64);
                        best = best.min((q - p).norm());
                    }
                }
            }
            assert!(
                best >= exact - 1e-9,
                "{q:?}: sampled {best} < exact {exact}"
            );
            assert!(best - exact < 0.05, "{q:?}: sampled {best} exact {exact}");
        }
    }

    #[test]
    fn coplanar_points_are_rejected() {
        let flat = [
            Vec3::zeros(),
            Vec3::x(),
            Vec3::y(),
            Vec3::new(1.0, 1.0, 0.0),
        ];
        assert!(ConvexPolyhedron::hull(&flat).is_err());
    }
}
