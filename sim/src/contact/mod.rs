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
//!
//! Speed: a body stepping through a scene carries a [`Solver`] from step to
//! step. It starts each step from the last step's active set (kept when it
//! is still the unique one, else every set is tried: `active`), reuses the
//! tangent basis and factorisations of the friction problem while the
//! active normals and K are unchanged (`friction`), and allocates nothing
//! once its buffers have grown.

mod active;
mod friction;
mod solver;

use crate::geometry::{ConvexPolyhedron, Vec3};
use nalgebra::Matrix3;

pub use solver::{Solver, SolverCounts};

/// The fixed scene: polyhedra (world frame), the held sphere, friction.
#[derive(Debug, Clone)]
pub struct Scene {
    pub pieces: Vec<ConvexPolyhedron>,
    pub sphere_radius_mm: f64,
    /// Coulomb friction coefficient μ between sphere and every piece.
    pub friction: f64,
}

/// One touching piece after a step.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Contact {
    /// Index into `Scene::pieces`.
    pub piece: usize,
    /// Unit contact normal, from the piece towards the sphere centre.
    pub normal: Vec3,
    /// Normal force magnitude λ ≥ 0 the piece exerts, newtons.
    pub normal_force_n: f64,
}

/// The contacts of a step: at most three (a sphere centre is held by at
/// most three independent constraints), stored inline.
#[derive(Debug, Clone, Copy, Default)]
pub struct Contacts {
    len: usize,
    items: [Contact; 3],
}

impl Contacts {
    fn push(&mut self, c: Contact) {
        self.items[self.len] = c;
        self.len += 1;
    }
}

/// At most the first three (another engine's contacts, strongest first).
impl FromIterator<Contact> for Contacts {
    fn from_iter<I: IntoIterator<Item = Contact>>(iter: I) -> Contacts {
        let mut contacts = Contacts::default();
        for c in iter.into_iter().take(3) {
            contacts.push(c);
        }
        contacts
    }
}

impl std::ops::Deref for Contacts {
    type Target = [Contact];
    fn deref(&self) -> &[Contact] {
        &self.items[..self.len]
    }
}

impl<'a> IntoIterator for &'a Contacts {
    type Item = &'a Contact;
    type IntoIter = std::slice::Iter<'a, Contact>;
    fn into_iter(self) -> Self::IntoIter {
        self.iter()
    }
}

impl PartialEq for Contacts {
    fn eq(&self, other: &Contacts) -> bool {
        **self == **other
    }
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
    pub contacts: Contacts,
}

/// A stiffness matrix: diagonal `k_i` (N/mm) along the columns of `frame`
/// (a rotation, world from compliance frame), as thesis eq. 3.22.
pub fn stiffness_in_frame(diagonal_n_per_mm: [f64; 3], frame: &Matrix3<f64>) -> Matrix3<f64> {
    let d = Matrix3::from_diagonal(&Vec3::from(diagonal_n_per_mm));
    frame * d * frame.transpose()
}

/// A half-space within this gap of the sphere (mm) is a contact it touches.
const TOUCHING_GAP_MM: f64 = 1e-6;

/// A point this far inside a half-space (mm) still counts as outside it.
const FEASIBLE_MM: f64 = 1e-9;

/// A linearised non-penetration constraint `aᵀx ≥ b`.
#[derive(Debug, Clone, Copy, Default)]
struct HalfSpace {
    piece: usize,
    a: Vec3,
    b: f64,
}

impl HalfSpace {
    fn holds(&self, x: &Vec3) -> bool {
        self.a.dot(x) >= self.b - FEASIBLE_MM
    }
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
        let mut solver = Solver::default();
        self.settle_with(&mut solver, x, ref_from, ref_to, stiffness, max_substep_mm)
    }

    /// [`Scene::settle`] carrying `solver` over from the previous call.
    pub fn settle_with(
        &self,
        solver: &mut Solver,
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
            contacts: Contacts::default(),
        };
        for i in 1..=n {
            let r = ref_from + (ref_to - ref_from) * (i as f64 / n as f64);
            result = self.step_with(solver, result.position_mm, r, stiffness);
            // A second solve re-linearises curved contact (edges, vertices).
            if !result.contacts.is_empty() {
                result = self.step_with(solver, result.position_mm, r, stiffness);
            }
        }
        result
    }

    /// One quasi-static step: the sphere starts at `x_prev` (not
    /// penetrating) and the hand reference is at `x_ref`.
    pub fn step(&self, x_prev: Vec3, x_ref: Vec3, stiffness: &Matrix3<f64>) -> StepResult {
        self.step_with(&mut Solver::default(), x_prev, x_ref, stiffness)
    }

    /// [`Scene::step`] carrying `solver` over from the previous step.
    pub fn step_with(
        &self,
        solver: &mut Solver,
        x_prev: Vec3,
        x_ref: Vec3,
        stiffness: &Matrix3<f64>,
    ) -> StepResult {
        let halves = solver.half_spaces(self, &x_prev, &x_ref);
        let k_inv = solver.compliance(stiffness);
        // A sphere sliding under friction lags its reference by μλ/k, so a
        // contact that the reference has passed may still lie ahead of the
        // sphere. First the step on the contacts the sphere already
        // touches; only if that runs into another piece does the sphere
        // reach it in this step. (Solving with every piece the reference
        // penetrates would pull the sphere onto the new contact a lag
        // early, and drop the friction at that moment.)
        let touching = halves.filtered(|h| h.a.dot(&x_prev) - h.b <= TOUCHING_GAP_MM);
        let sliding_on = (self.friction > 0.0
            && !touching.is_empty()
            && touching.len() < halves.len())
        .then(|| solver.frictional(self.friction, &touching, x_prev, x_ref, stiffness, &k_inv))
        .filter(|s| halves.iter().all(|h| h.holds(&s.x)));
        let settled = sliding_on.unwrap_or_else(|| {
            solver.frictional(self.friction, &halves, x_prev, x_ref, stiffness, &k_inv)
        });
        solver.remember(&settled.rows);
        let x = settled.x;
        let environment = stiffness * (x - x_ref);
        let mut contacts = Contacts::default();
        let mut normal_part = Vec3::zeros();
        for (h, &l) in settled.rows.iter().zip(settled.lambda.iter()) {
            if l > 1e-9 {
                contacts.push(Contact {
                    piece: h.piece,
                    normal: h.a,
                    normal_force_n: l,
                });
                normal_part += h.a * l;
            }
        }
        StepResult {
            position_mm: x,
            environment_force_n: environment,
            friction_force_n: environment - normal_part,
            contacts,
        }
    }
}

#[cfg(test)]
mod tests;
