//! App. IV closed forms against independent numerical solutions written
//! here: the frictionless equilibrium as the minimum of the spring energy on
//! the rotated surface (golden-section coordinate search, no linear algebra
//! shared with the library), and the frictional equilibrium by stepping the
//! reference forward quasi-statically with Coulomb friction opposite the
//! *velocity* (history-dependent, as a real contact is).

use nalgebra::{Matrix3, Rotation3, Vector3};
use phd_analysis::contact::controller_model::{
    frictionless, normal_error_with_friction_mm, parallel_error_with_friction_mm, single_axis,
    sticking_angle_rad, sticking_coefficient, with_friction, Constraints, FrictionResponse,
    RotationAxis,
};

/// Tangent basis of the rotated surface and its normals (world frame).
fn rotated_spaces(m: Constraints, r: &Matrix3<f64>) -> (Vec<Vector3<f64>>, Vec<Vector3<f64>>) {
    let (ex, ey, ez) = (Vector3::x(), Vector3::y(), Vector3::z());
    match m {
        Constraints::One => (vec![r * ex, r * ez], vec![r * ey]),
        Constraints::Two => (vec![r * ex], vec![r * ey, r * ez]),
    }
}

fn energy(k: &Matrix3<f64>, x_ref: &Vector3<f64>, x: &Vector3<f64>) -> f64 {
    let e = x_ref - x;
    0.5 * e.dot(&(k * e))
}

/// Golden-section search of a 1-D convex function on [a, b].
fn golden(f: impl Fn(f64) -> f64, mut a: f64, mut b: f64) -> f64 {
    let g = (5f64.sqrt() - 1.0) / 2.0;
    for _ in 0..200 {
        let c = b - g * (b - a);
        let d = a + g * (b - a);
        if f(c) < f(d) {
            b = d;
        } else {
            a = c;
        }
    }
    0.5 * (a + b)
}

/// The frictionless equilibrium: the minimum spring energy on the surface.
fn minimise_energy(
    m: Constraints,
    k: &Matrix3<f64>,
    r: &Matrix3<f64>,
    d: f64,
    f_n: f64,
) -> (Vector3<f64>, Vector3<f64>) {
    let x_ref = Vector3::new(d, f_n / k[(1, 1)], 0.0);
    let (tangents, _) = rotated_spaces(m, r);
    let mut u = vec![0.0; tangents.len()];
    let pos = |u: &[f64]| {
        tangents
            .iter()
            .zip(u)
            .map(|(t, c)| t * *c)
            .sum::<Vector3<f64>>()
    };
    for _ in 0..60 {
        for i in 0..u.len() {
            let best = golden(
                |c| {
                    let mut w = u.clone();
                    w[i] = c;
                    energy(k, &x_ref, &pos(&w))
                },
                -1000.0,
                1000.0,
            );
            u[i] = best;
        }
    }
    let x = pos(&u);
    (x, k * (x_ref - x))
}

fn diag(k: [f64; 3]) -> Matrix3<f64> {
    Matrix3::from_diagonal(&Vector3::from(k))
}

fn rel_err(a: &Vector3<f64>, b: &Vector3<f64>) -> f64 {
    (a - b).norm() / b.norm().max(1e-9)
}

/// A deterministic spread of rotations and stiffnesses.
fn cases() -> Vec<(Matrix3<f64>, [f64; 3])> {
    let mut out = Vec::new();
    for i in 0..12 {
        let t = i as f64;
        let axis = Vector3::new(
            (1.3 * t).sin(),
            (0.7 * t + 1.0).cos(),
            0.4 + (0.3 * t).sin(),
        );
        let angle = (0.5 + 0.8 * t).to_radians();
        let r = *Rotation3::from_axis_angle(&nalgebra::Unit::new_normalize(axis), angle).matrix();
        let k = [0.4 + 0.2 * t, 2.5 - 0.15 * t, 0.8 + 0.1 * (t * 1.7).sin()];
        out.push((r, k));
    }
    out
}

#[test]
fn aiv17_aiv18_match_the_energy_minimum_for_any_rotation_and_stiffness() {
    for m in [Constraints::One, Constraints::Two] {
        for (r, k) in cases() {
            let kk = diag(k);
            let (d, f_n) = (150.0, 6.0);
            let closed = frictionless(m, &kk, &r, d, f_n).expect("K is invertible");
            let (x_num, f_num) = minimise_energy(m, &kk, &r, d, f_n);
            assert!(
                rel_err(&closed.position_mm, &x_num) < 0.01,
                "{m:?} position {:?} vs {:?}",
                closed.position_mm,
                x_num
            );
            // At the minimum the robot force is normal to the surface: it is
            // the constraint force of AIV.18.
            assert!(
                rel_err(&closed.constraint_force_n, &f_num) < 0.01,
                "{m:?} force {:?} vs {f_num:?}",
                closed.constraint_force_n
            );
        }
    }
}

fn axis_rotation(axis: RotationAxis, phi: f64) -> Matrix3<f64> {
    let a = match axis {
        RotationAxis::X => Vector3::x_axis(),
        RotationAxis::Y => Vector3::y_axis(),
        RotationAxis::Z => Vector3::z_axis(),
    };
    *Rotation3::from_axis_angle(&a, phi).matrix()
}

#[test]
fn figure_aiv2_aiv3_single_axis_forms_match_the_energy_minimum() {
    let k = [0.9, 1.7, 0.5]; // deliberately unequal: names the right spring
    for m in [Constraints::One, Constraints::Two] {
        for axis in [RotationAxis::X, RotationAxis::Y, RotationAxis::Z] {
            for phi_deg in [-6.0, 1.5, 10.0] {
                let phi = f64::to_radians(phi_deg);
                let (d, f_n) = (189.0, 6.0);
                let closed = single_axis(m, axis, k, phi, d, f_n);
                let (x_num, f_num) =
                    minimise_energy(m, &diag(k), &axis_rotation(axis, phi), d, f_n);
                assert!(
                    rel_err(&closed.position_mm, &x_num) < 0.01,
                    "{m:?} {axis:?} {phi_deg}: {:?} vs {x_num:?}",
                    closed.position_mm
                );
                assert!(
                    rel_err(&closed.constraint_force_n, &f_num) < 0.01,
                    "{m:?} {axis:?} {phi_deg}: force"
                );
            }
        }
    }
}

#[test]
fn the_printed_figure_aiv2_row_one_needs_kx_equal_kz() {
    // Fig. AIV.2, φ_x, as printed: error fⁿ sin φ / (k_y sin²φ + k_x cos²φ).
    let printed = |k: [f64; 3], phi: f64, f_n: f64| {
        f_n * phi.sin() / (k[1] * phi.sin().powi(2) + k[0] * phi.cos().powi(2))
    };
    let phi = 3f64.to_radians();
    for (k, agrees) in [([1.0, 1.5, 1.0], true), ([0.5, 1.5, 2.0], false)] {
        let (x_num, _) = minimise_energy(
            Constraints::One,
            &diag(k),
            &axis_rotation(RotationAxis::X, phi),
            100.0,
            6.0,
        );
        let error_normal = x_num.yz().norm();
        let ok = (printed(k, phi, 6.0) - error_normal).abs() < 0.01 * error_normal;
        assert_eq!(
            ok,
            agrees,
            "k = {k:?}: printed {} vs numerical {error_normal}",
            printed(k, phi, 6.0)
        );
    }
}

/// Quasi-static stepping with Coulomb friction opposite the velocity: the
/// reference advances by `step` mm; the part sticks while the tangential
/// robot force is in the friction cone, else slides by the Δu for which the
/// remaining tangential force is μN along Δu (a 1-D bisection on |Δu|).
fn step_with_friction(
    m: Constraints,
    k: &Matrix3<f64>,
    r: &Matrix3<f64>,
    d_end: f64,
    f_n: f64,
    mu: f64,
) -> Vector3<f64> {
    let (tangents, normals) = rotated_spaces(m, r);
    let n_t = tangents.len();
    let mtx = nalgebra::DMatrix::from_fn(n_t, n_t, |i, j| tangents[i].dot(&(k * tangents[j])));
    let mut u = nalgebra::DVector::<f64>::zeros(n_t);
    let steps = (d_end / 0.05).ceil() as usize;
    for s in 1..=steps {
        let d = d_end * s as f64 / steps as f64;
        let x_ref = Vector3::new(d, f_n / k[(1, 1)], 0.0);
        let x = tangents
            .iter()
            .enumerate()
            .map(|(i, t)| t * u[i])
            .sum::<Vector3<f64>>();
        let force = k * (x_ref - x);
        let normal_force = normals
            .iter()
            .map(|n| n.dot(&force).powi(2))
            .sum::<f64>()
            .sqrt();
        let tangential =
            nalgebra::DVector::from_iterator(n_t, tangents.iter().map(|t| t.dot(&force)));
        if tangential.norm() <= mu * normal_force {
            continue; // sticking
        }
        let du_of = |rho: f64| {
            let a = &mtx + nalgebra::DMatrix::identity(n_t, n_t) * (mu * normal_force / rho);
            a.lu()
                .solve(&tangential)
                .unwrap_or_else(|| nalgebra::DVector::zeros(n_t))
        };
        let (mut lo, mut hi) = (
            1e-12,
            tangential.norm() / mtx.symmetric_eigenvalues().min() + 1e-9,
        );
        for _ in 0..100 {
            let mid = 0.5 * (lo + hi);
            if du_of(mid).norm() > mid {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        u += du_of(0.5 * (lo + hi));
    }
    tangents.iter().enumerate().map(|(i, t)| t * u[i]).sum()
}

#[test]
fn aiv35_matches_quasi_static_stepping_where_the_motion_is_straight() {
    let k = diag([1.0, 1.2, 0.9]);
    let (d, f_n, mu) = (120.0, 6.0, 0.4);
    // Rotations for which the frictional path is a straight line from the
    // first contact, the case AIV.33–35 assume.
    let cases = [
        (Constraints::One, RotationAxis::Z, 1.5),
        (Constraints::One, RotationAxis::Z, -4.0),
        (Constraints::One, RotationAxis::Y, 3.0),
        (Constraints::Two, RotationAxis::Y, 2.0),
        (Constraints::Two, RotationAxis::Z, -3.0),
        (Constraints::Two, RotationAxis::X, 5.0),
    ];
    for (m, axis, phi_deg) in cases {
        let r = axis_rotation(axis, f64::to_radians(phi_deg));
        let stepped = step_with_friction(m, &k, &r, d, f_n, mu);
        let Some(FrictionResponse::Sliding(model)) = with_friction(m, &k, &r, d, f_n, mu) else {
            panic!("{m:?} {axis:?} {phi_deg}: expected sliding");
        };
        let e = rel_err(&model.position_mm, &stepped);
        eprintln!(
            "AIV.35 vs stepping, {m:?} {axis:?} {phi_deg}°: {:.4} %",
            100.0 * e
        );
        assert!(
            e < 0.01,
            "{m:?} {axis:?} {phi_deg}°: model {:?} stepped {stepped:?} ({:.3} %)",
            model.position_mm,
            100.0 * e
        );
        // AIV.37: friction makes the part lag by μ|f_c|/k_x along the motion.
        let frictionless_x = frictionless(m, &k, &r, d, f_n)
            .expect("invertible")
            .position_mm;
        let lag = frictionless_x.norm() - stepped.norm();
        let expected =
            parallel_error_with_friction_mm(mu, model.constraint_force_n.norm(), k[(0, 0)]);
        assert!(
            (lag - expected).abs() < 0.05 * expected + 0.02,
            "{m:?} {axis:?}: lag {lag} vs AIV.37 {expected}"
        );
    }
}

#[test]
fn aiv36_friction_reduces_the_normal_error_and_bounds_the_stepped_one() {
    // One surface rotated about x: the one case where friction turns the
    // motion (Fig. AIV.6). The stepped path starts at the origin and bends
    // towards the frictionless offset; AIV.36 bounds it from above and the
    // frictionless error bounds AIV.36.
    let (kx, ky, kz) = (1.0, 1.2, 0.9);
    let k = diag([kx, ky, kz]);
    let (f_n, mu, phi) = (6.0, 0.4, 3f64.to_radians());
    let r = axis_rotation(RotationAxis::X, phi);
    let d = 150.0;
    let stepped = step_with_friction(Constraints::One, &k, &r, d, f_n, mu);
    let normal_dir = Vector3::new(0.0, phi.sin(), -phi.cos());
    let stepped_err = stepped.dot(&normal_dir);
    let no_friction = single_axis(Constraints::One, RotationAxis::X, [kx, ky, kz], phi, d, f_n);
    let nofr_err = no_friction.position_mm.dot(&normal_dir);
    let f_c = no_friction.constraint_force_n.norm();
    let aiv36 = normal_error_with_friction_mm(f_n, phi, ky, kz, mu, f_c, d);
    assert!(
        aiv36 < nofr_err,
        "friction must reduce the normal error: {aiv36} vs {nofr_err}"
    );
    // The thesis's conclusion holds for the history-dependent path too:
    // friction never increases the normal error ...
    assert!(
        stepped_err <= nofr_err * (1.0 + 1e-9),
        "stepped {stepped_err} vs frictionless {nofr_err}"
    );
    // ... and AIV.36 (friction opposite the direction from the origin) is
    // within 2 % of friction opposite the velocity (measured: 1.8 %).
    assert!(
        (stepped_err - aiv36).abs() < 0.02 * aiv36,
        "stepped {stepped_err} vs AIV.36 {aiv36}"
    );
    // The straight-line model (AIV.35) gives the same error as AIV.36.
    let Some(FrictionResponse::Sliding(model)) =
        with_friction(Constraints::One, &k, &r, d, f_n, mu)
    else {
        panic!("expected sliding");
    };
    let model_err = model.position_mm.dot(&normal_dir);
    assert!(
        (model_err - aiv36).abs() < 0.02 * aiv36,
        "AIV.35 {model_err} vs AIV.36 {aiv36}"
    );
}

#[test]
fn aiv29_aiv32_sticking_angle_matches_stepping() {
    let mu = 0.66;
    let phi_stick = sticking_angle_rad(mu);
    assert!((phi_stick.to_degrees() - (90.0 - 0.66f64.atan().to_degrees())).abs() < 1e-12);
    // The thesis's example: cast iron, μ = 1.1 → 42°.
    assert!((sticking_angle_rad(1.1).to_degrees() - 42.0).abs() < 0.5);
    let k = diag([1.0, 1.0, 1.0]);
    for m in [Constraints::One, Constraints::Two] {
        for (phi, sticks) in [(phi_stick + 0.02, true), (phi_stick - 0.02, false)] {
            // Tilted so that the advancing reference presses into the
            // surface (the other sign lifts off instead, eq. 3.28).
            let r = axis_rotation(RotationAxis::Z, -phi);
            // AIV.29: the coefficient that just sticks, against μ.
            assert_eq!(
                sticking_coefficient(m, &r) <= mu,
                sticks,
                "{m:?} φ = {}",
                phi.to_degrees()
            );
            // AIV.29 is the limit dⁿ → ∞: after a first transient (the
            // nominal force is not along the tilted normal) a stuck part
            // stops moving however far the reference runs.
            let far = step_with_friction(m, &k, &r, 2000.0, 6.0, mu);
            let moved = (far - step_with_friction(m, &k, &r, 1000.0, 6.0, mu)).norm();
            assert_eq!(
                moved < 1e-6,
                sticks,
                "{m:?} φ = {}°: moved {moved} mm",
                phi.to_degrees()
            );
        }
    }
}
