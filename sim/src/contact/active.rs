//! The frictionless step: the minimiser of `½(x−x_ref)ᵀK(x−x_ref)` over the
//! half-spaces, found among the active sets of up to three constraints (a
//! sphere centre in 3D is held by at most three independent contacts).
//!
//! Every set is tried, smallest first, unless the previous step's set is
//! still the only one that can hold: the QP is strictly convex, so a set
//! whose point is feasible with multipliers λ ≥ 0 gives the minimiser, and
//! when its λ are clearly positive and no other half-space is nearly active
//! no other set (smaller or of the same size) reaches that point. Then the
//! warm set gives exactly what the full search would.

use super::solver::SolverCounts;
use super::HalfSpace;
use crate::geometry::Vec3;
use nalgebra::Matrix3;

/// At most this many half-spaces take part in a step.
const MAX_HALVES: usize = 8;

/// A warm set is kept only with every λ at least this, newtons …
const WARM_FORCE_N: f64 = 1e-4;
/// … and every other half-space at least this far from its boundary, mm.
const WARM_GAP_MM: f64 = 1e-6;

/// Up to [`MAX_HALVES`] half-spaces, inline.
#[derive(Debug, Clone, Copy, Default)]
pub(super) struct HalfSpaces {
    len: usize,
    items: [HalfSpace; MAX_HALVES],
}

impl HalfSpaces {
    pub fn push(&mut self, h: HalfSpace) {
        self.items[self.len] = h;
        self.len += 1;
    }

    pub fn is_full(&self) -> bool {
        self.len == MAX_HALVES
    }

    /// Those for which `keep` holds, in order.
    pub fn filtered(&self, keep: impl Fn(&HalfSpace) -> bool) -> HalfSpaces {
        let mut out = HalfSpaces::default();
        for h in self.iter().filter(|h| keep(h)) {
            out.push(*h);
        }
        out
    }
}

impl std::ops::Deref for HalfSpaces {
    type Target = [HalfSpace];
    fn deref(&self) -> &[HalfSpace] {
        &self.items[..self.len]
    }
}

/// The frictionless point, its active half-spaces (indices, ascending) and
/// their multipliers λ.
pub(super) struct Active {
    pub x: Vec3,
    indices: [usize; 3],
    len: usize,
    pub lambda: [f64; 3],
}

impl Active {
    pub fn indices(&self) -> &[usize] {
        &self.indices[..self.len]
    }

    fn free(x: Vec3) -> Active {
        Active {
            x,
            indices: [0; 3],
            len: 0,
            lambda: [0.0; 3],
        }
    }
}

/// The frictionless minimiser over `halves`, starting from the active set
/// of the pieces `warm`.
pub(super) fn frictionless(
    halves: &[HalfSpace],
    x_ref: Vec3,
    k: &Matrix3<f64>,
    k_inv: &Matrix3<f64>,
    warm: &[usize],
    counts: &mut SolverCounts,
) -> Active {
    if halves.iter().all(|h| h.holds(&x_ref)) {
        return Active::free(x_ref);
    }
    let mut w = [Vec3::zeros(); MAX_HALVES];
    for (w, h) in w.iter_mut().zip(halves) {
        *w = k_inv * h.a;
    }
    let problem = Problem {
        halves,
        w: &w[..halves.len()],
        x_ref,
        k_inv,
    };
    if let Some(active) = problem.warm(warm) {
        counts.warm_starts += 1;
        return active;
    }
    counts.enumerations += 1;
    problem.search(k)
}

/// One frictionless problem: the half-spaces, `w_j = K⁻¹ a_j`, the reference.
struct Problem<'a> {
    halves: &'a [HalfSpace],
    w: &'a [Vec3],
    x_ref: Vec3,
    k_inv: &'a Matrix3<f64>,
}

impl Problem<'_> {
    /// The point of the warm set when it is the only one that holds.
    fn warm(&self, pieces: &[usize]) -> Option<Active> {
        if pieces.is_empty() {
            return None;
        }
        let mut subset = [0; 3];
        for (s, piece) in subset.iter_mut().zip(pieces) {
            *s = self.halves.iter().position(|h| h.piece == *piece)?;
        }
        let subset = &mut subset[..pieces.len()];
        subset.sort_unstable();
        let active = self.candidate(subset)?;
        let clear = self
            .halves
            .iter()
            .enumerate()
            .all(|(i, h)| subset.contains(&i) || h.a.dot(&active.x) - h.b >= WARM_GAP_MM);
        let pressed = active.lambda[..subset.len()]
            .iter()
            .all(|&l| l >= WARM_FORCE_N);
        (clear && pressed).then_some(active)
    }

    /// Every set of one, two, then three half-spaces in lexicographic
    /// order; the least energy among the feasible sets of the least size.
    fn search(&self, k: &Matrix3<f64>) -> Active {
        let m = self.halves.len();
        let mut best: Option<(f64, Active)> = None;
        for size in 1..=3.min(m) {
            let mut subset = [0, 1, 2];
            loop {
                if let Some(a) = self.candidate(&subset[..size]) {
                    let e = (a.x - self.x_ref).dot(&(k * (a.x - self.x_ref)));
                    if best.as_ref().is_none_or(|b| e < b.0 - 1e-12) {
                        best = Some((e, a));
                    }
                }
                if !next_subset(&mut subset[..size], m) {
                    break;
                }
            }
            if best.is_some() {
                break;
            }
        }
        // Degenerate (more than three independent walls): stay where the
        // reference is.
        best.map_or_else(|| Active::free(self.x_ref), |(_, a)| a)
    }

    /// The point on the boundaries of `subset` (ascending indices) if it
    /// is feasible with λ ≥ 0: `x = x_ref + K⁻¹Aᵀλ` with `A x = b`, so
    /// `(A K⁻¹ Aᵀ) λ = b − A x_ref`.
    fn candidate(&self, subset: &[usize]) -> Option<Active> {
        let mut g = Matrix3::identity();
        let mut rhs = Vec3::zeros();
        for (p, &i) in subset.iter().enumerate() {
            let hi = &self.halves[i];
            rhs[p] = hi.b - hi.a.dot(&self.x_ref);
            for (q, &j) in subset.iter().enumerate() {
                g[(p, q)] = hi.a.dot(&self.w[j]);
            }
        }
        if g.determinant().abs() < 1e-12 {
            return None;
        }
        let solved = g.lu().solve(&rhs)?;
        let mut lambda = [0.0; 3];
        let mut push = Vec3::zeros();
        for (p, &i) in subset.iter().enumerate() {
            if solved[p] < -1e-9 {
                return None;
            }
            lambda[p] = solved[p];
            push += self.halves[i].a * solved[p];
        }
        let x = self.x_ref + self.k_inv * push;
        if !self.halves.iter().all(|h| h.holds(&x)) {
            return None;
        }
        let mut indices = [0; 3];
        indices[..subset.len()].copy_from_slice(subset);
        Some(Active {
            x,
            indices,
            len: subset.len(),
            lambda,
        })
    }
}

/// The next subset of `0..m` of the same size in lexicographic order.
fn next_subset(subset: &mut [usize], m: usize) -> bool {
    let size = subset.len();
    for i in (0..size).rev() {
        if subset[i] < m - size + i {
            subset[i] += 1;
            for j in i + 1..size {
                subset[j] = subset[j - 1] + 1;
            }
            return true;
        }
    }
    false
}
