//! The friction lag of a sliding part against a wall it meets (eq. 3.7).

use super::*;

/// A floor (top z = 0) and a wall whose face is x = 50, sphere radius 10.
fn floor_and_wall(mu: f64) -> Scene {
    let floor = ConvexPolyhedron::cuboid(
        Vec3::new(-500.0, -500.0, -50.0),
        Vec3::new(500.0, 500.0, 0.0),
    )
    .expect("floor");
    let wall = ConvexPolyhedron::cuboid(
        Vec3::new(50.0, -500.0, -50.0),
        Vec3::new(100.0, 500.0, 100.0),
    )
    .expect("wall");
    Scene {
        pieces: vec![floor, wall],
        sphere_radius_mm: 10.0,
        friction: mu,
    }
}

#[test]
fn a_part_sliding_into_a_wall_keeps_its_friction_lag_until_it_touches() {
    // Pressed down with 6 N and dragged along +x by a 1 N/mm spring,
    // the sphere slides a lag of μ·6/k = 2.4 mm behind the hand (eq.
    // 3.7), so it meets the wall (centre at x = 40) only when the hand
    // is at 42.4 mm, and the force along x never drops below μ·6 N.
    let (mu, k, press) = (0.4, 1.0, 6.0);
    let scene = floor_and_wall(mu);
    let kk = Matrix3::identity() * k;
    let lag = mu * press / k;
    let wall_x = 40.0;
    let mut x = Vec3::new(0.0, 0.0, 10.0);
    let mut hand = Vec3::new(0.0, 0.0, 10.0 - press / k);
    let mut touched_at = None;
    while hand.x < 50.0 {
        let next = hand + Vec3::new(0.5, 0.0, 0.0);
        let r = scene.settle(x, hand, next, &kk, 0.5);
        assert!(
            (r.position_mm.x - x.x) <= 0.5 + 1e-9,
            "the sphere moved {} mm in a 0.5 mm step",
            r.position_mm.x - x.x
        );
        x = r.position_mm;
        hand = next;
        let f_x = -r.environment_force_n.x;
        if hand.x > lag + 1.0 {
            assert!(f_x >= mu * press - 1e-6, "hand {}: force {f_x} N", hand.x);
        }
        let on_wall = r.contacts.iter().any(|c| c.piece == 1);
        if on_wall && touched_at.is_none() {
            touched_at = Some(hand.x);
        }
        if !on_wall && hand.x > lag + 1.0 {
            assert!(
                (x.x - (hand.x - lag)).abs() < 1e-6,
                "lag at hand {}",
                hand.x
            );
        }
    }
    let touched = touched_at.expect("reaches the wall");
    assert!(
        (wall_x + lag - 1e-6..wall_x + lag + 0.5 + 1e-6).contains(&touched),
        "touched with the hand at {touched}, expected {}",
        wall_x + lag
    );
    // Pressed on past the touch: the force along x is k (h − x).
    assert!((x.x - wall_x).abs() < 1e-6);
}
