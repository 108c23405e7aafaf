//! Free-motion paths of the simulated human: a smooth curve through via
//! points (Catmull–Rom), travelled with a minimum-jerk profile, with slow
//! side-to-side wiggles (the "unnecessary motion" of thesis §2.3).

use crate::geometry::Vec3;

/// A dense polyline with its cumulative arc length.
#[derive(Debug, Clone)]
pub struct Polyline {
    points: Vec<Vec3>,
    arc_mm: Vec<f64>,
}

impl Polyline {
    /// Catmull–Rom spline through `pts` (first and last points repeated).
    pub fn through(pts: &[Vec3]) -> Polyline {
        let mut points = Vec::new();
        if pts.len() == 1 {
            points.push(pts[0]);
        }
        for i in 0..pts.len().saturating_sub(1) {
            let p0 = pts[i.saturating_sub(1)];
            let p1 = pts[i];
            let p2 = pts[i + 1];
            let p3 = pts[(i + 2).min(pts.len() - 1)];
            let steps = 40;
            for k in 0..steps {
                let t = k as f64 / steps as f64;
                let (t2, t3) = (t * t, t * t * t);
                let p = (p1 * 2.0
                    + (p2 - p0) * t
                    + (p0 * 2.0 - p1 * 5.0 + p2 * 4.0 - p3) * t2
                    + (p1 * 3.0 - p0 - p2 * 3.0 + p3) * t3)
                    * 0.5;
                points.push(p);
            }
        }
        if pts.len() > 1 {
            points.push(pts[pts.len() - 1]);
        }
        let mut arc_mm = vec![0.0];
        for w in points.windows(2) {
            let last = arc_mm[arc_mm.len() - 1];
            arc_mm.push(last + (w[1] - w[0]).norm());
        }
        Polyline { points, arc_mm }
    }

    pub fn length_mm(&self) -> f64 {
        self.arc_mm[self.arc_mm.len() - 1]
    }

    /// Point and unit tangent at arc length `s`.
    pub fn at(&self, s: f64) -> (Vec3, Vec3) {
        let s = s.clamp(0.0, self.length_mm());
        let i = match self.arc_mm.binary_search_by(|a| a.total_cmp(&s)) {
            Ok(i) => i.min(self.points.len().saturating_sub(2)),
            Err(i) => i.saturating_sub(1).min(self.points.len().saturating_sub(2)),
        };
        if self.points.len() < 2 {
            return (self.points[0], Vec3::x());
        }
        let (a, b) = (self.points[i], self.points[i + 1]);
        let seg = self.arc_mm[i + 1] - self.arc_mm[i];
        let f = if seg > 0.0 {
            (s - self.arc_mm[i]) / seg
        } else {
            0.0
        };
        let tangent = if seg > 0.0 { (b - a) / seg } else { Vec3::x() };
        (a + (b - a) * f, tangent)
    }
}

/// Minimum-jerk position fraction at normalised time u ∈ [0, 1].
pub fn minimum_jerk(u: f64) -> f64 {
    let u = u.clamp(0.0, 1.0);
    u * u * u * (10.0 - 15.0 * u + 6.0 * u * u)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn spline_passes_through_its_points() {
        let pts = [
            Vec3::zeros(),
            Vec3::new(100.0, 50.0, 0.0),
            Vec3::new(200.0, 0.0, 0.0),
        ];
        let p = Polyline::through(&pts);
        assert!((p.at(0.0).0 - pts[0]).norm() < 1e-12);
        assert!((p.at(p.length_mm()).0 - pts[2]).norm() < 1e-12);
        // Longer than the chords, not much longer.
        let chords = (pts[1] - pts[0]).norm() + (pts[2] - pts[1]).norm();
        assert!(p.length_mm() >= chords * 0.99 && p.length_mm() < chords * 1.1);
    }

    #[test]
    fn minimum_jerk_is_monotone_with_rest_at_the_ends() {
        assert_eq!(minimum_jerk(0.0), 0.0);
        assert_eq!(minimum_jerk(1.0), 1.0);
        assert!((minimum_jerk(0.5) - 0.5).abs() < 1e-12);
        let mut last = 0.0;
        for i in 1..=100 {
            let v = minimum_jerk(i as f64 / 100.0);
            assert!(v >= last);
            last = v;
        }
    }
}
