//! Configuration and misalignment on synthetic contact data generated here
//! with a known workpiece rotation per demonstration, Coulomb friction,
//! the tool's weight in the reading, and Gaussian noise on position and
//! force. Truth is the generator's rotation, never the analysis's output.

use nalgebra::{Matrix3, Rotation3, Unit, Vector3};
use phd_analysis::contact::{
    analyze_contact_state, Configuration, ContactError, ContactOptions, GravityLoad, StateSamples,
};
use phd_demo::Sample;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

mod support;
use support::angle_deg;

const RATE_HZ: f64 = 37.0; // §3.6
const TOOL_MASS_KG: f64 = 0.25;
const GRAVITY: [f64; 3] = [0.0, 0.0, -9.81];

fn gauss(rng: &mut ChaCha8Rng) -> f64 {
    // Box–Muller
    let u1: f64 = rng.random::<f64>().max(1e-300);
    let u2: f64 = rng.random();
    (-2.0 * u1.ln()).sqrt() * (std::f64::consts::TAU * u2).cos()
}

fn noise3(rng: &mut ChaCha8Rng, sigma: f64) -> Vector3<f64> {
    Vector3::new(gauss(rng), gauss(rng), gauss(rng)) * sigma
}

fn rotation(axis: Vector3<f64>, angle: f64) -> Matrix3<f64> {
    *Rotation3::from_axis_angle(&Unit::new_normalize(axis), angle).matrix()
}

fn perpendicular(v: Vector3<f64>, hint: Vector3<f64>) -> Vector3<f64> {
    (hint - hint.dot(&v) * v).normalize()
}

#[derive(Clone, Copy)]
struct Noise {
    position_mm: f64,
    force_n: f64,
}

/// A demonstration plus the truth it was generated from.
struct Generated {
    demo: Vec<Sample>,
    /// The detectable direction: surface normal (force into it) or edge.
    true_direction: Vector3<f64>,
}

/// Workpiece rotation: a detectable part of `angle` about a random axis
/// perpendicular to `dir`, and an undetectable part about `dir` itself.
fn misalign(rng: &mut ChaCha8Rng, dir: Vector3<f64>, max_deg: f64) -> Matrix3<f64> {
    let helper = perpendicular(dir, Vector3::new(0.3, 0.5, 0.8));
    let other = dir.cross(&helper);
    let a = rng.random_range(0.0..std::f64::consts::TAU);
    let axis = helper * a.cos() + other * a.sin();
    let angle = rng.random_range(0.1..max_deg).to_radians();
    let undetectable = rng.random_range(-4.0f64..4.0).to_radians();
    rotation(axis, angle) * rotation(dir, undetectable)
}

/// Samples a path `p(s)` (s = arc length) at 37 Hz with a varying speed,
/// and a force for each sample from `force(s, v̂)`.
fn sample_path(
    rng: &mut ChaCha8Rng,
    length_mm: f64,
    path: impl Fn(f64) -> Vector3<f64>,
    force: impl Fn(f64, Vector3<f64>) -> Vector3<f64>,
    noise: Noise,
) -> Vec<Sample> {
    let speed = rng.random_range(15.0..25.0);
    let wobble = rng.random_range(0.5..1.5);
    let weight = TOOL_MASS_KG * Vector3::from(GRAVITY);
    let mut out = Vec::new();
    let (mut t, mut s) = (0.0, 0.0);
    while s <= length_mm {
        let p = path(s);
        let v_hat = (path(s + 0.5) - path((s - 0.5).max(0.0))).normalize();
        // The sensor reads the contact force minus the tool's weight.
        let reading = force(s, v_hat) - weight + noise3(rng, noise.force_n);
        out.push(Sample {
            t_s: t,
            position_mm: (p + noise3(rng, noise.position_mm)).into(),
            force_n: reading.into(),
            grip_closed: true,
        });
        t += 1.0 / RATE_HZ;
        s += speed * (1.0 + 0.3 * (wobble * t).sin()) / RATE_HZ;
    }
    out
}

/// One surface: force into the surface along `normal`, paths that curve on
/// it (so v̂ varies), friction μ along the motion.
fn one_surface_demo(
    rng: &mut ChaCha8Rng,
    normal0: Vector3<f64>,
    mu: f64,
    noise: Noise,
    straight: bool,
) -> Generated {
    let r = misalign(rng, normal0, 1.5);
    let n = r * normal0;
    let e1 = r * perpendicular(normal0, Vector3::new(0.4, 1.0, 0.0));
    let e2 = n.cross(&e1);
    let start = Vector3::new(
        rng.random_range(-20.0..20.0),
        rng.random_range(-40.0..40.0),
        rng.random_range(-8.0..8.0),
    );
    let length = rng.random_range(150.0..190.0);
    let (amp, waves) = if straight {
        (0.0, 1.0)
    } else {
        (rng.random_range(8.0..20.0), rng.random_range(1.0..1.5))
    };
    let heading = rng.random_range(-0.2..0.2f64);
    let path = move |s: f64| {
        // Arc length ≈ s for these gentle curves; exactness is not needed.
        let lateral = amp * (std::f64::consts::PI * waves * s / length).sin();
        start + e1 * (s * heading.cos()) + e2 * (s * heading.sin() + lateral)
    };
    let phase = rng.random_range(0.0..6.0);
    let force = move |s: f64, v_hat: Vector3<f64>| {
        let load = 6.0 + 3.0 * (s / 25.0 + phase).sin();
        n * load + v_hat * (mu * load)
    };
    Generated {
        demo: sample_path(rng, length, path, force, noise),
        true_direction: n,
    }
}

/// Two surfaces: straight motion along the edge, force direction swinging
/// inside the wedge (so f̂_c varies), friction along the motion.
fn two_surface_demo(
    rng: &mut ChaCha8Rng,
    edge0: Vector3<f64>,
    push0: Vector3<f64>,
    mu: f64,
    noise: Noise,
) -> Generated {
    let r = misalign(rng, edge0, 1.5);
    let v = r * edge0;
    let y = r * perpendicular(edge0, push0);
    let z = v.cross(&y);
    let start = Vector3::new(
        rng.random_range(-20.0..20.0),
        rng.random_range(-40.0..40.0),
        rng.random_range(-8.0..8.0),
    );
    let length = rng.random_range(90.0..130.0);
    let path = move |s: f64| start + v * s;
    let phase = rng.random_range(0.0..std::f64::consts::TAU);
    let (offset, swing, rate) = (
        rng.random_range(-5.0..5.0f64).to_radians(),
        14f64.to_radians(),
        rng.random_range(15.0..30.0),
    );
    let force = move |s: f64, v_hat: Vector3<f64>| {
        let theta = offset + swing * (s / rate + phase).sin();
        let load = 7.0 + 2.0 * (s / 30.0).cos();
        (y * theta.cos() + z * theta.sin()) * load + v_hat * (mu * load)
    };
    Generated {
        demo: sample_path(rng, length, path, force, noise),
        true_direction: v,
    }
}

fn options(noise: Noise) -> ContactOptions {
    let mut o = ContactOptions {
        gravity: GravityLoad {
            tool_mass_kg: TOOL_MASS_KG,
            gravity_m_per_s2: GRAVITY,
        },
        ..ContactOptions::default()
    };
    o.configuration.position_noise_sigma_mm = noise.position_mm;
    o
}

/// The largest error over demonstrations of (a) the detected direction
/// against the true one and (b) the detected φ_i against the angle between
/// the true direction and the mean of the true directions (eq. 3.9/3.10
/// applied to the truth).
fn misalignment_errors(generated: &[Generated], detected: &[(Vector3<f64>, f64)]) -> (f64, f64) {
    let true_nominal = generated
        .iter()
        .map(|g| g.true_direction)
        .sum::<Vector3<f64>>()
        .normalize();
    let mut worst = (0.0f64, 0.0f64);
    for (g, (dir, phi)) in generated.iter().zip(detected) {
        worst.0 = worst.0.max(angle_deg(dir, &g.true_direction));
        worst.1 = worst
            .1
            .max((phi.to_degrees() - angle_deg(&true_nominal, &g.true_direction)).abs());
    }
    worst
}

fn states(generated: &[Generated]) -> Vec<StateSamples<'_>> {
    generated
        .iter()
        .map(|g| StateSamples {
            demo: "synthetic",
            samples: &g.demo,
        })
        .collect()
}

#[test]
fn one_surface_is_recognised_and_its_misalignment_detected_within_0_2_deg() {
    // σ_n = 1.0 mm of §4.4 and a 0.05 N force sensor. The normal's error
    // is set by the force noise over ~300 samples and by v̂ (eq. 3.5):
    // measured over these 50 demonstrations, worst 0.18° (rms 0.10°); with
    // 0.1 N of force noise 0.21° (0.11°), with 0.2 N 0.34° (0.17°).
    let noise = Noise {
        position_mm: 1.0,
        force_n: 0.05,
    };

    let normal0 = Vector3::new(0.01, -0.03, -1.0).normalize(); // state 5
    let mu = 0.5;
    let mut worst = (0.0f64, 0.0f64);
    for seed in 0..5u64 {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let generated: Vec<Generated> = (0..10)
            .map(|_| one_surface_demo(&mut rng, normal0, mu, noise, false))
            .collect();
        let a = analyze_contact_state(&states(&generated), &options(noise)).expect("analysable");
        assert_eq!(
            a.configuration,
            Configuration::OneSurface,
            "seed {seed}: {:?}",
            a.tests
        );
        let view = a.one_surface.as_ref().expect("one-surface view");
        let detected: Vec<(Vector3<f64>, f64)> = view
            .misalignments
            .iter()
            .map(|m| (m.detected, m.angle_rad))
            .collect();
        let e = misalignment_errors(&generated, &detected);
        worst = (worst.0.max(e.0), worst.1.max(e.1));
        assert!(
            angle_deg(&view.nominal_normal, &normal0) < 1.5,
            "nominal normal"
        );
        // μ_max and f_max from the generator: μ = 0.5, loads up to 9 N.
        let mu_found = a.mu.expect("sliding under load");
        assert!((mu_found - mu).abs() < 0.1, "seed {seed}: μ {mu_found}");
        assert!(
            (a.f_max_n - 9.0).abs() < 1.0,
            "seed {seed}: f_max {}",
            a.f_max_n
        );
        // Paths on the detected surface stay on it (eq. 3.15): y' is noise.
        let rms: Vec<f64> = view.paths.iter().map(|p| p.off_surface_rms_mm).collect();
        assert!(rms.iter().all(|r| *r < 2.0 * noise.position_mm), "{rms:?}");
        assert!(view.d_mm > 140.0 && view.d_mm < 200.0, "d {}", view.d_mm);
        let c = a.compliance.as_ref().expect("compliance");
        assert!(c.bounds.x.at_least.is_some() && c.bounds.y.at_most.is_some());
    }
    eprintln!(
        "one surface: worst direction error {:.3}°, worst φ_i error {:.3}°",
        worst.0, worst.1
    );
    assert!(worst.0 < 0.2 && worst.1 < 0.2, "{worst:?}");
}

#[test]
fn two_surfaces_are_recognised_and_the_edge_misalignment_detected_within_0_2_deg() {
    // Line fits resolve the edge direction to about σ √(12/K) / L: 1 mm of
    // noise over ~110 mm gives 0.1° (1σ), so 0.2° needs σ ≤ 0.5 mm here.
    let noise = Noise {
        position_mm: 0.5,
        force_n: 0.2,
    };
    let edge0 = Vector3::new(0.03, 0.99, 0.08).normalize(); // state 4
    let push0 = Vector3::new(0.0, -0.6, -0.8);
    let mut worst = (0.0f64, 0.0f64);
    for seed in 10..15u64 {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let generated: Vec<Generated> = (0..10)
            .map(|_| two_surface_demo(&mut rng, edge0, push0, 0.3, noise))
            .collect();
        let a = analyze_contact_state(&states(&generated), &options(noise)).expect("analysable");
        assert_eq!(
            a.configuration,
            Configuration::TwoSurfaces,
            "seed {seed}: {:?}",
            a.tests
        );
        let view = a.two_surfaces.as_ref().expect("two-surface view");
        let detected: Vec<(Vector3<f64>, f64)> = view
            .misalignments
            .iter()
            .map(|m| (m.detected, m.angle_rad))
            .collect();
        let e = misalignment_errors(&generated, &detected);
        worst = (worst.0.max(e.0), worst.1.max(e.1));
        // F_A: the force swings ±14° about per-demo offsets within ±5°, so
        // every bin spans at least the common ±9°: θ_b is about 9–14°.
        let band = &view.force_band;
        assert!(
            band.buffer_angle_rad.to_degrees() > 6.0 && band.buffer_angle_rad.to_degrees() < 16.0,
            "θ_b {}",
            band.buffer_angle_rad.to_degrees()
        );
        let c = a.compliance.as_ref().expect("compliance");
        assert!(c.bounds.y.at_most.is_some() && c.bounds.x.at_least.is_none());
        // The generator pushes about push0 made perpendicular to the edge.
        let push_perp = perpendicular(edge0, push0);
        assert!(
            angle_deg(&c.nominal_force_direction, &push_perp) < 6.0,
            "nominal force direction"
        );
    }
    eprintln!(
        "two surfaces: worst direction error {:.3}°, worst φ_i error {:.3}°",
        worst.0, worst.1
    );
    assert!(worst.0 < 0.2 && worst.1 < 0.2, "{worst:?}");
}

#[test]
fn straight_motion_with_a_constant_force_is_ambiguous() {
    let noise = Noise {
        position_mm: 0.5,
        force_n: 0.2,
    };
    let normal0 = Vector3::new(0.0, -0.6, -0.8);
    let mut rng = ChaCha8Rng::seed_from_u64(77);
    let generated: Vec<Generated> = (0..8)
        .map(|_| one_surface_demo(&mut rng, normal0, 0.3, noise, true))
        .collect();
    let a = analyze_contact_state(&states(&generated), &options(noise)).expect("analysable");
    assert_eq!(a.configuration, Configuration::Ambiguous, "{:?}", a.tests);
    assert!(a.one_surface.is_some() && a.two_surfaces.is_some());
    let c = a.compliance.as_ref().expect("compliance");
    assert_eq!(
        c.bounds.first_stage_mm,
        Some(15.0),
        "two-stage controller, eq. 3.36"
    );
}

#[test]
fn free_motion_has_no_constraint() {
    let noise = Noise {
        position_mm: 1.0,
        force_n: 0.2,
    };
    let mut rng = ChaCha8Rng::seed_from_u64(5);
    let generated: Vec<Generated> = (0..5)
        .map(|_| {
            let start = Vector3::new(0.0, 0.0, 300.0);
            let dir = Vector3::new(0.5, 0.3, -0.8).normalize();
            let curve = rng.random_range(5.0..20.0);
            let path =
                move |s: f64| start + dir * s + Vector3::new(0.0, curve * (s / 40.0).sin(), 0.0);
            Generated {
                demo: sample_path(&mut rng, 120.0, path, |_, _| Vector3::zeros(), noise),
                true_direction: dir,
            }
        })
        .collect();
    let a = analyze_contact_state(&states(&generated), &options(noise)).expect("analysable");
    assert_eq!(a.configuration, Configuration::Free);
    assert!(a.compliance.is_none());
}

#[test]
fn a_state_holding_a_transition_is_rejected() {
    // Curved motion *and* a force that turns through 60°: neither constant.
    let noise = Noise {
        position_mm: 0.5,
        force_n: 0.2,
    };
    let mut rng = ChaCha8Rng::seed_from_u64(9);
    let generated: Vec<Generated> = (0..4)
        .map(|_| {
            let path = |s: f64| Vector3::new(s, 20.0 * (s / 30.0).sin(), 0.0);
            let force = |s: f64, _v: Vector3<f64>| {
                let a = (s / 150.0) * 60f64.to_radians();
                Vector3::new(0.0, -a.sin(), -a.cos()) * 6.0
            };
            Generated {
                demo: sample_path(&mut rng, 150.0, path, force, noise),
                true_direction: Vector3::z(),
            }
        })
        .collect();
    let err = analyze_contact_state(&states(&generated), &options(noise))
        .expect_err("not one contact state");
    assert!(matches!(err, ContactError::Configuration(_)), "{err:?}");
    assert!(err.to_string().contains("neither"), "{err}");
}
