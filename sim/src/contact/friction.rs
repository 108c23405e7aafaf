//! Friction on an active set: minimises spring energy plus the dissipation
//! `c |Δx|` (c = μ Σλ, eq. 3.7) on the affine set of the active constraints
//! through the frictionless point, the motion measured from the previous
//! position projected onto that set.
//!
//! [`Factors`] hold what depends only on the active normals and K: the
//! tangent basis, the tangent stiffness `A = BᵀKB` and its eigen-
//! decomposition, and the pseudo-inverse of the normals' Gram matrix; a
//! step in the same contact state reuses them. Sliding on a face solves
//! `A(z − d) + c z/|z| = 0`: in A's eigenbasis `z_i = g_i s/(a_i s + c)` with
//! `s = |z|` the root of `Σ g_i²/(a_i s + c)² = 1`, found by Newton's method
//! on `(Σ g_i²/(a_i s + c)²)^(−1/2) − 1`, which is increasing and concave
//! (a power mean of order −2 of the `a_i s + c`), so it converges from
//! `s = 0` monotonically.

use super::solver::same_bits;
use super::HalfSpace;
use crate::geometry::Vec3;
use nalgebra::{Matrix2, Matrix3, Vector2};

/// Newton iterations allowed (a handful are used).
const MAX_NEWTON: usize = 60;

/// The friction problem of one active set under one K.
#[derive(Debug, Clone)]
pub(super) struct Factors {
    normals: [Vec3; 3],
    rows: usize,
    stiffness: Matrix3<f64>,
    /// Orthonormal tangent directions (the first `dim`).
    basis: [Vec3; 3],
    dim: usize,
    /// `BᵀKB` in the first `dim` rows and columns, identity elsewhere.
    tangent_k: Matrix3<f64>,
    /// Eigenvalues and eigenvectors (columns) of the 2×2 tangent
    /// stiffness, when both are positive.
    eigen: Option<(Vector2<f64>, Matrix2<f64>)>,
    /// Pseudo-inverse of the normals' Gram matrix.
    gram_pinv: Matrix3<f64>,
}

impl Factors {
    pub fn new(rows: &[HalfSpace], stiffness: &Matrix3<f64>) -> Factors {
        let mut normals = [Vec3::zeros(); 3];
        for (n, h) in normals.iter_mut().zip(rows) {
            *n = h.a;
        }
        let (basis, dim) = null_space(rows);
        let mut tangent_k = Matrix3::identity();
        for i in 0..dim {
            for j in 0..dim {
                tangent_k[(i, j)] = basis[i].dot(&(stiffness * basis[j]));
            }
        }
        let eigen = (dim == 2).then(|| eigen_2x2(&tangent_k)).flatten();
        Factors {
            normals,
            rows: rows.len().min(3),
            stiffness: *stiffness,
            basis,
            dim,
            tangent_k,
            eigen,
            gram_pinv: gram_pseudo_inverse(&normals),
        }
    }

    /// Whether these are the factors of `rows` under `stiffness`.
    pub fn fits(&self, rows: &[HalfSpace], stiffness: &Matrix3<f64>) -> bool {
        rows.len() == self.rows
            && rows
                .iter()
                .zip(&self.normals)
                .all(|(h, n)| same_bits(h.a.as_slice(), n.as_slice()))
            && same_bits(stiffness.as_slice(), self.stiffness.as_slice())
    }

    /// The position with friction bound `c`, N.
    pub fn with_friction(&self, x_free: Vec3, x_prev: Vec3, c: f64) -> Vec3 {
        let dim = self.dim;
        if dim == 0 {
            return x_free;
        }
        let mut y_p = Vec3::zeros();
        for i in 0..dim {
            y_p[i] = self.basis[i].dot(&(x_prev - x_free));
        }
        let a = &self.tangent_k;
        let d = -y_p;
        let mut g = a * d;
        for gi in g.iter_mut().skip(dim) {
            *gi = 0.0;
        }
        let z = if g.norm() <= c {
            Vec3::zeros() // inside the friction cone: stick
        } else if dim == 1 {
            // Along an edge: a (z − d) + c sign(z) = 0.
            Vec3::new(d[0] - c / a[(0, 0)] * d[0].signum(), 0.0, 0.0)
        } else if let Some((values, vectors)) = &self.eigen {
            slide_on_face(values, vectors, &g, c)
        } else {
            slide_by_bisection(a, dim, &g, &d, c)
        };
        let y = y_p + z;
        let mut x = Vec3::zeros();
        for j in 0..dim {
            x += self.basis[j] * y[j];
        }
        x_free + x
    }

    /// Normal multipliers λ with `Σ λ_j a_j` the normal part of `f_env`.
    pub fn normal_forces(&self, f_env: &Vec3) -> [f64; 3] {
        let mut rhs = Vec3::zeros();
        for p in 0..self.rows {
            rhs[p] = self.normals[p].dot(f_env);
        }
        let l = self.gram_pinv * rhs;
        let mut out = [0.0; 3];
        out[..self.rows].copy_from_slice(&l.as_slice()[..self.rows]);
        out
    }
}

/// Sliding on a face: `z = Q diag(s/(a_i s + c)) Qᵀ g` at the root `s`.
fn slide_on_face(values: &Vector2<f64>, vectors: &Matrix2<f64>, g: &Vec3, c: f64) -> Vec3 {
    let gq = vectors.transpose() * Vector2::new(g[0], g[1]);
    let w = gq.component_mul(&gq);
    let mut s: f64 = 0.0;
    for _ in 0..MAX_NEWTON {
        let u = values * s + Vector2::repeat(c);
        let psi = w[0] / (u[0] * u[0]) + w[1] / (u[1] * u[1]);
        let dpsi = -2.0 * (w[0] * values[0] / u[0].powi(3) + w[1] * values[1] / u[1].powi(3));
        // ψ^(-1/2) and ψ^(-3/2) by one square root (powf was 7 % of a step).
        let r = psi.sqrt().recip();
        let f = r - 1.0;
        let df = -0.5 * r * r * r * dpsi;
        let next = s - f / df;
        if next <= s || next.is_nan() {
            break; // converged from below (concave, increasing)
        }
        let done = next - s <= 1e-15 * next;
        s = next;
        if done {
            break;
        }
    }
    let u = values * s + Vector2::repeat(c);
    let zq = Vector2::new(gq[0] * s / u[0], gq[1] * s / u[1]);
    let z = vectors * zq;
    Vec3::new(z[0], z[1], 0.0)
}

/// Sliding when the tangent stiffness is not positive definite: bisection
/// on `s = |z|` with `z = (A + (c/s) I)⁻¹ A d`.
fn slide_by_bisection(a: &Matrix3<f64>, dim: usize, g: &Vec3, d: &Vec3, c: f64) -> Vec3 {
    let z_of = |s: f64| -> Vec3 {
        let mut m = *a;
        for i in 0..dim {
            m[(i, i)] += c / s;
        }
        m.lu().solve(g).unwrap_or(*d)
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
}

/// Eigenvalues and eigenvectors of the symmetric part of the leading 2×2
/// block, if both eigenvalues are positive.
fn eigen_2x2(a: &Matrix3<f64>) -> Option<(Vector2<f64>, Matrix2<f64>)> {
    let (p, q, r) = (a[(0, 0)], a[(1, 1)], 0.5 * (a[(0, 1)] + a[(1, 0)]));
    let theta = 0.5 * (2.0 * r).atan2(p - q);
    let (sin, cos) = theta.sin_cos();
    let l0 = p * cos * cos + 2.0 * r * sin * cos + q * sin * sin;
    let l1 = p * sin * sin - 2.0 * r * sin * cos + q * cos * cos;
    (l0 > 0.0 && l1 > 0.0).then(|| (Vector2::new(l0, l1), Matrix2::new(cos, -sin, sin, cos)))
}

/// Pseudo-inverse of `G = N Nᵀ` (rows of N the normals, unused rows zero):
/// nearly parallel normals must not blow up or vanish.
fn gram_pseudo_inverse(normals: &[Vec3; 3]) -> Matrix3<f64> {
    let mut g = Matrix3::zeros();
    for p in 0..3 {
        for q in 0..3 {
            g[(p, q)] = normals[p].dot(&normals[q]);
        }
    }
    g.svd(true, true)
        .pseudo_inverse(1e-9)
        .unwrap_or_else(|_| Matrix3::zeros())
}

/// Orthonormal basis of the directions tangent to every active constraint.
fn null_space(rows: &[HalfSpace]) -> ([Vec3; 3], usize) {
    let mut normals = [Vec3::zeros(); 3];
    let mut n = 0;
    for h in rows {
        let mut v = h.a;
        for u in &normals[..n] {
            v -= u * u.dot(&v);
        }
        if v.norm() > 1e-9 && n < 3 {
            normals[n] = v.normalize();
            n += 1;
        }
    }
    let mut out = [Vec3::zeros(); 3];
    let mut dim = 0;
    for e in [Vec3::x(), Vec3::y(), Vec3::z()] {
        let mut v = e;
        for u in normals[..n].iter().chain(out[..dim].iter()) {
            v -= u * u.dot(&v);
        }
        if v.norm() > 1e-6 && n + dim < 3 {
            out[dim] = v.normalize();
            dim += 1;
        }
    }
    (out, dim)
}
