//! The contact step as `phd sim` runs it (warm-started active sets, cached
//! factorisations, no allocation) against independent truth: the
//! reference step in tests/support/reference.rs (every active set of every
//! step enumerated, friction by bisection, normal forces by SVD) on random
//! pushes and slides through every built-in world, each step from the same
//! state; a fresh solver against the carried one (the warm start must give
//! what the full search gives); and a brute-force minimum of the spring
//! energy in a corner of three boxes.

mod support;

use nalgebra::Matrix3;
use phd_sim::geometry::rotation_xyz_deg;
use phd_sim::{
    stiffness_in_frame, ConvexPolyhedron, MisalignmentRange, Scene, Solver, Vec3, World,
};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use support::reference::{RefResult, Reference};

fn random_stiffness(rng: &mut ChaCha8Rng) -> Matrix3<f64> {
    let k = [(); 3].map(|_| rng.random_range(0.3..4.0));
    let angles = [(); 3].map(|_| rng.random_range(-180.0..180.0));
    stiffness_in_frame(k, &rotation_xyz_deg(angles))
}

/// A point near a random vertex of a random piece: the reference pushes
/// into surfaces, along edges and into corners.
fn near_a_vertex(scene: &Scene, rng: &mut ChaCha8Rng) -> Vec3 {
    let piece = &scene.pieces[rng.random_range(0..scene.pieces.len())];
    let v = piece.vertices[rng.random_range(0..piece.vertices.len())];
    v + Vec3::from([(); 3].map(|_| rng.random_range(-25.0..25.0)))
}

#[derive(Debug, Default)]
struct Tally {
    steps: usize,
    in_contact: usize,
    two_or_more: usize,
    max_dx_mm: f64,
    /// Relative to the force (or 1 N if less).
    max_df_rel: f64,
}

fn compare_in(world: &World, seed: u64, tally: &mut Tally) {
    let scene = world.scene(&MisalignmentRange::of_world(world).draw(seed));
    let reference = Reference(&scene);
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut solver = Solver::default();
    let mut x = Vec3::from(world.spec.task.start);
    let mut hand = x;
    for _ in 0..12 {
        let k = random_stiffness(&mut rng);
        let target = near_a_vertex(&scene, &mut rng);
        let steps = ((target - hand).norm() / 0.2).ceil() as usize;
        let from_hand = hand;
        for i in 1..=steps {
            let to = from_hand + (target - from_hand) * (i as f64 / steps as f64);
            let ours = scene.settle_with(&mut solver, x, hand, to, &k, 0.5);
            let fresh = scene.settle(x, hand, to, &k, 0.5);
            assert_eq!(
                ours, fresh,
                "{} seed {seed}: warm start differs",
                world.spec.name
            );
            let truth = reference.settle(x, hand, to, &k, 0.5);
            check_close(&RefResult::of(&ours), &truth, tally);
            x = ours.position_mm;
            hand = to;
        }
    }
}

fn check_close(ours: &RefResult, truth: &RefResult, tally: &mut Tally) {
    let dx = (ours.position_mm - truth.position_mm).norm();
    let df = ((ours.environment_force_n - truth.environment_force_n).norm()
        + (ours.friction_force_n - truth.friction_force_n).norm())
        / truth.environment_force_n.norm().max(1.0);
    // Pieces touching at the same distance to rounding may come in
    // either order: compare the contacts by piece.
    let sorted = |r: &RefResult| {
        let mut c = r.contacts.clone();
        c.sort_by_key(|c| c.piece);
        c
    };
    let (a, b) = (sorted(ours), sorted(truth));
    let pieces = |c: &[phd_sim::Contact]| c.iter().map(|c| c.piece).collect::<Vec<_>>();
    assert_eq!(pieces(&a), pieces(&b), "contacts of {ours:?} vs {truth:?}");
    for (a, b) in a.iter().zip(&b) {
        let tol = 1e-10 * b.normal_force_n.max(1.0);
        assert!(
            (a.normal_force_n - b.normal_force_n).abs() < tol,
            "{a:?} vs {b:?}"
        );
        assert!((a.normal - b.normal).norm() < 1e-10, "{a:?} vs {b:?}");
    }
    tally.steps += 1;
    tally.in_contact += usize::from(!truth.contacts.is_empty());
    tally.two_or_more += usize::from(truth.contacts.len() >= 2);
    tally.max_dx_mm = tally.max_dx_mm.max(dx);
    tally.max_df_rel = tally.max_df_rel.max(df);
}

#[test]
fn the_step_matches_the_reference_step_in_every_builtin_world() {
    for (name, _) in phd_sim::worlds::BUILTIN {
        let world = phd_sim::worlds::builtin(name).expect("built-in world");
        let mut tally = Tally::default();
        for seed in 1000..1002 {
            compare_in(&world, seed, &mut tally);
        }
        eprintln!("{name}: {tally:?}");
        assert!(
            tally.in_contact * 4 > tally.steps,
            "{name}: too little contact: {tally:?}"
        );
        // The obstacle worlds' pieces stand apart: no two at once there.
        if ["corner", "lid_on_box"].contains(&name) {
            assert!(
                tally.two_or_more > 50,
                "{name}: too few edges and corners: {tally:?}"
            );
        }
        assert!(tally.max_dx_mm < 1e-9, "{name}: {tally:?}");
        assert!(tally.max_df_rel < 1e-10, "{name}: {tally:?}");
    }
}

#[test]
fn an_unchanged_contact_state_reuses_its_active_set_and_factorisations() {
    let floor = ConvexPolyhedron::cuboid(
        Vec3::new(-500.0, -500.0, -50.0),
        Vec3::new(500.0, 500.0, 0.0),
    )
    .expect("floor");
    let scene = Scene {
        pieces: vec![floor],
        sphere_radius_mm: 10.0,
        friction: 0.4,
    };
    let k = stiffness_in_frame([1.0, 2.0, 0.5], &rotation_xyz_deg([10.0, -20.0, 30.0]));
    let mut solver = Solver::default();
    let mut x = Vec3::new(0.0, 0.0, 10.0);
    let mut hand = Vec3::new(0.0, 0.0, 4.0);
    for i in 1..=1000 {
        let to = Vec3::new(0.1 * i as f64, 0.03 * i as f64, 4.0);
        x = scene
            .settle_with(&mut solver, x, hand, to, &k, 0.5)
            .position_mm;
        hand = to;
    }
    let counts = solver.counts();
    assert!(counts.factorisations <= 2, "{counts:?}");
    assert!(counts.enumerations <= 2, "{counts:?}");
    assert!(counts.warm_starts >= 1990, "{counts:?}");
    assert!((x.z - 10.0).abs() < 1e-9 && x.x > 50.0, "slid to {x:?}");
}

/// Spring energy `½(x − x_ref)ᵀK(x − x_ref)`.
fn energy(k: &Matrix3<f64>, x: &Vec3, x_ref: &Vec3) -> f64 {
    0.5 * (x - x_ref).dot(&(k * (x - x_ref)))
}

/// The least energy over the points free of the corner's boxes, by grids
/// of 15³ points (±21 mm, then shrinking) around the best one so far: the
/// problem is convex, so a point that is not the minimum has a free point
/// of lower energy near it.
fn brute_force_minimum(scene: &Scene, k: &Matrix3<f64>, x_ref: &Vec3, start: Vec3) -> f64 {
    let free = |x: &Vec3| {
        scene
            .pieces
            .iter()
            .all(|p| p.closest(x).distance >= scene.sphere_radius_mm)
    };
    let (mut best, mut best_e) = (start, energy(k, &start, x_ref));
    let mut spacing = 3.0;
    for _ in 0..14 {
        let centre = best;
        for i in -7..=7 {
            for j in -7..=7 {
                for l in -7..=7 {
                    let p = centre + Vec3::new(i as f64, j as f64, l as f64) * spacing;
                    let e = energy(k, &p, x_ref);
                    if e < best_e && free(&p) {
                        (best, best_e) = (p, e);
                    }
                }
            }
        }
        spacing *= 0.3;
    }
    best_e
}

#[test]
fn frictionless_settling_in_a_corner_reaches_the_brute_force_minimum() {
    // A floor and two walls meeting in a corner at the origin: the free
    // set of the sphere centre there is exactly the intersection of the
    // faces' half-spaces.
    let cube = |min: [f64; 3], max: [f64; 3]| {
        ConvexPolyhedron::cuboid(Vec3::from(min), Vec3::from(max)).expect("box")
    };
    let scene = Scene {
        pieces: vec![
            cube([-200.0, -200.0, -40.0], [40.0, 40.0, 0.0]),
            cube([0.0, -200.0, -40.0], [40.0, 40.0, 100.0]),
            cube([-200.0, 0.0, -40.0], [40.0, 40.0, 100.0]),
        ],
        sphere_radius_mm: 10.0,
        friction: 0.0,
    };
    let mut rng = ChaCha8Rng::seed_from_u64(1200);
    for _ in 0..20 {
        let k = random_stiffness(&mut rng);
        let start = Vec3::new(-30.0, -30.0, 30.0);
        let x_ref = Vec3::from([(); 3].map(|_| rng.random_range(-15.0..5.0)));
        let ours = scene.settle(start, start, x_ref, &k, 0.5);
        let e = energy(&k, &ours.position_mm, &x_ref);
        let brute = brute_force_minimum(&scene, &k, &x_ref, ours.position_mm);
        assert!(brute >= e - 1e-7, "a free point below ours: {brute} < {e}");
        let depth = scene
            .pieces
            .iter()
            .map(|p| scene.sphere_radius_mm - p.closest(&ours.position_mm).distance)
            .fold(f64::NEG_INFINITY, f64::max);
        assert!(depth < 1e-9, "penetrates by {depth} mm");
        assert!(!ours.contacts.is_empty(), "x_ref {x_ref:?} should press");
    }
}
