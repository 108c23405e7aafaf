//! Contact physics against closed forms: Coulomb friction on a tilted plane
//! (friction angle), sticking below μ, constraint forces normal to the
//! surface (thesis eq. 3.5–3.7), a V-groove (two constraints) and the
//! compliance-control force growth of eq. 3.2.

use nalgebra::Matrix3;
use phd_sim::geometry::rotation_xyz_deg;
use phd_sim::{ConvexPolyhedron, Scene, Vec3};

const R: f64 = 10.0;

/// A big slab whose top face passes through the origin with normal
/// `rotation · z`.
fn slab(rotation: &Matrix3<f64>) -> ConvexPolyhedron {
    ConvexPolyhedron::cuboid(
        Vec3::new(-500.0, -500.0, -50.0),
        Vec3::new(500.0, 500.0, 0.0),
    )
    .expect("slab")
    .transformed(rotation, &Vec3::zeros())
}

fn scene(pieces: Vec<ConvexPolyhedron>, mu: f64) -> Scene {
    Scene {
        pieces,
        sphere_radius_mm: R,
        friction: mu,
    }
}

/// Pushes with a constant world force `f` (hand reference `x + f/k`) for
/// `steps` steps; returns (start, end, last step).
fn push(s: &Scene, x0: Vec3, f: Vec3, k: f64, steps: usize) -> (Vec3, phd_sim::StepResult) {
    let kk = Matrix3::identity() * k;
    let mut x = x0;
    let mut last = s.step(x, x + f / k, &kk);
    for _ in 0..steps {
        last = s.step(x, x + f / k, &kk);
        x = last.position_mm;
    }
    (x, last)
}

#[test]
fn slides_down_a_plane_steeper_than_the_friction_angle() {
    let mu: f64 = 0.4;
    let alpha = 30f64.to_radians(); // tan 30° = 0.577 > μ
    let rot = rotation_xyz_deg([30.0, 0.0, 0.0]);
    let n = rot * Vec3::z();
    let s = scene(vec![slab(&rot)], mu);
    let k = 1.0;
    let weight = 5.0;
    let x0 = n * R;
    let (x, last) = push(&s, x0, Vec3::new(0.0, 0.0, -weight), k, 10);
    // Closed form per step: (F sin α − μ F cos α)/k down the slope.
    let per_step = weight * (alpha.sin() - mu * alpha.cos()) / k;
    let down = (rot * Vec3::y()).normalize() * -1.0;
    let moved = x - x0;
    assert!(
        (moved.dot(&down) - 10.0 * per_step).abs() < 1e-6,
        "{moved:?} vs {}",
        10.0 * per_step
    );
    assert!(moved.dot(&n).abs() < 1e-9, "left the surface");
    // The environment force lies on the friction cone: its angle from the
    // normal is the friction angle atan μ (eq. 3.7: μ = |f_f|/|f_c|).
    let f = last.environment_force_n;
    let angle = (f.dot(&n) / f.norm()).acos();
    assert!(
        (angle - mu.atan()).abs() < 1e-9,
        "angle {angle} vs {}",
        mu.atan()
    );
    // Friction opposes the motion.
    assert!(last.friction_force_n.normalize().dot(&down) < -1.0 + 1e-9);
    assert!((last.contacts[0].normal_force_n - weight * alpha.cos()).abs() < 1e-9);
}

#[test]
fn sticks_on_a_plane_below_the_friction_angle() {
    let mu: f64 = 0.4;
    let alpha_deg = 0.9 * mu.atan().to_degrees();
    let alpha = alpha_deg.to_radians();
    let rot = rotation_xyz_deg([alpha_deg, 0.0, 0.0]);
    let n = rot * Vec3::z();
    let s = scene(vec![slab(&rot)], mu);
    let x0 = n * R;
    let (x, last) = push(&s, x0, Vec3::new(0.0, 0.0, -8.0), 0.5, 20);
    assert!((x - x0).norm() < 1e-9, "crept {:?}", x - x0);
    // Static friction balances the tangential load exactly.
    assert!((last.friction_force_n.norm() - 8.0 * alpha.sin()).abs() < 1e-9);
    assert!((last.contacts[0].normal_force_n - 8.0 * alpha.cos()).abs() < 1e-9);
}

#[test]
fn constraint_force_is_normal_to_the_surface() {
    let rot = rotation_xyz_deg([12.0, -7.0, 25.0]);
    let n = rot * Vec3::z();
    let s = scene(vec![slab(&rot)], 0.0);
    let f = Vec3::new(3.0, -2.0, -6.0);
    let (x, last) = push(&s, n * R, f, 2.0, 1);
    let fe = last.environment_force_n;
    assert!(fe.cross(&n).norm() < 1e-9, "not normal: {fe:?}");
    // Frictionless: the sphere moves by the tangential part of f over k.
    let ft = f - n * f.dot(&n);
    assert!(((x - n * R) * 2.0 - ft).norm() < 1e-9);
    assert!((fe + n * f.dot(&n)).norm() < 1e-9);
}

#[test]
fn v_groove_splits_the_load_and_slides_with_both_frictions() {
    // Two planes at ±40° about the x axis form a groove along x.
    let theta = 40.0f64;
    let left = slab(&rotation_xyz_deg([theta, 0.0, 0.0]));
    let right = slab(&rotation_xyz_deg([-theta, 0.0, 0.0]));
    let mu = 0.3;
    let s = scene(vec![left, right], mu);
    // Sphere resting in the groove: centre at height R / cos θ.
    let x0 = Vec3::new(0.0, 0.0, R / theta.to_radians().cos());
    let fz = 6.0;
    let fx = 4.0;
    let (x, last) = push(&s, x0, Vec3::new(fx, 0.0, -fz), 1.0, 5);
    let each = fz / (2.0 * theta.to_radians().cos());
    assert_eq!(last.contacts.len(), 2);
    for c in &last.contacts {
        assert!((c.normal_force_n - each).abs() < 1e-9, "{c:?}");
    }
    // Per step it slides (fx − μ(λ1+λ2))/k along the groove, staying in it.
    let per_step = fx - mu * 2.0 * each;
    assert!(per_step > 0.0);
    assert!(
        ((x - x0) - Vec3::new(5.0 * per_step, 0.0, 0.0)).norm() < 1e-6,
        "{:?}",
        x - x0
    );
}

#[test]
fn compliance_force_grows_with_surface_rotation_as_eq_3_2() {
    // Reference parallel to the nominal surface at depth y_ref; the surface
    // is rotated by φ about y. Frictionless, isotropic k: the normal force
    // after travelling d is k (r − (r − y_ref) cos φ + d sin φ), which is
    // f_n + k d sin φ to first order (eq. 3.2).
    let phi = 2.0f64;
    let rot = rotation_xyz_deg([0.0, -phi, 0.0]);
    let n = rot * Vec3::z();
    let s = scene(vec![slab(&rot)], 0.0);
    let k = 0.8;
    let y_ref = 5.0;
    let kk = Matrix3::identity() * k;
    let mut x = n * R;
    for i in 0..=100 {
        let d = i as f64 * 2.0;
        let x_ref = Vec3::new(d, 0.0, R - y_ref);
        let res = s.settle(x, x_ref, x_ref, &kk, 0.5);
        x = res.position_mm;
        let p = phi.to_radians();
        let expected = k * (R - (R - y_ref) * p.cos() + d * p.sin());
        let got = res.contacts[0].normal_force_n;
        assert!((got - expected).abs() < 1e-9, "d {d}: {got} vs {expected}");
    }
}

#[test]
fn never_penetrates_while_sliding_over_a_box_edge() {
    let block =
        ConvexPolyhedron::cuboid(Vec3::new(0.0, -50.0, -100.0), Vec3::new(100.0, 50.0, 0.0))
            .expect("block");
    let s = scene(vec![block.clone()], 0.3);
    let kk = Matrix3::identity();
    // Up the side (normal −x), over the edge, along the top.
    let mut x = Vec3::new(-R, 0.0, -40.0);
    let path = [
        Vec3::new(-R, 0.0, -40.0),
        Vec3::new(5.0, 0.0, 10.0),
        Vec3::new(60.0, 0.0, -5.0),
    ];
    let mut min_gap = f64::INFINITY;
    for w in path.windows(2) {
        for i in 0..200 {
            let a = w[0] + (w[1] - w[0]) * (i as f64 / 200.0);
            let b = w[0] + (w[1] - w[0]) * ((i + 1) as f64 / 200.0);
            x = s.settle(x, a, b, &kk, 0.5).position_mm;
            min_gap = min_gap.min(block.closest(&x).distance - R);
        }
    }
    assert!(min_gap > -1e-9, "penetrated by {}", -min_gap);
    assert!(x.x > 20.0 && (x.z - R).abs() < 1e-6, "ended at {x:?}");
}
