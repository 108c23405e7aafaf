//! What a body stepping through a scene carries from one step to the next:
//! the buffers of the step, K⁻¹, the last active set and the friction
//! problem's factorisations, so that a step in an unchanged contact state
//! enumerates nothing, factorises nothing and allocates nothing.

use super::active::{frictionless, HalfSpaces};
use super::friction::Factors;
use super::{HalfSpace, Scene};
use crate::geometry::Vec3;
use nalgebra::Matrix3;

/// The state a body carries between contact steps (see the module doc of
/// `contact`). A fresh one gives the same steps, only slower.
#[derive(Debug, Clone, Default)]
pub struct Solver {
    /// Pieces near the sphere this step, with their distance.
    near: Vec<(f64, HalfSpace)>,
    /// K and K⁻¹ of the last step.
    compliance: Option<(Matrix3<f64>, Matrix3<f64>)>,
    /// The pieces of the last step's active set.
    warm: [usize; 3],
    warm_len: usize,
    /// The friction problem of the last active set.
    factors: Option<Factors>,
    counts: SolverCounts,
}

/// How the solver's steps went: a check that the reuse happens.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct SolverCounts {
    /// Active sets taken from the previous step.
    pub warm_starts: u64,
    /// Steps in contact that tried every active set.
    pub enumerations: u64,
    /// Tangent bases and normal-force pseudo-inverses computed.
    pub factorisations: u64,
}

/// The outcome of the friction step on a set of half-spaces.
pub(super) struct Settled {
    pub x: Vec3,
    /// The active half-spaces (at most three).
    pub rows: HalfSpaces,
    /// Their normal forces λ, newtons.
    pub lambda: [f64; 3],
}

impl Solver {
    pub fn counts(&self) -> SolverCounts {
        self.counts
    }

    /// The supporting half-spaces of the pieces the sphere at `x_prev` may
    /// reach on its way to `x_ref`, nearest first, coplanar twins dropped.
    pub(super) fn half_spaces(&mut self, scene: &Scene, x_prev: &Vec3, x_ref: &Vec3) -> HalfSpaces {
        let r = scene.sphere_radius_mm;
        let limit = r + 2.0 * (x_ref - x_prev).norm() + 2.0;
        self.near.clear();
        for (piece, poly) in scene.pieces.iter().enumerate() {
            let Some(c) = poly.closest_within(x_prev, limit) else {
                continue;
            };
            if c.distance < limit {
                let a = c.normal;
                let b = c.normal.dot(&c.point) + r;
                self.near.push((c.distance, HalfSpace { piece, a, b }));
            }
        }
        // Insertion sort: stable (ties keep piece order) and no buffer.
        for i in 1..self.near.len() {
            let mut j = i;
            while j > 0 && self.near[j - 1].0.total_cmp(&self.near[j].0).is_gt() {
                self.near.swap(j - 1, j);
                j -= 1;
            }
        }
        // Coplanar pieces (a floor made of several convex pieces) give the
        // same half-space twice: keep one, the contact is one constraint.
        let mut unique = HalfSpaces::default();
        for (_, h) in &self.near {
            let twin = unique
                .iter()
                .any(|u| (u.a - h.a).norm() < 1e-6 && (u.b - h.b).abs() < 1e-6);
            if !twin && !unique.is_full() {
                unique.push(*h);
            }
        }
        unique
    }

    /// K⁻¹, computed again only when K changes.
    pub(super) fn compliance(&mut self, stiffness: &Matrix3<f64>) -> Matrix3<f64> {
        if let Some((k, k_inv)) = &self.compliance {
            if same_bits(k.as_slice(), stiffness.as_slice()) {
                return *k_inv;
            }
        }
        let k_inv = stiffness.try_inverse().unwrap_or_else(Matrix3::identity);
        self.compliance = Some((*stiffness, k_inv));
        k_inv
    }

    /// Keeps the pieces of this step's active set for the next step.
    pub(super) fn remember(&mut self, rows: &[HalfSpace]) {
        self.warm_len = rows.len();
        for (w, h) in self.warm.iter_mut().zip(rows) {
            *w = h.piece;
        }
    }

    /// The step against `halves`: the frictionless point and its active
    /// set, then friction on that set (the normal forces settle at once
    /// unless K couples normal and tangential directions).
    pub(super) fn frictional(
        &mut self,
        mu: f64,
        halves: &HalfSpaces,
        x_prev: Vec3,
        x_ref: Vec3,
        stiffness: &Matrix3<f64>,
        k_inv: &Matrix3<f64>,
    ) -> Settled {
        let warm = &self.warm[..self.warm_len];
        let active = frictionless(halves, x_ref, stiffness, k_inv, warm, &mut self.counts);
        let mut rows = HalfSpaces::default();
        for &j in active.indices() {
            rows.push(halves[j]);
        }
        let n = rows.len();
        let mut lambda = active.lambda;
        let mut x = active.x;
        if n > 0 && mu > 0.0 {
            let factors = self.factors(&rows, stiffness);
            let mut c_last = f64::NAN;
            for _ in 0..4 {
                let c = mu * lambda[..n].iter().map(|l| l.max(0.0)).sum::<f64>();
                // Stop when the friction bound does.
                if (c - c_last).abs() <= 1e-12 * c.max(1.0) {
                    break;
                }
                c_last = c;
                let candidate = factors.with_friction(active.x, x_prev, c);
                if !halves.iter().all(|h| h.holds(&candidate)) {
                    break; // keep the frictionless point rather than penetrate
                }
                x = candidate;
                lambda = factors.normal_forces(&(stiffness * (x - x_ref)));
            }
        }
        Settled { x, rows, lambda }
    }

    /// The friction factorisations of `rows` under `stiffness`, reused
    /// while both are unchanged.
    fn factors(&mut self, rows: &[HalfSpace], stiffness: &Matrix3<f64>) -> &Factors {
        if self
            .factors
            .as_ref()
            .is_none_or(|f| !f.fits(rows, stiffness))
        {
            self.counts.factorisations += 1;
            self.factors = None;
        }
        self.factors
            .get_or_insert_with(|| Factors::new(rows, stiffness))
    }
}

/// Whether two slices of numbers are equal bit for bit (so a cached
/// result is exactly what computing it again would give).
pub(super) fn same_bits(a: &[f64], b: &[f64]) -> bool {
    a.len() == b.len() && a.iter().zip(b).all(|(x, y)| x.to_bits() == y.to_bits())
}
