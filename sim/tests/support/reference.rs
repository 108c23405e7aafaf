//! The contact step as first written (before the warm-started solver):
//! every active set of up to three half-spaces enumerated at every step,
//! friction by a 60-step bisection with an LU solve each, normal forces
//! by SVD. Kept verbatim as the straightforward reference the optimised
//! `Scene::step` is compared against.

#![allow(dead_code)]

use nalgebra::Matrix3;
use phd_sim::{Contact, Scene, StepResult, Vec3};

/// The reference step on a scene.
pub struct Reference<'a>(pub &'a Scene);

/// What the reference step returns: the result with its contacts in a Vec.
#[derive(Debug, Clone, PartialEq)]
pub struct RefResult {
    pub position_mm: Vec3,
    pub environment_force_n: Vec3,
    pub friction_force_n: Vec3,
    pub contacts: Vec<Contact>,
}

impl RefResult {
    pub fn of(r: &StepResult) -> RefResult {
        RefResult {
            position_mm: r.position_mm,
            environment_force_n: r.environment_force_n,
            friction_force_n: r.friction_force_n,
            contacts: r.contacts.to_vec(),
        }
    }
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

impl Reference<'_> {
    /// Moves the hand reference from `ref_from` to `ref_to` in sub-steps of
    /// at most `max_substep_mm`, starting from the sphere at `x`.
    pub fn settle(
        &self,
        x: Vec3,
        ref_from: Vec3,
        ref_to: Vec3,
        stiffness: &Matrix3<f64>,
        max_substep_mm: f64,
    ) -> RefResult {
        let n = (((ref_to - ref_from).norm() / max_substep_mm).ceil() as usize).max(1);
        let mut result = RefResult {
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
    pub fn step(&self, x_prev: Vec3, x_ref: Vec3, stiffness: &Matrix3<f64>) -> RefResult {
        let r = self.0.sphere_radius_mm;
        let reach = 2.0 * (x_ref - x_prev).norm() + 2.0;
        let mut halves: Vec<(f64, HalfSpace)> = self
            .0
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
            (self.0.friction > 0.0 && !touching.is_empty() && touching.len() < halves.len())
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
        RefResult {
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
        if !rows.is_empty() && self.0.friction > 0.0 {
            let mut c_last = f64::NAN;
            for _ in 0..4 {
                let c = self.0.friction * lambda.iter().map(|l| l.max(0.0)).sum::<f64>();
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
