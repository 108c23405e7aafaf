//! One damped-least-squares (Levenberg–Marquardt) descent from a seed: the
//! inner loop of inverse kinematics.
//!
//! The step is taken in task space, dq = J'ᵀ (J'J'ᵀ + λI)⁻¹ e', with the
//! orientation rows scaled by a length so that millimetres and radians weigh
//! alike. λ grows when a step does not reduce the error and shrinks when it
//! does. Joints held at a limit by a step that pushes outward are taken out
//! of the step (an active set), so the other joints still make progress.
//!
//! A chain with fewer than six joints cannot take an arbitrary orientation:
//! the rotation directions that the left null space of J reaches are
//! "dropped", and the orientation error is projected off them, so the descent
//! reaches the position exactly and the orientation as nearly as it can.

use nalgebra::{Isometry3, Matrix6, SymmetricEigen, Unit, UnitQuaternion, Vector3, Vector6};

use crate::chain::Chain;

/// A step keeping more than this fraction of the squared error gains little.
const STALL_FRACTION: f64 = 0.999;
/// Steps of little gain in a row after which a descent gives up.
const STALL_STEPS: usize = 4;

/// Relative weight of orientation in `ProjectedPose` mode (see `scale`).
const PROJECTED_ORIENTATION_WEIGHT: f64 = 1e-3;

/// What the target constrains.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Mode {
    /// Tool point position only.
    Position,
    /// Position and full orientation (six or more joints).
    Pose,
    /// Position and the orientation the chain can honour (under six joints).
    ProjectedPose,
}

/// Target and tolerances of one descent.
#[derive(Debug, Clone)]
pub(crate) struct Problem<'a> {
    pub chain: &'a Chain,
    pub position_mm: Vector3<f64>,
    pub rotation: UnitQuaternion<f64>,
    pub mode: Mode,
    pub limited: bool,
    pub position_tolerance_mm: f64,
    pub orientation_tolerance_rad: f64,
    pub max_iterations: usize,
    /// mm per rad: the weight of orientation error against position error.
    pub orientation_scale_mm: f64,
}

/// The end of one descent.
#[derive(Debug, Clone)]
pub(crate) struct Attempt {
    pub q: Vec<f64>,
    pub position_error_mm: f64,
    /// The orientation error the descent minimised (projected in
    /// `ProjectedPose` mode, zero in `Position` mode).
    pub task_orientation_error_rad: f64,
    /// The full orientation error (zero in `Position` mode).
    pub orientation_error_rad: f64,
    /// Dropped rotation directions at `q` (base frame), `ProjectedPose` only.
    pub dropped_axes: Vec<Unit<Vector3<f64>>>,
    pub converged: bool,
}

/// Errors at one configuration.
struct Residual {
    /// Scaled, projected task error (orientation rows zero in Position mode).
    task: Vector6<f64>,
    cost: f64,
    position_mm: f64,
    task_orientation_rad: f64,
    orientation_rad: f64,
}

impl Problem<'_> {
    fn residual(&self, pose: &Isometry3<f64>, dropped: &[Unit<Vector3<f64>>]) -> Residual {
        let e_p = self.position_mm - pose.translation.vector;
        let (e_o, full) = match self.mode {
            Mode::Position => (Vector3::zeros(), 0.0),
            Mode::Pose | Mode::ProjectedPose => {
                // Rotation vector taking the current orientation to the
                // target, in the base frame (matches the Jacobian's ω rows).
                let e = (self.rotation * pose.rotation.inverse()).scaled_axis();
                let mut projected = e;
                for d in dropped {
                    projected -= d.into_inner() * d.dot(&e);
                }
                (projected, e.norm())
            }
        };
        let s = self.scale();
        let task = Vector6::new(e_p.x, e_p.y, e_p.z, s * e_o.x, s * e_o.y, s * e_o.z);
        Residual {
            cost: task.norm_squared(),
            task,
            position_mm: e_p.norm(),
            task_orientation_rad: e_o.norm(),
            orientation_rad: full,
        }
    }

    /// Weight of the orientation rows. Projected, the orientation is second
    /// to the position: with the dropped axes depending on the configuration,
    /// an equal weight would let the descent trade position for a smaller
    /// projected orientation error.
    fn scale(&self) -> f64 {
        match self.mode {
            Mode::Position => 0.0,
            Mode::Pose => self.orientation_scale_mm,
            Mode::ProjectedPose => self.orientation_scale_mm * PROJECTED_ORIENTATION_WEIGHT,
        }
    }

    fn scaled_columns(&self, columns: &[Vector6<f64>]) -> Vec<Vector6<f64>> {
        let s = self.scale();
        columns
            .iter()
            .map(|c| Vector6::new(c[0], c[1], c[2], s * c[3], s * c[4], s * c[5]))
            .collect()
    }

    /// Rotation directions the chain cannot produce while the tool point is
    /// held: angular parts of the left null space of the scaled Jacobian.
    fn dropped_axes(&self, scaled: &[Vector6<f64>]) -> Vec<Unit<Vector3<f64>>> {
        if self.mode != Mode::ProjectedPose {
            return Vec::new();
        }
        let a: Matrix6<f64> = scaled.iter().map(|c| c * c.transpose()).sum();
        let eigen = SymmetricEigen::new(a);
        let mut order: Vec<usize> = (0..6).collect();
        order.sort_by(|&i, &j| eigen.eigenvalues[i].total_cmp(&eigen.eigenvalues[j]));
        let missing = 6usize.saturating_sub(scaled.len());
        let mut axes: Vec<Unit<Vector3<f64>>> = Vec::new();
        for &i in order.iter().take(missing) {
            let v = eigen.eigenvectors.column(i);
            let mut w = Vector3::new(v[3], v[4], v[5]);
            for d in &axes {
                w -= d.into_inner() * d.dot(&w);
            }
            // A null direction that is (almost) all translation is a position
            // singularity, not a dropped rotation.
            if let Some(axis) = Unit::try_new(w, 0.1) {
                axes.push(axis);
            }
        }
        axes
    }

    /// The dropped rotation axes at `q` when an orientation is asked of a
    /// chain with under six joints (empty otherwise).
    pub fn dropped_axes_at(&self, q: &[f64]) -> Vec<Unit<Vector3<f64>>> {
        if self.mode == Mode::Position || self.chain.dof() >= 6 {
            return Vec::new();
        }
        let projected = Problem {
            mode: Mode::ProjectedPose,
            ..self.clone()
        };
        let (_, columns) = self.chain.jacobian(q);
        projected.dropped_axes(&projected.scaled_columns(&columns))
    }

    fn converged(&self, r: &Residual) -> bool {
        r.position_mm <= self.position_tolerance_mm
            && r.task_orientation_rad <= self.orientation_tolerance_rad
    }

    fn clamp(&self, q: &mut [f64]) {
        if self.limited {
            self.chain.clamp_to_limits(q);
        }
    }

    /// Squared task error at `q`, without projection: ranks seeds.
    pub fn cost_at(&self, q: &[f64]) -> f64 {
        self.residual(&self.chain.tool_pose_mm(q), &[]).cost
    }

    /// Descends from `seed`.
    pub fn descend(&self, seed: &[f64]) -> Attempt {
        let chain = self.chain;
        let mut q = seed.to_vec();
        self.clamp(&mut q);
        let (mut pose, mut columns) = chain.jacobian(&q);
        let mut scaled = self.scaled_columns(&columns);
        let mut dropped = self.dropped_axes(&scaled);
        let mut r = self.residual(&pose, &dropped);
        let mut mu = 1e-3;
        let mut converged = self.converged(&r);
        let mut free = vec![true; q.len()];
        let mut trial = q.clone();
        let mut stalled = 0;
        for _ in 0..self.max_iterations {
            if converged {
                break;
            }
            let mut accepted = false;
            while mu < 1e8 {
                free.iter_mut().for_each(|f| *f = true);
                let mut dq = self.step(&scaled, &free, &r.task, mu);
                if self.limited {
                    // Take out joints pinned at a limit by this step, once.
                    let mut pinned = false;
                    for (i, j) in chain.joints.iter().enumerate() {
                        let push_out =
                            (q[i] <= j.lower && dq[i] < 0.0) || (q[i] >= j.upper && dq[i] > 0.0);
                        if push_out {
                            free[i] = false;
                            pinned = true;
                        }
                    }
                    if pinned {
                        dq = self.step(&scaled, &free, &r.task, mu);
                    }
                }
                for ((t, v), d) in trial.iter_mut().zip(&q).zip(&dq) {
                    *t = v + d;
                }
                self.clamp(&mut trial);
                let trial_pose = chain.tool_pose_mm(&trial);
                let trial_r = self.residual(&trial_pose, &dropped);
                if trial_r.cost < r.cost {
                    q.copy_from_slice(&trial);
                    mu = (mu / 3.0).max(1e-9);
                    accepted = true;
                    break;
                }
                mu *= 4.0;
            }
            if !accepted {
                break;
            }
            (pose, columns) = chain.jacobian(&q);
            scaled = self.scaled_columns(&columns);
            dropped = self.dropped_axes(&scaled);
            let previous_cost = r.cost;
            r = self.residual(&pose, &dropped);
            converged = self.converged(&r);
            // A descent that gains under 0.1 % per step for several steps is
            // stuck (on a limit, or at a point out of reach): a restart is
            // worth more than more iterations.
            if r.cost > STALL_FRACTION * previous_cost {
                stalled += 1;
                if stalled >= STALL_STEPS {
                    break;
                }
            } else {
                stalled = 0;
            }
        }
        // Projected, the orientation error at the best reachable orientation
        // is not exactly along the dropped axes (the rotation-vector error is
        // nonlinear), so it never reaches the tolerance: a descent that has
        // the position and can gain no more has converged.
        if self.mode == Mode::ProjectedPose && r.position_mm <= self.position_tolerance_mm {
            converged = true;
        }
        Attempt {
            q,
            position_error_mm: r.position_mm,
            task_orientation_error_rad: r.task_orientation_rad,
            orientation_error_rad: r.orientation_rad,
            dropped_axes: dropped,
            converged,
        }
    }

    /// dq = J'ᵀ (J'J'ᵀ + λI)⁻¹ e' over the free joints; λ = μ·tr(J'J'ᵀ)/6.
    fn step(&self, scaled: &[Vector6<f64>], free: &[bool], e: &Vector6<f64>, mu: f64) -> Vec<f64> {
        let mut a = Matrix6::zeros();
        for (c, _) in scaled.iter().zip(free).filter(|(_, f)| **f) {
            a += c * c.transpose();
        }
        let lambda = mu * (a.trace() / 6.0).max(1e-12);
        a += Matrix6::identity() * lambda;
        let y = match a.cholesky() {
            Some(ch) => ch.solve(e),
            None => return vec![0.0; scaled.len()],
        };
        scaled
            .iter()
            .zip(free)
            .map(|(c, f)| if *f { c.dot(&y) } else { 0.0 })
            .collect()
    }
}
