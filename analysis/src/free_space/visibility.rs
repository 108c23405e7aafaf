//! The exact shortest path in a polygon with holes (thesis §2.2.4 when the
//! buffered region encloses an area the path may not cross). A shortest
//! path bends only at corners that point into the free space (reflex
//! corners of the outer boundary, convex corners of a hole), where it is
//! tangent to the boundary; so it is the shortest route through the graph
//! of such corners that see each other, plus start and target, which A*
//! finds while testing visibility only for the edges it relaxes. Each hole
//! is passed on the shorter side because every side is in the graph.

use std::cmp::Ordering;
use std::collections::BinaryHeap;

use super::error::FreeSpaceError;
use super::geometry::{cross2, dist2, point_in_polygon, signed_area, sub2, P2};

/// Distance below which a point counts as on a segment, mm (far below the
/// polygon grid of 0.1 µm).
const ON_MM: f64 = 1e-7;

/// A ring of the region's boundary, oriented with the free space on its
/// left: the outer contour counter-clockwise, holes clockwise.
struct Rings {
    rings: Vec<Vec<P2>>,
}

fn orient(a: P2, b: P2, c: P2) -> f64 {
    cross2(sub2(b, a), sub2(c, a))
}

/// Signed distance of `c` from the line `a b` (> 0 on its left).
fn side(a: P2, b: P2, c: P2) -> f64 {
    let l = dist2(a, b);
    if l == 0.0 {
        0.0
    } else {
        orient(a, b, c) / l
    }
}

impl Rings {
    fn new(outer: &[P2], holes: &[Vec<P2>]) -> Rings {
        let oriented = |ring: &[P2], ccw: bool| {
            let mut r = ring.to_vec();
            if (signed_area(&r) > 0.0) != ccw {
                r.reverse();
            }
            r
        };
        let mut rings = vec![oriented(outer, true)];
        rings.extend(holes.iter().map(|h| oriented(h, false)));
        Rings { rings }
    }

    fn edges(&self) -> impl Iterator<Item = (P2, P2)> + '_ {
        self.rings.iter().flat_map(|r| {
            let n = r.len();
            (0..n).map(move |i| (r[i], r[(i + 1) % n]))
        })
    }

    /// Inside the outer contour and outside every hole, or on a boundary.
    fn free(&self, p: P2) -> bool {
        let on_boundary = self
            .edges()
            .any(|(a, b)| super::geometry::point_segment_distance(p, a, b) <= ON_MM);
        on_boundary
            || (point_in_polygon(p, &self.rings[0])
                && !self.rings[1..].iter().any(|h| point_in_polygon(p, h)))
    }

    /// Corners where a shortest path may bend, with their neighbours: the
    /// boundary turns right there (free space on the left), so the corner
    /// points into the free space.
    fn corners(&self) -> Vec<(P2, P2, P2)> {
        let mut out = Vec::new();
        for r in &self.rings {
            let n = r.len();
            for i in 0..n {
                let (prev, v, next) = (r[(i + n - 1) % n], r[i], r[(i + 1) % n]);
                if side(prev, v, next) < -ON_MM {
                    out.push((prev, v, next));
                }
            }
        }
        out
    }

    /// Whether segment `a b` lies in the free space: it crosses no edge,
    /// and between the boundary vertices it touches it runs inside.
    fn visible(&self, a: P2, b: P2) -> bool {
        let mut cuts = vec![0.0, 1.0];
        let ab = sub2(b, a);
        let len2 = ab[0] * ab[0] + ab[1] * ab[1];
        for (c, d) in self.edges() {
            let (s1, s2) = (side(a, b, c), side(a, b, d));
            let (s3, s4) = (side(c, d, a), side(c, d, b));
            let proper = ((s1 > ON_MM && s2 < -ON_MM) || (s1 < -ON_MM && s2 > ON_MM))
                && ((s3 > ON_MM && s4 < -ON_MM) || (s3 < -ON_MM && s4 > ON_MM));
            if proper {
                return false;
            }
            if s1.abs() <= ON_MM && len2 > 0.0 {
                let t = ((c[0] - a[0]) * ab[0] + (c[1] - a[1]) * ab[1]) / len2;
                if t > 0.0 && t < 1.0 {
                    cuts.push(t);
                }
            }
        }
        cuts.sort_by(f64::total_cmp);
        cuts.windows(2).all(|w| {
            let t = (w[0] + w[1]) / 2.0;
            w[1] - w[0] <= 1e-12 || self.free([a[0] + t * ab[0], a[1] + t * ab[1]])
        })
    }
}

/// A path through corner `v` (neighbours `prev`, `next`) towards `w` can
/// only be shortest if it is tangent there: both neighbours on one side.
fn tangent(corner: &(P2, P2, P2), w: P2) -> bool {
    let (prev, v, next) = *corner;
    let (a, b) = (side(v, w, prev), side(v, w, next));
    !(a > ON_MM && b < -ON_MM || a < -ON_MM && b > ON_MM)
}

#[derive(PartialEq)]
struct Open {
    estimate: f64,
    node: usize,
}

impl Eq for Open {}

impl Ord for Open {
    fn cmp(&self, other: &Self) -> Ordering {
        other.estimate.total_cmp(&self.estimate)
    }
}

impl PartialOrd for Open {
    fn partial_cmp(&self, other: &Self) -> Option<Ordering> {
        Some(self.cmp(other))
    }
}

/// Shortest path from `start` to `target` inside `outer` and outside every
/// one of `holes` (both points in the free space or on its boundary).
pub fn shortest_path_with_holes(
    outer: &[P2],
    holes: &[Vec<P2>],
    start: P2,
    target: P2,
) -> Result<Vec<P2>, FreeSpaceError> {
    let rings = Rings::new(outer, holes);
    for (p, what) in [(start, "start"), (target, "target")] {
        if !rings.free(p) {
            return Err(FreeSpaceError::NoPath {
                detail: format!("the {what} is outside the buffered region"),
            });
        }
    }
    // Nodes: 0 start, 1 target, then the corners (start and target may be
    // corners too; they are then ends, not bends).
    let corners: Vec<(P2, P2, P2)> = rings
        .corners()
        .into_iter()
        .filter(|c| c.1 != start && c.1 != target)
        .collect();
    let point = |k: usize| match k {
        0 => start,
        1 => target,
        _ => corners[k - 2].1,
    };
    let n = corners.len() + 2;
    let mut dist = vec![f64::INFINITY; n];
    let mut parent = vec![usize::MAX; n];
    let mut done = vec![false; n];
    dist[0] = 0.0;
    let mut open = BinaryHeap::from([Open {
        estimate: dist2(start, target),
        node: 0,
    }]);
    while let Some(Open { node: u, .. }) = open.pop() {
        if done[u] {
            continue;
        }
        done[u] = true;
        if u == 1 {
            break;
        }
        let pu = point(u);
        for v in 1..n {
            let pv = point(v);
            let through = dist[u] + dist2(pu, pv);
            if done[v] || through >= dist[v] {
                continue;
            }
            let bends = |k: usize, w: P2| k < 2 || tangent(&corners[k - 2], w);
            if !(bends(u, pv) && bends(v, pu) && rings.visible(pu, pv)) {
                continue;
            }
            dist[v] = through;
            parent[v] = u;
            open.push(Open {
                estimate: through + dist2(pv, target),
                node: v,
            });
        }
    }
    if !done[1] {
        return Err(FreeSpaceError::NoPath {
            detail: "the target is not reachable inside the buffered region".into(),
        });
    }
    let mut path = vec![target];
    let mut k = 1;
    while k != 0 {
        k = parent[k];
        path.push(point(k));
    }
    path.reverse();
    Ok(path)
}
