//! Detected misalignment and constraint configuration of corner's contact
//! states (thesis §3.4.2–3.4.5) against the simulator's sidecar truth, with
//! the states cut by `GroundTruth.labels`.
//!
//! The truth is rebuilt from the sidecar's numbers alone, by the convention
//! demo/src/truth.rs states (R = Rz·Ry·Rx about the workpiece origin, after
//! the world's nominal pose Rz(−1.7°)), with nalgebra's Euler angles, not
//! with the simulator's code. Per demonstration the detected φ_i (eq. 3.12 /
//! 3.17) is compared with the true angle between that demonstration's true
//! normal or edge direction and the mean of the true ones (eq. 3.9/3.10
//! applied to the truth).
//!
//! The position noise (σ = 0.8 mm, 37 Hz) limits an edge direction fitted
//! to K positions to σ/√Σ(s_k − s̄)² per axis (the Cramér–Rao bound of a
//! line fit); on the 32 mm wall edge (state 3) that is ≈ 0.5°, so the 0.2°
//! goal is out of reach there for any estimator on these data. The tests
//! compare every state with that limit as well as with 0.2°.

use nalgebra::{Rotation3, Vector3};
use phd_analysis::contact::{
    analyze_contact_state, Configuration, ContactAnalysis, ContactOptions, GravityLoad,
    StateSamples,
};
use phd_demo::{Demonstration, GroundTruth, Sample};
use phd_sim::{demonstrate, worlds};

mod support;
use support::{angle_deg, quantile, state};

/// Corner's states: label, true direction in the workpiece frame, and
/// whether it is an edge (compared by v̂) or a surface (by f̂_c, which
/// pushes against the outward normal). State 1, the ramp walked straight,
/// may read as ambiguous.
const STATES: [(u8, [f64; 3], bool); 5] = [
    (1, [0.0, -0.6, -0.8], false),
    (2, [1.0, 0.0, 0.0], true),
    (3, [0.0, 1.0, 0.0], true),
    (4, [0.0, 0.0, -1.0], false),
    (5, [1.0, 0.0, 0.0], true),
];

/// The world's nominal workpiece rotation (corner.toml `[workpiece.pose]`).
const NOMINAL_YAW_DEG: f64 = -1.7;
const NOISE_MM: f64 = 0.8;

/// World-from-workpiece rotation of one demonstration from its sidecar.
fn true_rotation(t: &GroundTruth) -> Rotation3<f64> {
    let [rx, ry, rz] = t.misalignment.rotation_deg.map(f64::to_radians);
    // from_euler_angles(roll, pitch, yaw) = Rz(yaw)·Ry(pitch)·Rx(roll).
    Rotation3::from_euler_angles(rx, ry, rz)
        * Rotation3::from_euler_angles(0.0, 0.0, NOMINAL_YAW_DEG.to_radians())
}

/// The samples of a state's label that touch exactly two faces: the edge
/// as such. After a touch the simulated hand presses on for its reaction
/// time and can slide the part a little off one face (real for μ = 0.45),
/// and a state's last samples can touch the next face too.
fn on_edge(demo: &Demonstration, truth: &GroundTruth, label: u8) -> Vec<Sample> {
    (0..truth.labels.len())
        .filter(|&i| truth.labels[i] == label && truth.contact_count.get(i) == Some(&2))
        .map(|i| demo.samples[i])
        .collect()
}

/// One demonstration in one state.
struct DemoResult {
    label: u8,
    /// |detected φ_i − true φ_i|, degrees.
    phi_error_deg: f64,
    /// Angle between the detected and the true direction, degrees.
    direction_error_deg: f64,
    /// The line-fit noise limit σ/√Σ(s − s̄)² of an edge, degrees.
    edge_limit_deg: Option<f64>,
}

#[derive(Default)]
struct Sweep {
    subtasks: usize,
    right: usize,
    wrong: Vec<String>,
    demos: Vec<DemoResult>,
}

fn configuration_right(edge: bool, label: u8, c: Configuration) -> bool {
    match (edge, c) {
        (true, Configuration::TwoSurfaces) | (false, Configuration::OneSurface) => true,
        (false, Configuration::Ambiguous) => label == 1,
        _ => false,
    }
}

fn record(
    sweep: &mut Sweep,
    seed: u64,
    label: u8,
    edge: bool,
    a: &ContactAnalysis,
    truth: &[(&Demonstration, &GroundTruth)],
    dir_wp: Vector3<f64>,
) {
    sweep.subtasks += 1;
    if configuration_right(edge, label, a.configuration) {
        sweep.right += 1;
    } else {
        sweep
            .wrong
            .push(format!("seed {seed} state {label}: {:?}", a.configuration));
    }
    let misalignments = if edge {
        a.two_surfaces.as_ref().map(|v| &v.misalignments)
    } else {
        a.one_surface.as_ref().map(|v| &v.misalignments)
    };
    let Some(ms) = misalignments else { return };
    let mut true_dirs: Vec<Vector3<f64>> = truth
        .iter()
        .zip(ms)
        .map(|((_, t), m)| {
            let d = true_rotation(t) * dir_wp;
            // An edge is walked one way or the other.
            if d.dot(&m.detected) < 0.0 {
                -d
            } else {
                d
            }
        })
        .collect();
    let nominal = true_dirs.iter().sum::<Vector3<f64>>().normalize();
    for (((demo, t), m), d) in truth.iter().zip(ms).zip(true_dirs.drain(..)) {
        let edge_limit_deg = edge.then(|| {
            // Σ(s − s̄)² of the true positions in contact along the edge.
            let s: Vec<f64> = (0..t.labels.len())
                .filter(|&i| t.labels[i] == label && t.contact_count[i] > 0)
                .map(|i| Vector3::from(t.true_position_mm[i]).dot(&d))
                .collect();
            let mean = s.iter().sum::<f64>() / s.len().max(1) as f64;
            let spread: f64 = s.iter().map(|v| (v - mean).powi(2)).sum();
            (NOISE_MM / spread.sqrt()).to_degrees()
        });
        let _ = demo;
        sweep.demos.push(DemoResult {
            label,
            phi_error_deg: (m.angle_rad.to_degrees() - angle_deg(&nominal, &d)).abs(),
            direction_error_deg: angle_deg(&m.detected, &d),
            edge_limit_deg,
        });
    }
}

fn run(seeds: impl Iterator<Item = u64>) -> Sweep {
    run_with(seeds, false)
}

/// `noise_free`: positions replaced by the sidecar's true ones (forces keep
/// their noise), to tell the estimator's bias from the position noise.
fn run_with(seeds: impl Iterator<Item = u64>, noise_free: bool) -> Sweep {
    let world = worlds::builtin("corner").expect("corner");
    let mut sweep = Sweep::default();
    for seed in seeds {
        let mut demos = demonstrate(&world, 10, seed);
        if noise_free {
            for (d, t) in &mut demos {
                for (s, p) in d.samples.iter_mut().zip(&t.true_position_mm) {
                    s.position_mm = *p;
                }
            }
        }
        let mut opts = ContactOptions {
            gravity: GravityLoad {
                tool_mass_kg: demos[0].1.tool_mass_kg,
                gravity_m_per_s2: demos[0].1.gravity_m_per_s2,
            },
            ..ContactOptions::default()
        };
        opts.configuration.position_noise_sigma_mm = NOISE_MM;
        let truth: Vec<(&Demonstration, &GroundTruth)> =
            demos.iter().map(|(d, t)| (d, t)).collect();
        for (label, dir, edge) in STATES {
            // Noise-free, the exactness test: edges as such.
            let cut: Vec<Vec<Sample>> = demos
                .iter()
                .map(|(d, t)| {
                    if noise_free && edge {
                        on_edge(d, t, label)
                    } else {
                        state(d, t, label).to_vec()
                    }
                })
                .collect();
            let states: Vec<StateSamples<'_>> = demos
                .iter()
                .zip(&cut)
                .map(|((d, _), samples)| StateSamples {
                    demo: &d.name,
                    samples,
                })
                .collect();
            match analyze_contact_state(&states, &opts) {
                Ok(a) => record(
                    &mut sweep,
                    seed,
                    label,
                    edge,
                    &a,
                    &truth,
                    Vector3::from(dir),
                ),
                Err(e) => {
                    sweep.subtasks += 1;
                    sweep.wrong.push(format!("seed {seed} state {label}: {e}"));
                }
            }
        }
    }
    sweep
}

/// Per state: (median φ_i error, 95 % φ_i error, share within 0.2°, median
/// of φ_i error over the edge noise limit).
fn report(name: &str, s: &Sweep) -> Vec<(u8, f64, f64, f64, f64)> {
    eprintln!(
        "{name}: {} contact subtasks, configuration right {:.1} %",
        s.subtasks,
        100.0 * s.right as f64 / s.subtasks.max(1) as f64
    );
    let mut out = Vec::new();
    for (label, _, _) in STATES {
        let d: Vec<&DemoResult> = s.demos.iter().filter(|d| d.label == label).collect();
        let phi: Vec<f64> = d.iter().map(|d| d.phi_error_deg).collect();
        let within = phi.iter().filter(|e| **e <= 0.2).count() as f64 / phi.len().max(1) as f64;
        let dir: Vec<f64> = d.iter().map(|d| d.direction_error_deg).collect();
        let limits: Vec<f64> = d.iter().filter_map(|d| d.edge_limit_deg).collect();
        let ratio: Vec<f64> = d
            .iter()
            .filter_map(|d| Some(d.phi_error_deg / d.edge_limit_deg?))
            .collect();
        let row = (
            label,
            quantile(phi.clone(), 0.5),
            quantile(phi.clone(), 0.95),
            within,
            quantile(ratio, 0.5),
        );
        eprintln!(
            "  state {label}: phi_i error median {:.3}, 95 % {:.3}, max {:.3} deg, {:.0} % within 0.2 deg; \
             direction error median {:.3} deg; edge noise limit median {:.3} deg, error/limit median {:.2}",
            row.1,
            row.2,
            quantile(phi, 1.0),
            100.0 * within,
            quantile(dir, 0.5),
            quantile(limits, 0.5),
            row.4
        );
        out.push(row);
    }
    for w in s.wrong.iter().take(10) {
        eprintln!("  {w}");
    }
    out
}

/// Asserts the figures: configuration right for ≥ 95 % of the subtasks;
/// the detected φ_i within 0.2° for the median demonstration of every state
/// the noise allows it; the 32 mm wall edge at its noise limit instead (a
/// median |error|/σ of 0.67 is what an efficient estimator gives).
fn assert_figures(s: &Sweep, rows: &[(u8, f64, f64, f64, f64)]) {
    assert!(
        s.right as f64 >= 0.95 * s.subtasks as f64,
        "configuration right for {}/{}: {:?}",
        s.right,
        s.subtasks,
        s.wrong
    );
    for &(label, median, _, _, ratio) in rows {
        if label == 3 {
            assert!(ratio < 1.2, "state 3: error/limit median {ratio:.2}");
        } else {
            assert!(
                median < 0.2,
                "state {label}: phi_i error median {median:.3} deg"
            );
        }
    }
}

#[test]
fn corner_misalignment_on_three_fresh_seeds() {
    let s = run([9001, 9002, 9003].into_iter());
    let rows = report("corner, seeds 9001-9003", &s);
    assert_figures(&s, &rows);
}

#[test]
#[ignore = "50 seeds x 10 demonstrations, about a minute at opt-level 1"]
fn corner_misalignment_over_50_seeds() {
    let s = run(1000..1050);
    let rows = report("corner, seeds 1000-1049", &s);
    assert_figures(&s, &rows);
}

/// Without position noise the edge directions come out exact: the edge
/// error above is the noise, not a bias of the method or of the frames.
#[test]
fn edges_are_exact_without_position_noise() {
    let s = run_with([9004].into_iter(), true);
    report("corner, seed 9004, noise-free positions", &s);
    for d in s.demos.iter().filter(|d| d.edge_limit_deg.is_some()) {
        assert!(
            d.phi_error_deg < 0.05 && d.direction_error_deg < 0.05,
            "state {}: phi_i error {:.3} deg, direction error {:.3} deg",
            d.label,
            d.phi_error_deg,
            d.direction_error_deg
        );
    }
}
