//! The compliant robot against thesis App. IV: frictionless position and
//! force under workpiece rotation (eq. AIV.17, AIV.18) and the rotation at
//! which motion sticks (eq. AIV.32).

use nalgebra::{Matrix3, Vector3};
use phd_sim::contact::Scene;
use phd_sim::geometry::rotation_xyz_deg;
use phd_sim::{Compliance, CompliantRobot, ConvexPolyhedron, Vec3};

const R: f64 = 10.0;

/// A slab whose free side faces −y before rotation, touching a sphere
/// centred at the origin (the point of initial contact, as in App. IV).
fn surface(rotation: &Matrix3<f64>, mu: f64) -> Scene {
    let slab = ConvexPolyhedron::cuboid(
        Vec3::new(-800.0, R, -800.0),
        Vec3::new(800.0, R + 60.0, 800.0),
    )
    .expect("slab")
    .transformed(rotation, &Vec3::zeros());
    Scene {
        pieces: vec![slab],
        sphere_radius_mm: R,
        friction: mu,
    }
}

#[test]
fn frictionless_position_and_force_follow_aiv_17_and_aiv_18() {
    // About z by −4°: the surface comes towards the reference, so contact holds
    // (AIV.17 assumes the contact state is kept).
    let rot = rotation_xyz_deg([2.0, -1.5, -4.0]);
    let k = Matrix3::from_diagonal(&Vector3::new(0.8, 1.2, 0.5));
    let compliance = Compliance {
        stiffness_n_per_mm: [0.8, 1.2, 0.5],
        frame: Matrix3::identity(),
    };
    let f_n = 6.0;
    let fc_n = Vector3::new(0.0, f_n, 0.0); // eq. AIV.9
    let a_p = nalgebra::Matrix3x2::new(1.0, 0.0, 0.0, 0.0, 0.0, 1.0); // eq. AIV.6
    let a_f = Vector3::new(0.0, 1.0, 0.0);
    let k_inv = k.try_inverse().expect("K invertible");
    let mut robot = CompliantRobot::new(surface(&rot, 0.0), Vec3::zeros());
    for i in 0..=40 {
        let d = i as f64 * 5.0;
        let x_n = Vector3::new(d, 0.0, 0.0); // eq. AIV.8
        let x_ref = k_inv * fc_n + x_n; // eq. AIV.2
        let state = robot.step(x_ref, &compliance);
        // eq. AIV.17: a_p d = (A_pᵀRᵀKRA_p)⁻¹ A_pᵀRᵀ(f_cⁿ + K xⁿ), x = R A_p (a_p d).
        let m = a_p.transpose() * rot.transpose() * k * rot * a_p;
        let apd =
            m.try_inverse().expect("2x2") * (a_p.transpose() * rot.transpose() * (fc_n + k * x_n));
        let x_expected = rot * a_p * apd;
        // eq. AIV.18: a_f f = (A_fᵀRᵀK⁻¹RA_f)⁻¹ A_fᵀRᵀ(K⁻¹f_cⁿ + xⁿ), f = R A_f (a_f f).
        let s = (a_f.transpose() * rot.transpose() * k_inv * rot * a_f)[(0, 0)];
        let aff = (a_f.transpose() * rot.transpose() * (k_inv * fc_n + x_n))[(0, 0)] / s;
        let f_expected = rot * a_f * aff;
        assert!(
            (state.position_mm - x_expected).norm() < 1e-6,
            "d {d}: {:?} vs {x_expected:?}",
            state.position_mm
        );
        assert!(
            (state.force_n - f_expected).norm() < 1e-6,
            "d {d}: {:?} vs {f_expected:?}",
            state.force_n
        );
    }
}

#[test]
fn motion_sticks_beyond_the_rotation_of_aiv_32() {
    let mu: f64 = 0.5;
    let phi_stick = 90.0 - mu.atan().to_degrees(); // eq. AIV.32
    let compliance = Compliance {
        stiffness_n_per_mm: [1.0, 1.0, 1.0],
        frame: Matrix3::identity(),
    };
    let travel = |phi: f64| {
        // Rotated about z so that motion along +x drives into the surface.
        let rot = rotation_xyz_deg([0.0, 0.0, -phi]);
        let mut robot = CompliantRobot::new(surface(&rot, mu), Vec3::zeros());
        let mut at_400 = Vec3::zeros();
        for i in 0..=500 {
            let d = i as f64 * 2.0;
            robot.step(Vec3::new(d, 5.0, 0.0), &compliance);
            if i == 400 {
                at_400 = robot.position_mm();
            }
        }
        (robot.position_mm() - at_400).norm()
    };
    let sliding = travel(phi_stick - 3.0);
    let stuck = travel(phi_stick + 3.0);
    assert!(
        sliding > 10.0,
        "should slide below φ_stick: moved {sliding}"
    );
    assert!(stuck < 1e-6, "should stick beyond φ_stick: moved {stuck}");
}
