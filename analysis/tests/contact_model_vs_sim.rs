//! App. IV closed forms (controller_model) against the simulator's contact
//! physics (phd-sim: a sphere held by the compliant robot, settling
//! quasi-statically against convex pieces with Coulomb friction) on the
//! same configuration: a plane, or a V-groove whose two faces span the
//! nominal force plane, rotated by R about the first contact.

use nalgebra::{Matrix3, Rotation3, Vector3};
use phd_analysis::contact::controller_model::{
    frictionless, with_friction, Constraints, FrictionResponse,
};
use phd_sim::robot::{Compliance, CompliantRobot};
use phd_sim::{ConvexPolyhedron, Scene};

const RADIUS_MM: f64 = 10.0;

/// A slab occupying {p : n·p ∈ [r, r + 100]} around the origin, with
/// n = tilt · e_y, then rotated by the misalignment R about the origin.
fn slab(tilt: &Matrix3<f64>, r: &Matrix3<f64>) -> ConvexPolyhedron {
    let cuboid = ConvexPolyhedron::cuboid(
        Vector3::new(-600.0, RADIUS_MM, -600.0),
        Vector3::new(600.0, RADIUS_MM + 100.0, 600.0),
    )
    .expect("a cuboid");
    cuboid.transformed(&(r * tilt), &Vector3::zeros())
}

/// Position, robot force and the sum of the contact normal forces Σλ_j.
fn simulate(
    m: Constraints,
    k: [f64; 3],
    r: &Matrix3<f64>,
    d: f64,
    f_n: f64,
    mu: f64,
) -> (Vector3<f64>, Vector3<f64>, f64) {
    let pieces = match m {
        Constraints::One => vec![slab(&Matrix3::identity(), r)],
        // Faces at ±45° about x: their normals span the y–z plane (AIV.7).
        Constraints::Two => [45f64, -45.0]
            .iter()
            .map(|a| {
                slab(
                    Rotation3::from_axis_angle(&Vector3::x_axis(), a.to_radians()).matrix(),
                    r,
                )
            })
            .collect(),
    };
    let scene = Scene {
        pieces,
        sphere_radius_mm: RADIUS_MM,
        friction: mu,
    };
    let mut robot = CompliantRobot::new(scene, Vector3::zeros());
    let compliance = Compliance {
        stiffness_n_per_mm: k,
        frame: Matrix3::identity(),
    };
    // AIV.2: x_ref = K⁻¹ f_cⁿ + xⁿ(d), the reference pressed in, then run.
    let pressed = Vector3::new(0.0, f_n / k[1], 0.0);
    robot.step(pressed, &compliance);
    let state = robot.step(pressed + Vector3::new(d, 0.0, 0.0), &compliance);
    let normal_sum = state.contacts.iter().map(|c| c.normal_force_n).sum();
    (state.position_mm, state.force_n, normal_sum)
}

fn rotation(axis: Vector3<f64>, deg: f64) -> Matrix3<f64> {
    *Rotation3::from_axis_angle(&nalgebra::Unit::new_normalize(axis), deg.to_radians()).matrix()
}

fn rel(a: &Vector3<f64>, b: &Vector3<f64>) -> f64 {
    (a - b).norm() / b.norm()
}

#[test]
fn frictionless_closed_forms_match_the_simulator_within_1_percent() {
    let k = [0.9, 1.2, 0.8];
    let (d, f_n) = (120.0, 6.0);
    let rotations = [
        rotation(Vector3::x(), 2.0),
        rotation(Vector3::z(), -3.0),
        // About y the edge's force turns towards one face (eq. 3.30); past
        // θ_b = 45° the sim lifts off that face while the bilateral model
        // does not, so the angle stays inside: k_z φ d = 1.7 N of 6 N.
        rotation(Vector3::y(), 1.0),
        rotation(Vector3::new(1.0, 0.5, -0.7), 2.5),
    ];
    for m in [Constraints::One, Constraints::Two] {
        for r in &rotations {
            let model = frictionless(m, &Matrix3::from_diagonal(&Vector3::from(k)), r, d, f_n)
                .expect("invertible");
            let (x, f, _) = simulate(m, k, r, d, f_n, 0.0);
            let (ex, ef) = (
                rel(&model.position_mm, &x),
                rel(&model.constraint_force_n, &f),
            );
            eprintln!(
                "{m:?}: position {:.3} %, force {:.3} %",
                100.0 * ex,
                100.0 * ef
            );
            assert!(
                ex < 0.01,
                "{m:?} position: model {:?} sim {x:?}",
                model.position_mm
            );
            assert!(
                ef < 0.01,
                "{m:?} force: model {:?} sim {f:?}",
                model.constraint_force_n
            );
        }
    }
}

#[test]
fn friction_model_matches_the_simulator_on_a_plane_and_underestimates_edge_friction() {
    let k = [1.0, 1.2, 0.9];
    let (d, f_n, mu) = (120.0, 6.0, 0.4);
    for (m, r) in [
        (Constraints::One, rotation(Vector3::z(), -3.0)),
        (Constraints::One, rotation(Vector3::y(), 3.0)),
        (Constraints::Two, rotation(Vector3::y(), 2.0)),
    ] {
        let Some(FrictionResponse::Sliding(model)) = with_friction(
            m,
            &Matrix3::from_diagonal(&Vector3::from(k)),
            &r,
            d,
            f_n,
            mu,
        ) else {
            panic!("{m:?}: expected sliding");
        };
        let (x, f, normal_sum) = simulate(m, k, &r, d, f_n, mu);
        let total = model.constraint_force_n + model.friction_force_n;
        let (ex, ef) = (rel(&model.position_mm, &x), rel(&total, &f));
        eprintln!(
            "{m:?} with friction: position {:.3} %, force {:.3} %",
            100.0 * ex,
            100.0 * ef
        );
        assert!(ex < 0.01, "{m:?}: model {:?} sim {x:?}", model.position_mm);
        match m {
            Constraints::One => assert!(ef < 0.01, "{m:?}: model {total:?} sim {f:?}"),
            // AIV.22/AIV.33 take the friction as μ|f_c|. In an edge each
            // face rubs with μλ_j, so the friction is μΣλ_j, larger than
            // μ|Σλ_j n_j|: here by ~20 %. The simulator is the physics.
            Constraints::Two => {
                let motion = r * Vector3::x();
                let sim_friction = f.dot(&motion).abs();
                assert!(
                    (sim_friction - mu * normal_sum).abs() < 0.01 * mu * normal_sum,
                    "sim friction {sim_friction} vs μΣλ {}",
                    mu * normal_sum
                );
                assert!(
                    model.friction_force_n.norm() < 0.9 * sim_friction,
                    "μ|f_c| underestimates the edge friction"
                );
            }
        }
    }
}
