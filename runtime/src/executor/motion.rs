//! The reference trajectory of one subtask: the plan's motion as a polyline
//! in world coordinates, from where the subtask starts, walked at the
//! subtask's speed. Past the last point a path goes on along its last
//! segment while an `until` predicate is still to come (LANGUAGE.md, `path`).

use nalgebra::{Rotation3, Vector3};
use phd_compiler::plan::{Motion, PointFrame};

/// The polyline from the robot's start onto a path. A world path begins
/// where the demonstrations began; a robot the previous subtask carried
/// past that point (over the edge it slid up, say) joins the first segment
/// where it passes nearest instead of going back along it, which would drag
/// it across what it just left. Constraint-frame paths start at the robot.
fn joined(start_mm: Vector3<f64>, frame: PointFrame, path: Vec<Vector3<f64>>) -> Vec<Vector3<f64>> {
    let mut points = vec![start_mm];
    match (frame, path.as_slice()) {
        (PointFrame::World, [a, b, rest @ ..]) => {
            let ab = b - a;
            let u = ((start_mm - a).dot(&ab) / ab.norm_squared().max(1e-12)).clamp(0.0, 1.0);
            points.push(a + ab * u);
            points.push(*b);
            points.extend_from_slice(rest);
        }
        _ => points.extend(path),
    }
    points
}

/// A polyline walked at constant speed from its first point.
#[derive(Debug, Clone)]
pub struct Trajectory {
    points: Vec<Vector3<f64>>,
    /// Cumulative length at each point.
    lengths: Vec<f64>,
    /// Go on along the last segment past its end.
    extend: bool,
}

impl Trajectory {
    /// The trajectory of `motion` starting at `start_mm`. `frame` is the
    /// constraint frame (columns: axes in world) for points given in it;
    /// `extend` says whether to go on past the end (there are predicates).
    pub fn new(
        motion: &Motion,
        start_mm: Vector3<f64>,
        frame: &Rotation3<f64>,
        extend: bool,
    ) -> Self {
        let place = |pf: PointFrame, p: &Vector3<f64>| match pf {
            PointFrame::World => *p,
            // Constraint-frame points are relative to the subtask's start.
            PointFrame::Constraint => start_mm + frame * p,
        };
        let (mut points, extend) = match motion {
            Motion::Hold => (vec![start_mm], false),
            Motion::Path {
                frame: pf,
                points_mm,
                ..
            } => {
                let placed: Vec<Vector3<f64>> = points_mm.iter().map(|p| place(*pf, p)).collect();
                (joined(start_mm, *pf, placed), extend)
            }
            // A direction walked without end: its "last segment" is itself.
            Motion::Along { direction } => (vec![start_mm, start_mm + direction], true),
            Motion::To {
                frame: pf,
                point_mm,
            } => (vec![start_mm, place(*pf, point_mm)], false),
        };
        // Zero-length segments (a path starting where the robot already is)
        // have no direction to extend along.
        points.dedup_by(|a, b| (*a - *b).norm() < 1e-9);
        let mut lengths = vec![0.0];
        for w in points.windows(2) {
            let last = lengths[lengths.len() - 1];
            lengths.push(last + (w[1] - w[0]).norm());
        }
        let extend = extend && points.len() >= 2;
        Trajectory {
            points,
            lengths,
            extend,
        }
    }

    /// Length of the polyline (without any extension), mm.
    pub fn length_mm(&self) -> f64 {
        self.lengths[self.lengths.len() - 1]
    }

    /// The last point of the polyline.
    pub fn end_mm(&self) -> Vector3<f64> {
        self.points[self.points.len() - 1]
    }

    /// Whether the walk goes on past the end.
    pub fn extends(&self) -> bool {
        self.extend
    }

    /// The reference point at arc length `s_mm` from the start, and whether
    /// the polyline's end has been passed.
    pub fn at(&self, s_mm: f64) -> (Vector3<f64>, bool) {
        let total = self.length_mm();
        if s_mm >= total {
            let end = self.end_mm();
            if !self.extend {
                return (end, true);
            }
            let dir = phd_compiler::plan::extension_direction(&self.points)
                .unwrap_or_else(Vector3::zeros);
            return (end + dir * (s_mm - total), true);
        }
        let s = s_mm.max(0.0);
        let i = self
            .lengths
            .partition_point(|&l| l <= s)
            .clamp(1, self.points.len() - 1);
        let (a, b) = (self.points[i - 1], self.points[i]);
        let seg = self.lengths[i] - self.lengths[i - 1];
        let t = if seg > 0.0 {
            (s - self.lengths[i - 1]) / seg
        } else {
            1.0
        };
        (a + (b - a) * t, false)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn v(x: f64, y: f64, z: f64) -> Vector3<f64> {
        Vector3::new(x, y, z)
    }

    #[test]
    fn a_robot_past_the_first_point_joins_the_first_segment() {
        let motion = Motion::Path {
            frame: PointFrame::World,
            points_mm: vec![v(0.0, 0.0, 0.0), v(20.0, 0.0, 10.0), v(40.0, 0.0, 10.0)],
            buffer_mm: 1.0,
        };
        // Starts 8 mm along x, 1 mm below the first segment: joins it at
        // its projection (x = 6.4 + 1.6 = 8 → u = 0.36, (7.2, 0, 3.6)), and
        // never goes back to the first point.
        let t = Trajectory::new(&motion, v(8.0, 0.0, 3.0), &Rotation3::identity(), false);
        let ab = v(20.0, 0.0, 10.0);
        let u = v(8.0, 0.0, 3.0).dot(&ab) / ab.norm_squared();
        let join = ab * u;
        assert!((t.at((join - v(8.0, 0.0, 3.0)).norm()).0 - join).norm() < 1e-9);
        let before_join = (0..=100)
            .map(|k| t.at(k as f64 * 0.5).0.x)
            .fold(f64::INFINITY, f64::min);
        assert!(before_join >= join.x.min(8.0) - 1e-9, "{before_join}");
        // A robot at the first point walks the path as written.
        let t = Trajectory::new(&motion, v(0.0, 0.0, 0.0), &Rotation3::identity(), false);
        assert!((t.length_mm() - (500f64.sqrt() + 20.0)).abs() < 1e-9);
    }

    #[test]
    fn a_world_path_starts_where_the_robot_is_and_extends_its_last_segment() {
        let motion = Motion::Path {
            frame: PointFrame::World,
            points_mm: vec![v(3.0, 4.0, 0.0), v(3.0, 4.0, 10.0)],
            buffer_mm: 1.0,
        };
        let t = Trajectory::new(&motion, v(0.0, 0.0, 0.0), &Rotation3::identity(), true);
        // 3-4-5 triangle, then 10 mm up: total 15 mm.
        assert!((t.length_mm() - 15.0).abs() < 1e-12);
        let (p, past) = t.at(2.5);
        assert!((p - v(1.5, 2.0, 0.0)).norm() < 1e-12 && !past);
        let (p, _) = t.at(7.0);
        assert!((p - v(3.0, 4.0, 2.0)).norm() < 1e-12);
        let (p, past) = t.at(20.0);
        assert!((p - v(3.0, 4.0, 15.0)).norm() < 1e-12 && past);
        // Without predicates it stops at the end.
        let t = Trajectory::new(&motion, v(0.0, 0.0, 0.0), &Rotation3::identity(), false);
        assert_eq!(t.at(20.0), (v(3.0, 4.0, 10.0), true));
    }

    #[test]
    fn constraint_frame_points_are_relative_to_the_start_and_rotated() {
        // Frame: x = world y, y = world -x, z = world z (a rotation about z).
        let r = Rotation3::from_axis_angle(&Vector3::z_axis(), std::f64::consts::FRAC_PI_2);
        let motion = Motion::To {
            frame: PointFrame::Constraint,
            point_mm: v(10.0, 0.0, 5.0),
        };
        let start = v(100.0, 0.0, 0.0);
        let t = Trajectory::new(&motion, start, &r, true);
        let (end, _) = t.at(1e3);
        assert!((end - v(100.0, 10.0, 5.0)).norm() < 1e-9, "{end}");
        // `move along` never ends by itself.
        let along = Motion::Along {
            direction: v(0.0, 0.0, -1.0),
        };
        let t = Trajectory::new(&along, start, &r, false);
        assert!((t.at(30.0).0 - v(100.0, 0.0, -30.0)).norm() < 1e-12);
        // Hold stays put.
        let t = Trajectory::new(&Motion::Hold, start, &r, true);
        assert_eq!(t.at(5.0), (start, true));
    }
}
