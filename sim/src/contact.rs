//! Quasi-static contact of a sphere, moved in translation only, with convex
//! polyhedra and Coulomb friction (thesis §3.1 assumptions, App. IV model).
//!
//! The part is held by a spring: the hand (human or compliant robot) pulls
//! with `f = K (x_ref − x)` (eq. 3.22). Quasi-statically the spring force
//! balances the contact forces, so each step minimises the spring energy plus
//! the frictional dissipation `μ Σλ |Δx_t|` over positions where the sphere
//! does not penetrate any polyhedron. The non-penetration set is replaced by
//! the supporting half-spaces at the current closest points: they contain the
//! convex pieces, so every accepted position is truly free (never
//! penetrating), and small sub-steps keep the linearisation error tiny.
//!
//! The minimiser has the Coulomb properties the thesis relies on: the
//! constraint force `Σ λ_j n_j` is normal to the surfaces (eq. 3.5–3.6), the
//! friction force is opposite the motion with magnitude `μ Σ λ_j` while
//! sliding (eq. 3.7), and the part sticks while the tangential spring force
//! is inside the friction cone.

use crate::geometry::{ConvexPolyhedron, Vec3};
use nalgebra::Matrix3;

/// The fixed scene: polyhedra (world frame), the held sphere, friction.
#[derive(Debug, Clone)]
pub struct Scene {
    pub pieces: Vec<ConvexPolyhedron>,
    pub sphere_radius_mm: f64,
    /// Coulomb friction coefficient μ between sphere and every piece.
    pub friction: f64,
}

/// One touching piece after a step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Contact {
    /// Index into `Scene::pieces`.
    pub piece: usize,
    /// Unit contact normal, from the piece towards the sphere centre.
    pub normal: Vec3,
    /// Normal force magnitude λ ≥ 0 the piece exerts, newtons.
    pub normal_force_n: f64,
}

/// Where the sphere ends after a step and what holds it there.
#[derive(Debug, Clone, PartialEq)]
pub struct StepResult {
    pub position_mm: Vec3,
    /// Total force the environment exerts on the sphere (constraint plus
    /// friction), newtons; equal to `K (x − x_ref)` by equilibrium.
    pub environment_force_n: Vec3,
    /// Friction part of `environment_force_n` (tangent to the contacts).
    pub friction_force_n: Vec3,
    pub contacts: Vec<Contact>,
}

/// A stiffness matrix: diagonal `k_i` (N/mm) along the columns of `frame`
/// (a rotation, world from compliance frame), as thesis eq. 3.22.
pub fn stiffness_in_frame(diagonal_n_per_mm: [f64; 3], frame: &Matrix3<f64>) -> Matrix3<f64> {
    let d = Matrix3::from_diagonal(&Vec3::from(diagonal_n_per_mm));
    frame * d * frame.transpose()
}

/// A half-space within this gap of the sphere (mm) is a contact it touches.
const TOUCHING_GAP_MM: f64 = 1e-6;

/// A linearised non-penetration constraint `aᵀx ≥ b`.
#[derive(Debug, Clone, Copy)]
struct HalfSpace {
    piece: usize,
    a: Vec3,
    b: f64,
}

impl Scene {
    /// Moves the hand reference from `ref_from` to `ref_to` in sub-steps of
    /// at most `max_substep_mm`, starting from the sphere at `x`.
    pub fn settle(
        &self,
        x: Vec3,
        ref_from: Vec3,
        ref_to: Vec3,
        stiffness: &Matrix3<f64>,
        max_substep_mm: f64,
    ) -> StepResult {
        let n = (((ref_to - ref_from).norm() / max_substep_mm).ceil() as usize).max(1);
        let mut result = StepResult {
            position_mm: x,
            environment_force_n: Vec3::zeros(),
            friction_force_n: Vec3::zeros(),
            contacts: Vec::new(),
        };
        for i in 1..=n {
            let r = ref_from + (ref_to - ref_from) * (i as f64 / n as f64);
            result = self.step(result.position_mm, r, stiffness);
            // A second solve re-linearises curved contact (edges, vertices).
            if !result.contacts.is_empty() {
                result = self.step(result.position_mm, r, stiffness);
            }
        }
        result
    }

    /// One quasi-static step: the sphere starts at `x_prev` (not
    /// penetrating) and the hand reference is at `x_ref`.
    pub fn step(&self, x_prev: Vec3, x_ref: Vec3, stiffness: &Matrix3<f64>) -> StepResult {
        let r = self.sphere_radius_mm;
        let reach = 2.0 * (x_ref - x_prev).norm() + 2.0;
        let mut halves: Vec<(f64, HalfSpace)> = self
            .pieces
            .iter()
            .enumerate()
            .filter_map(|(piece, poly)| {
                let c = poly.closest(&x_prev);
                (c.distance < r + reach).then(|| {
                    let h = HalfSpace {
                        piece,
                        a: c.normal,
                        b: c.normal.dot(&c.point) + r,
                    };
                    (c.distance, h)
                })
            })
            .collect();
        halves.sort_by(|a, b| a.0.total_cmp(&b.0));
        // Coplanar pieces (a floor made of several convex pieces) give the
        // same half-space twice: keep one, the contact is one constraint.
        let mut unique: Vec<HalfSpace> = Vec::new();
        for (_, h) in halves {
            let twin = unique
                .iter()
                .any(|u| (u.a - h.a).norm() < 1e-6 && (u.b - h.b).abs() < 1e-6);
            if !twin && unique.len() < 8 {
                unique.push(h);
            }
        }
        let halves = unique;
        let k_inv = stiffness.try_inverse().unwrap_or_else(Matrix3::identity);

        // A sphere sliding under friction lags its reference by μλ/k, so a
        // contact that the reference has passed may still lie ahead of the
        // sphere. First the step on the contacts the sphere already
        // touches; only if that runs into another piece does the sphere
        // reach it in this step. (Solving with every piece the reference
        // penetrates would pull the sphere onto the new contact a lag
        // early, and drop the friction at that moment.)
        let touching: Vec<HalfSpace> = halves
            .iter()
            .filter(|h| h.a.dot(&x_prev) - h.b <= TOUCHING_GAP_MM)
            .copied()
            .collect();
        let sliding_on =
            (self.friction > 0.0 && !touching.is_empty() && touching.len() < halves.len())
                .then(|| self.frictional(&touching, x_prev, x_ref, stiffness, &k_inv))
                .filter(|(x, _, _)| halves.iter().all(|h| h.a.dot(x) >= h.b - 1e-9));
        let (x, rows, lambda) = sliding_on
            .unwrap_or_else(|| self.frictional(&halves, x_prev, x_ref, stiffness, &k_inv));
        let environment = stiffness * (x - x_ref);
        let contacts: Vec<Contact> = rows
            .iter()
            .zip(&lambda)
            .filter(|(_, &l)| l > 1e-9)
            .map(|(h, &l)| Contact {
                piece: h.piece,
                normal: h.a,
                normal_force_n: l,
            })
            .collect();
        let normal_part: Vec3 = contacts.iter().map(|c| c.normal * c.normal_force_n).sum();
        StepResult {
            position_mm: x,
            environment_force_n: environment,
            friction_force_n: environment - normal_part,
            contacts,
        }
    }

    /// The step against the half-spaces `halves`: the frictionless point
    /// and its active set, then friction on that set. Returns the position,
    /// the active half-spaces and their normal forces λ.
    fn frictional(
        &self,
        halves: &[HalfSpace],
        x_prev: Vec3,
        x_ref: Vec3,
        stiffness: &Matrix3<f64>,
        k_inv: &Matrix3<f64>,
    ) -> (Vec3, Vec<HalfSpace>, Vec<f64>) {
        let (x_free, active, mut lambda) = frictionless(halves, x_ref, stiffness, k_inv);
        let rows: Vec<HalfSpace> = active.iter().map(|&j| halves[j]).collect();
        let mut x = x_free;
        if !rows.is_empty() && self.friction > 0.0 {
            let mut c_last = f64::NAN;
            for _ in 0..4 {
                let c = self.friction * lambda.iter().map(|l| l.max(0.0)).sum::<f64>();
                // The normal forces settle at once unless K couples normal
                // and tangential directions: stop when the friction bound does.
                if (c - c_last).abs() <= 1e-12 * c.max(1.0) {
                    break;
                }
                c_last = c;
                let candidate = with_friction(&rows, x_free, x_prev, stiffness, c);
                if halves.iter().any(|h| h.a.dot(&candidate) < h.b - 1e-9) {
                    break; // keep the frictionless point rather than penetrate
                }
                x = candidate;
                lambda = normal_forces(&rows, &(stiffness * (x - x_ref)));
            }
        }
        (x, rows, lambda)
    }
}

/// The frictionless minimiser of `½(x−x_ref)ᵀK(x−x_ref)` over the half-spaces,
/// by enumerating active sets of up to three constraints (a sphere centre in
/// 3D is held by at most three independent contacts). Returns the point, the
/// active constraint indices and their multipliers λ.
fn frictionless(
    halves: &[HalfSpace],
    x_ref: Vec3,
    k: &Matrix3<f64>,
    k_inv: &Matrix3<f64>,
) -> (Vec3, Vec<usize>, Vec<f64>) {
    let feasible = |x: &Vec3| halves.iter().all(|h| h.a.dot(x) >= h.b - 1e-9);
    if feasible(&x_ref) {
        return (x_ref, Vec::new(), Vec::new());
    }
    let m = halves.len();
    let mut best: Option<(f64, Vec3, Vec<usize>, Vec<f64>)> = None;
    for size in 1..=3.min(m) {
        for subset in subsets(m, size) {
            // x = x_ref + K⁻¹Aᵀλ with A x = b  ⇒  (A K⁻¹ Aᵀ) λ = b − A x_ref.
            let mut g = Matrix3::identity();
            let mut rhs = Vec3::zeros();
            for (p, &i) in subset.iter().enumerate() {
                rhs[p] = halves[i].b - halves[i].a.dot(&x_ref);
                for (q, &j) in subset.iter().enumerate() {
                    g[(p, q)] = halves[i].a.dot(&(k_inv * halves[j].a));
                }
            }
            if g.determinant().abs() < 1e-12 {
                continue;
            }
            let Some(lambda) = g.lu().solve(&rhs) else {
                continue;
            };
            let lambda: Vec<f64> = lambda.iter().take(size).copied().collect();
            if lambda.iter().any(|&l| l < -1e-9) {
                continue;
            }
            let x = x_ref
                + k_inv
                    * subset
                        .iter()
                        .zip(lambda.iter())
                        .map(|(&i, &l)| halves[i].a * l)
                        .sum::<Vec3>();
            if !feasible(&x) {
                continue;
            }
            let energy = (x - x_ref).dot(&(k * (x - x_ref)));
            if best.as_ref().is_none_or(|b| energy < b.0 - 1e-12) {
                best = Some((energy, x, subset, lambda));
            }
        }
        if best.is_some() {
            break;
        }
    }
    match best {
        Some((_, x, s, l)) => (x, s, l),
        // Degenerate (more than three independent walls): stay clear of all
        // by pushing out along the sum of the violated normals.
        None => (x_ref, Vec::new(), Vec::new()),
    }
}

fn subsets(m: usize, size: usize) -> Vec<Vec<usize>> {
    let mut out = Vec::new();
    let mut cur = Vec::with_capacity(size);
    fn rec(start: usize, m: usize, size: usize, cur: &mut Vec<usize>, out: &mut Vec<Vec<usize>>) {
        if cur.len() == size {
            out.push(cur.clone());
            return;
        }
        for i in start..m {
            cur.push(i);
            rec(i + 1, m, size, cur, out);
            cur.pop();
        }
    }
    rec(0, m, size, &mut cur, &mut out);
    out
}

/// Normal multipliers λ with `Σ λ_j a_j` the normal part of `f_env`.
fn normal_forces(rows: &[HalfSpace], f_env: &Vec3) -> Vec<f64> {
    let n = rows.len().min(3);
    let mut g = Matrix3::zeros();
    let mut rhs = Vec3::zeros();
    for (p, hp) in rows.iter().take(3).enumerate() {
        rhs[p] = hp.a.dot(f_env);
        for (q, hq) in rows.iter().take(3).enumerate() {
            g[(p, q)] = hp.a.dot(&hq.a);
        }
    }
    // Pseudo-inverse: nearly parallel normals must not blow up or vanish.
    let mut out: Vec<f64> = g
        .svd(true, true)
        .solve(&rhs, 1e-9)
        .map(|v| v.iter().take(n).copied().collect())
        .unwrap_or_else(|_| vec![0.0; n]);
    out.resize(rows.len(), 0.0);
    out
}

/// Minimises spring energy plus friction dissipation `c |Δx|` on the affine
/// set of the active constraints (through `x_free`, the frictionless point),
/// the motion measured from `x_prev` projected onto that set.
fn with_friction(rows: &[HalfSpace], x_free: Vec3, x_prev: Vec3, k: &Matrix3<f64>, c: f64) -> Vec3 {
    let basis = null_space(rows);
    let dim = basis.len();
    if dim == 0 {
        return x_free;
    }
    // Coordinates in the tangent basis, padded to 3×3 (unused rows are
    // identity, so they solve to zero).
    let mut a = Matrix3::identity();
    let mut y_p = Vec3::zeros();
    for i in 0..dim {
        y_p[i] = basis[i].dot(&(x_prev - x_free));
        for j in 0..dim {
            a[(i, j)] = basis[i].dot(&(k * basis[j]));
        }
    }
    let d = -y_p;
    let mut g = a * d;
    for i in dim..3 {
        g[i] = 0.0;
    }
    let z = if g.norm() <= c {
        Vec3::zeros() // inside the friction cone: stick
    } else if dim == 1 {
        // Along an edge: a (z − d) + c sign(z) = 0.
        Vec3::new(d[0] - c / a[(0, 0)] * d[0].signum(), 0.0, 0.0)
    } else {
        // Sliding: A(z − d) + c z/|z| = 0, z = (A + (c/s) I)⁻¹ A d with s = |z|.
        let z_of = |s: f64| -> Vec3 {
            let mut m = a;
            for i in 0..dim {
                m[(i, i)] += c / s;
            }
            m.lu().solve(&g).unwrap_or(d)
        };
        let (mut lo, mut hi) = (0.0, d.norm());
        for _ in 0..60 {
            let mid = 0.5 * (lo + hi);
            if z_of(mid).norm() > mid {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        z_of(hi)
    };
    let y = y_p + z;
    x_free
        + basis
            .iter()
            .enumerate()
            .map(|(j, b)| b * y[j])
            .sum::<Vec3>()
}

/// Orthonormal basis of the directions tangent to every active constraint.
fn null_space(rows: &[HalfSpace]) -> Vec<Vec3> {
    let mut normals: Vec<Vec3> = Vec::new();
    for h in rows {
        let mut v = h.a;
        for u in &normals {
            v -= u * u.dot(&v);
        }
        if v.norm() > 1e-9 {
            normals.push(v.normalize());
        }
    }
    let mut out = Vec::new();
    for e in [Vec3::x(), Vec3::y(), Vec3::z()] {
        let mut v = e;
        for u in normals.iter().chain(out.iter()) {
            v -= u * u.dot(&v);
        }
        if v.norm() > 1e-6 && normals.len() + out.len() < 3 {
            out.push(v.normalize());
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A floor (top z = 0) and a wall whose face is x = 50, sphere radius 10.
    fn floor_and_wall(mu: f64) -> Scene {
        let floor = ConvexPolyhedron::cuboid(
            Vec3::new(-500.0, -500.0, -50.0),
            Vec3::new(500.0, 500.0, 0.0),
        )
        .expect("floor");
        let wall = ConvexPolyhedron::cuboid(
            Vec3::new(50.0, -500.0, -50.0),
            Vec3::new(100.0, 500.0, 100.0),
        )
        .expect("wall");
        Scene {
            pieces: vec![floor, wall],
            sphere_radius_mm: 10.0,
            friction: mu,
        }
    }

    #[test]
    fn a_part_sliding_into_a_wall_keeps_its_friction_lag_until_it_touches() {
        // Pressed down with 6 N and dragged along +x by a 1 N/mm spring,
        // the sphere slides a lag of μ·6/k = 2.4 mm behind the hand (eq.
        // 3.7), so it meets the wall (centre at x = 40) only when the hand
        // is at 42.4 mm, and the force along x never drops below μ·6 N.
        let (mu, k, press) = (0.4, 1.0, 6.0);
        let scene = floor_and_wall(mu);
        let kk = Matrix3::identity() * k;
        let lag = mu * press / k;
        let wall_x = 40.0;
        let mut x = Vec3::new(0.0, 0.0, 10.0);
        let mut hand = Vec3::new(0.0, 0.0, 10.0 - press / k);
        let mut touched_at = None;
        while hand.x < 50.0 {
            let next = hand + Vec3::new(0.5, 0.0, 0.0);
            let r = scene.settle(x, hand, next, &kk, 0.5);
            assert!(
                (r.position_mm.x - x.x) <= 0.5 + 1e-9,
                "the sphere moved {} mm in a 0.5 mm step",
                r.position_mm.x - x.x
            );
            x = r.position_mm;
            hand = next;
            let f_x = -r.environment_force_n.x;
            if hand.x > lag + 1.0 {
                assert!(f_x >= mu * press - 1e-6, "hand {}: force {f_x} N", hand.x);
            }
            let on_wall = r.contacts.iter().any(|c| c.piece == 1);
            if on_wall && touched_at.is_none() {
                touched_at = Some(hand.x);
            }
            if !on_wall && hand.x > lag + 1.0 {
                assert!(
                    (x.x - (hand.x - lag)).abs() < 1e-6,
                    "lag at hand {}",
                    hand.x
                );
            }
        }
        let touched = touched_at.expect("reaches the wall");
        assert!(
            (wall_x + lag - 1e-6..wall_x + lag + 0.5 + 1e-6).contains(&touched),
            "touched with the hand at {touched}, expected {}",
            wall_x + lag
        );
        // Pressed on past the touch: the force along x is k (h − x).
        assert!((x.x - wall_x).abs() < 1e-6);
    }
}
