//! Position and force of a compliant robot `f = K(x_ref − x)` (AIV.1) on a
//! workpiece rotated by R from its nominal orientation, with and without
//! Coulomb friction (thesis Appendix IV, eq. AIV.17–AIV.37). The checker and
//! the simulator's tests use it as the reference model of §3.5.
//!
//! Coordinates are the nominal surface frame of AIV.6/AIV.7: motion along x
//! (the nominal position is xⁿ = (dⁿ, 0, 0), AIV.8), nominal constraint force
//! along y (f_cⁿ = (0, fⁿ, 0), AIV.9), origin at the first contact.
//!
//! Friction is μ|f_c| (AIV.22) as in the thesis. That is exact on one
//! surface; in an edge each face rubs with μλ_j, so the true friction is
//! μΣλ_j (about 20 % more in a 90° groove; tests/contact_model_vs_sim.rs).
//!
//! Contacts are bilateral here: a constraint force that turns negative along
//! the nominal direction means the real (unilateral) contact is lost, which
//! §3.5 excludes with eq. 3.28.
//!
//! Force sign: forces are those the robot exerts. AIV.33 writes the friction
//! part as −μ|f_c| A_p a_p; the robot has to push *along* the motion to
//! overcome friction, so here it is +μ|f_c| A_p a_p. That is the sign that
//! gives the lag of AIV.37 and the `+ μ|f_c|/d` in the denominator of AIV.36.

use nalgebra::{DMatrix, DVector, Matrix3, Vector3};

/// Number of constraint surfaces m.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Constraints {
    One,
    Two,
}

/// AIV.6 / AIV.7: nominal admissible motion and force matrices (A_pⁿ, A_fⁿ).
pub fn nominal_admissible(m: Constraints) -> (DMatrix<f64>, DMatrix<f64>) {
    let (ex, ey, ez) = (Vector3::x(), Vector3::y(), Vector3::z());
    let cols = |v: &[Vector3<f64>]| {
        DMatrix::from_columns(
            &v.iter()
                .map(|c| DVector::from_column_slice(c.as_slice()))
                .collect::<Vec<_>>(),
        )
    };
    match m {
        Constraints::One => (cols(&[ex, ez]), cols(&[ey])),
        Constraints::Two => (cols(&[ex]), cols(&[ey, ez])),
    }
}

/// AIV.2: x_ref = K⁻¹ f_cⁿ + xⁿ for the nominal trajectory at distance dⁿ.
pub fn reference_mm(k: &Matrix3<f64>, d_n_mm: f64, f_n: f64) -> Option<Vector3<f64>> {
    Some(k.try_inverse()? * Vector3::new(0.0, f_n, 0.0) + Vector3::new(d_n_mm, 0.0, 0.0))
}

/// Where the robot is and what it pushes with.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CompliantResponse {
    /// xʳ, mm.
    pub position_mm: Vector3<f64>,
    /// f_cʳ, the constraint (normal) part of the robot force, N.
    pub constraint_force_n: Vector3<f64>,
    /// The friction part (zero without friction), N.
    pub friction_force_n: Vector3<f64>,
}

fn to_dvec(v: &Vector3<f64>) -> DVector<f64> {
    DVector::from_column_slice(v.as_slice())
}

fn to_vec3(v: &DVector<f64>) -> Vector3<f64> {
    Vector3::new(v[0], v[1], v[2])
}

/// AIV.17 (position, through AIV.14) and AIV.18 (force, through AIV.15),
/// exact for any rotation R and positive definite K. `None` if K is singular.
pub fn frictionless(
    m: Constraints,
    k: &Matrix3<f64>,
    r: &Matrix3<f64>,
    d_n_mm: f64,
    f_n: f64,
) -> Option<CompliantResponse> {
    let (ap_n, af_n) = nominal_admissible(m);
    let kd = DMatrix::from_column_slice(3, 3, k.as_slice());
    let rd = DMatrix::from_column_slice(3, 3, r.as_slice());
    let k_inv = kd.clone().try_inverse()?;
    let x_n = to_dvec(&Vector3::new(d_n_mm, 0.0, 0.0));
    let f_cn = to_dvec(&Vector3::new(0.0, f_n, 0.0));
    let ap_r = &rd * &ap_n; // AIV.12
    let af_r = &rd * &af_n; // AIV.13
                            // AIV.17: a_p d = (A_pᵀ Rᵀ K R A_p)⁻¹ A_pᵀ Rᵀ (f_cⁿ + K xⁿ)
    let motion =
        (ap_r.transpose() * &kd * &ap_r).try_inverse()? * ap_r.transpose() * (&f_cn + &kd * &x_n);
    // AIV.18: a_f f = (A_fᵀ Rᵀ K⁻¹ R A_f)⁻¹ A_fᵀ Rᵀ (K⁻¹ f_cⁿ + xⁿ)
    let force = (af_r.transpose() * &k_inv * &af_r).try_inverse()?
        * af_r.transpose()
        * (&k_inv * &f_cn + &x_n);
    Some(CompliantResponse {
        position_mm: to_vec3(&(&ap_r * motion)),       // AIV.14
        constraint_force_n: to_vec3(&(&af_r * force)), // AIV.15
        friction_force_n: Vector3::zeros(),
    })
}

/// The outcome with friction.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum FrictionResponse {
    /// Sliding: AIV.35 solved for a_p, d and |f_c| together.
    Sliding(CompliantResponse),
    /// The reference has not left the friction cone: the part stays at the
    /// origin (AIV.23–AIV.27).
    Sticking(CompliantResponse),
}

/// AIV.33–AIV.35 with the robot-force sign (module doc): the position
/// x = A_p a_p d on the rotated surface where the tangential robot force is
/// μ|f_c| along a_p. As in the thesis, the friction opposes the direction
/// from the origin a_p (a straight-line motion from the first contact).
pub fn with_friction(
    m: Constraints,
    k: &Matrix3<f64>,
    r: &Matrix3<f64>,
    d_n_mm: f64,
    f_n: f64,
    mu: f64,
) -> Option<FrictionResponse> {
    let (ap_n, af_n) = nominal_admissible(m);
    let rd = DMatrix::from_column_slice(3, 3, r.as_slice());
    let kd = DMatrix::from_column_slice(3, 3, k.as_slice());
    let ap = &rd * &ap_n;
    let af = &rd * &af_n;
    let x_ref = to_dvec(&reference_mm(k, d_n_mm, f_n)?);
    let robot_force = |u: &DVector<f64>| &kd * (&x_ref - &ap * u);
    let normal = |u: &DVector<f64>| (af.transpose() * robot_force(u)).norm();
    let g = ap.transpose() * &kd * &x_ref; // A_pᵀ (f_cⁿ + K xⁿ)
    let mtx = ap.transpose() * &kd * &ap;
    let zero = DVector::zeros(ap.ncols());
    // Sticking at the origin while the tangential force is inside the cone.
    if g.norm() <= mu * normal(&zero) {
        let f = robot_force(&zero);
        let f_c = &af * (af.transpose() * &f);
        return Some(FrictionResponse::Sticking(CompliantResponse {
            position_mm: Vector3::zeros(),
            constraint_force_n: to_vec3(&f_c),
            friction_force_n: to_vec3(&(&f - &f_c)),
        }));
    }
    // AIV.35: (A_pᵀ K A_p + μ|f_c|/d I) a_p d = A_pᵀ(f_cⁿ + K xⁿ), a fixed
    // point in (|f_c|, d): both change slowly with the position.
    let mut u = mtx.clone().try_inverse()? * &g;
    for _ in 0..500 {
        let lambda = mu * normal(&u) / u.norm().max(1e-12);
        let next = (&mtx + DMatrix::identity(ap.ncols(), ap.ncols()) * lambda).try_inverse()? * &g;
        let step = (&next - &u).norm();
        u = next;
        if step < 1e-12 * (1.0 + u.norm()) {
            break;
        }
    }
    let f = robot_force(&u);
    let f_c = &af * (af.transpose() * &f);
    Some(FrictionResponse::Sliding(CompliantResponse {
        position_mm: to_vec3(&(&ap * &u)),
        constraint_force_n: to_vec3(&f_c),
        friction_force_n: to_vec3(&(&f - &f_c)),
    }))
}

/// AIV.29: the friction coefficient that keeps the part stuck at the origin
/// as the reference runs off to infinity, |A_pᵀ î| / |A_fᵀ î| (infinite in
/// the nominal orientation: sticking never happens there).
pub fn sticking_coefficient(m: Constraints, r: &Matrix3<f64>) -> f64 {
    let (ap_n, af_n) = nominal_admissible(m);
    let rd = DMatrix::from_column_slice(3, 3, r.as_slice());
    let i = to_dvec(&Vector3::x());
    let num = ((&rd * ap_n).transpose() * &i).norm();
    let den = ((&rd * af_n).transpose() * &i).norm();
    if den == 0.0 {
        f64::INFINITY
    } else {
        num / den
    }
}

/// AIV.32: the workpiece rotation at which sticking starts,
/// φ_stick = π/2 − arctan μ (the same for one and two constraints).
pub fn sticking_angle_rad(mu: f64) -> f64 {
    std::f64::consts::FRAC_PI_2 - mu.atan()
}

/// AIV.36: position error normal to the motion with friction, one surface,
/// rotation φ about x: fⁿ sin φ / (k_y sin²φ + k_z cos²φ + μ|f_c|/d). (The
/// thesis prints k_x for the cos² term; the spring that resists the error
/// is the one along z, and k_x = k_z in §3.5.)
pub fn normal_error_with_friction_mm(
    f_n: f64,
    phi: f64,
    k_y: f64,
    k_z: f64,
    mu: f64,
    f_c: f64,
    d_mm: f64,
) -> f64 {
    let (s, c) = phi.sin_cos();
    f_n * s / (k_y * s * s + k_z * c * c + mu * f_c / d_mm)
}

/// AIV.37: the lag along the motion that friction causes, μ|f_c| / k_x.
pub fn parallel_error_with_friction_mm(mu: f64, f_c: f64, k_x: f64) -> f64 {
    mu * f_c / k_x
}

/// An axis of the nominal frame that the workpiece rotates about.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum RotationAxis {
    X,
    Y,
    Z,
}

/// Figures AIV.2 / AIV.3: the frictionless response to a rotation φ about
/// one axis of the nominal frame, in closed form. The thesis's figures set
/// the two stiffnesses involved to k_x and k_y; the general forms below name
/// the spring along each affected axis (they agree when k_x = k_y = k_z).
pub fn single_axis(
    m: Constraints,
    axis: RotationAxis,
    k: [f64; 3],
    phi: f64,
    d: f64,
    f_n: f64,
) -> CompliantResponse {
    let [kx, ky, kz] = k;
    let (s, c) = phi.sin_cos();
    let zero = Vector3::zeros();
    let resp = |p: Vector3<f64>, f: Vector3<f64>| CompliantResponse {
        position_mm: p,
        constraint_force_n: f,
        friction_force_n: zero,
    };
    match (m, axis) {
        // One surface, φ_x: error along the tilted z, force scaled.
        (Constraints::One, RotationAxis::X) => {
            let den = ky * s * s + kz * c * c;
            let p = Vector3::new(d, 0.0, 0.0) + f_n * s / den * Vector3::new(0.0, s, -c);
            resp(p, f_n * kz * c / den * Vector3::new(0.0, c, s))
        }
        // φ about the normal changes nothing but the desired position.
        (Constraints::One, RotationAxis::Y) => {
            resp(Vector3::new(d, 0.0, 0.0), Vector3::new(0.0, f_n, 0.0))
        }
        // φ_z (one or two surfaces): distance and force magnitude change.
        (_, RotationAxis::Z) => {
            let den = ky * s * s + kx * c * c;
            let along = (kx * c * d + f_n * s) / den;
            let force = (kx * f_n * c - kx * ky * d * s) / den;
            resp(
                along * Vector3::new(c, s, 0.0),
                force * Vector3::new(-s, c, 0.0),
            )
        }
        // Two surfaces, φ_x about the motion: force keeps the nominal y.
        (Constraints::Two, RotationAxis::X) => {
            resp(Vector3::new(d, 0.0, 0.0), Vector3::new(0.0, f_n, 0.0))
        }
        // Two surfaces, φ_y: a force along the tilted z appears.
        (Constraints::Two, RotationAxis::Y) => {
            let den = kx * c * c + kz * s * s;
            let along = kx * c * d / den;
            let f = Vector3::new(0.0, f_n, 0.0) + kx * kz * d * s / den * Vector3::new(s, 0.0, c);
            resp(along * Vector3::new(c, 0.0, -s), f)
        }
    }
}
