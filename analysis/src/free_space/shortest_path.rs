//! The exact shortest path between two points of a simple polygon (thesis
//! §2.2.4): triangulate, take the chain of triangles from start to target
//! (unique: the dual graph of a simple polygon's triangulation is a tree),
//! and pull the string through the chain of shared edges with the funnel
//! algorithm. The thesis converges on each segment's direction by
//! bisection; the funnel gives the same locally-shortest path exactly, in
//! time linear in the chain.

use std::collections::{HashMap, VecDeque};

use i_triangle::float::triangulatable::Triangulatable;

use super::error::FreeSpaceError;
use super::geometry::{cross2, sub2, P2};

fn orient(a: P2, b: P2, c: P2) -> f64 {
    cross2(sub2(b, a), sub2(c, a))
}

/// Whether `p` lies in triangle `t` (with a tolerance scaled to its size).
fn triangle_contains(t: [P2; 3], p: P2) -> bool {
    let scale = (orient(t[0], t[1], t[2])).abs().max(1e-300);
    let tol = -1e-9 * scale;
    orient(t[0], t[1], p) >= tol && orient(t[1], t[2], p) >= tol && orient(t[2], t[0], p) >= tol
}

/// Distance from `p` to triangle `t` (0 inside).
fn triangle_distance(t: [P2; 3], p: P2) -> f64 {
    if triangle_contains(t, p) {
        return 0.0;
    }
    (0..3)
        .map(|e| super::geometry::point_segment_distance(p, t[e], t[(e + 1) % 3]))
        .fold(f64::INFINITY, f64::min)
}

/// The triangle holding `p`, or the nearest within the triangulation's
/// snapping (the point may be a polygon vertex moved by a fraction of a µm).
fn locate(tris: &[[usize; 3]], corners: &dyn Fn(&[usize; 3]) -> [P2; 3], p: P2) -> Option<usize> {
    tris.iter()
        .position(|t| triangle_contains(corners(t), p))
        .or_else(|| {
            tris.iter()
                .enumerate()
                .map(|(k, t)| (k, triangle_distance(corners(t), p)))
                .filter(|&(_, d)| d <= 1e-3)
                .min_by(|a, b| a.1.total_cmp(&b.1))
                .map(|(k, _)| k)
        })
}

/// Shortest path from `start` to `target` inside the closed simple
/// `polygon` (both points inside it or on its boundary).
pub fn shortest_path_in_polygon(
    polygon: &[P2],
    start: P2,
    target: P2,
) -> Result<Vec<P2>, FreeSpaceError> {
    let no_path = |detail: &str| FreeSpaceError::NoPath {
        detail: detail.to_string(),
    };
    let tri = [polygon.to_vec()]
        .triangulate_as::<i32>()
        .to_triangulation::<u32>();
    let pts = &tri.points;
    let mut tris: Vec<[usize; 3]> = tri
        .indices
        .chunks_exact(3)
        .map(|c| [c[0] as usize, c[1] as usize, c[2] as usize])
        .collect();
    // Counter-clockwise triangles, so that portal sides come out right.
    for t in &mut tris {
        if orient(pts[t[0]], pts[t[1]], pts[t[2]]) < 0.0 {
            t.swap(1, 2);
        }
    }
    let corners = |t: &[usize; 3]| [pts[t[0]], pts[t[1]], pts[t[2]]];
    let mut edge_owner: HashMap<(usize, usize), usize> = HashMap::new();
    let mut neighbours: Vec<Vec<usize>> = vec![Vec::new(); tris.len()];
    for (k, t) in tris.iter().enumerate() {
        for e in 0..3 {
            let (u, v) = (t[e], t[(e + 1) % 3]);
            let key = (u.min(v), u.max(v));
            if let Some(&other) = edge_owner.get(&key) {
                neighbours[k].push(other);
                neighbours[other].push(k);
            } else {
                edge_owner.insert(key, k);
            }
        }
    }
    let first = locate(&tris, &corners, start)
        .ok_or_else(|| no_path("the start is outside the buffered region"))?;
    let target_tri = locate(&tris, &corners, target)
        .ok_or_else(|| no_path("the target is outside the buffered region"))?;
    let is_target = |k: usize| k == target_tri || triangle_contains(corners(&tris[k]), target);
    // Breadth-first search of the dual tree.
    let mut parent = vec![usize::MAX; tris.len()];
    parent[first] = first;
    let mut queue = VecDeque::from([first]);
    let mut last = None;
    while let Some(k) = queue.pop_front() {
        if is_target(k) {
            last = Some(k);
            break;
        }
        for &m in &neighbours[k] {
            if parent[m] == usize::MAX {
                parent[m] = k;
                queue.push_back(m);
            }
        }
    }
    let last =
        last.ok_or_else(|| no_path("the target is not reachable inside the buffered region"))?;
    let mut chain = vec![last];
    while let Some(&k) = chain.last() {
        if parent[k] == k {
            break;
        }
        chain.push(parent[k]);
    }
    chain.reverse();
    // Start from the last triangle that holds the start, end at the first
    // that holds the target: no portal then contains either point.
    let from = chain
        .iter()
        .rposition(|&k| triangle_contains(corners(&tris[k]), start))
        .unwrap_or(0);
    let to = from
        + chain[from..]
            .iter()
            .position(|&k| is_target(k))
            .unwrap_or(chain.len() - 1 - from);
    let chain = &chain[from..=to];
    let mut portals: Vec<(P2, P2)> = vec![(start, start)];
    for w in chain.windows(2) {
        let (t, next) = (&tris[w[0]], &tris[w[1]]);
        let shared = (0..3)
            .map(|e| (t[e], t[(e + 1) % 3]))
            .find(|&(u, v)| next.contains(&u) && next.contains(&v))
            .ok_or_else(|| no_path("triangulation chain is broken"))?;
        // Edge u→v runs counter-clockwise round the current triangle, whose
        // inside is to its left: walking out across it, v is on the left.
        portals.push((pts[shared.1], pts[shared.0]));
    }
    portals.push((target, target));
    Ok(funnel(&portals))
}

/// The funnel ("simple stupid funnel") over portals `(left, right)`.
fn funnel(portals: &[(P2, P2)]) -> Vec<P2> {
    let mut path = vec![portals[0].0];
    let (mut apex, mut left, mut right) = (portals[0].0, portals[0].0, portals[0].1);
    let (mut left_i, mut right_i) = (0usize, 0usize);
    let mut i = 1;
    while i < portals.len() {
        let (l, r) = portals[i];
        // Tighten the right side.
        if orient(apex, right, r) >= 0.0 {
            if apex == right || orient(apex, left, r) < 0.0 {
                right = r;
                right_i = i;
            } else {
                // The right side crossed the left: the left corner is on the path.
                path.push(left);
                apex = left;
                right = apex;
                right_i = left_i;
                i = left_i + 1;
                continue;
            }
        }
        // Tighten the left side.
        if orient(apex, left, l) <= 0.0 {
            if apex == left || orient(apex, right, l) > 0.0 {
                left = l;
                left_i = i;
            } else {
                path.push(right);
                apex = right;
                left = apex;
                left_i = right_i;
                i = right_i + 1;
                continue;
            }
        }
        i += 1;
    }
    let end = portals[portals.len() - 1].0;
    if path.last() != Some(&end) {
        path.push(end);
    }
    path
}
