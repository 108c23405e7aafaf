//! `push_sweep_deg`: in corner's two-constraint states the simulated human's
//! force direction wanders inside the constraint cone while the motion stays
//! on the edge (thesis Fig. 3.13, §3.4.2). Checked against the workpiece's
//! true edge directions: the constraint force (gravity and the friction along
//! the true edge removed) varies by more than the thesis's 5° mean-angle
//! threshold (eq. 3.8) in every edge state, and by less with the sweep off.

use nalgebra::Vector3;
use phd_sim::{simulate, worlds, World};

/// Corner's edge states and their edges, workpiece frame.
const EDGES: [(u8, [f64; 3]); 3] = [
    (2, [1.0, 0.0, 0.0]),
    (3, [0.0, 1.0, 0.0]),
    (5, [1.0, 0.0, 0.0]),
];

/// Mean β (eq. 3.8) of the true constraint-force directions of `state`, over
/// the samples touching two faces.
fn mean_beta_deg(world: &World, seed: u64, state: u8, edge: [f64; 3]) -> f64 {
    let s = simulate(world, seed, 0);
    let e = world.workpiece_pose(&s.truth.misalignment).rotation * Vector3::from(edge);
    let g = Vector3::from(s.truth.gravity_m_per_s2) * s.truth.tool_mass_kg;
    let units: Vec<Vector3<f64>> = (0..s.truth.labels.len())
        .filter(|&i| s.truth.labels[i] == state && s.truth.contact_count[i] == 2)
        .filter_map(|i| {
            let f = Vector3::from(s.demonstration.samples[i].force_n) + g;
            (f - f.dot(&e) * e).try_normalize(1e-9)
        })
        .collect();
    let mean = units.iter().sum::<Vector3<f64>>().normalize();
    units
        .iter()
        .map(|u| u.dot(&mean).clamp(-1.0, 1.0).acos().to_degrees())
        .sum::<f64>()
        / units.len() as f64
}

#[test]
fn edge_states_sweep_the_force_direction_past_the_mean_angle_threshold() {
    let world = worlds::builtin("corner").expect("corner");
    let text = worlds::builtin_text("corner").expect("corner");
    let still = World::from_toml_str(
        &text.replace("push_sweep_deg = ", "push_sweep_deg = 0.0 # "),
        "corner-no-sweep.toml",
    )
    .expect("parses");
    for (state, edge) in EDGES {
        let (mut low, mut high) = (f64::INFINITY, 0.0f64);
        for seed in 0..10 {
            let swept = mean_beta_deg(&world, seed, state, edge);
            let fixed = mean_beta_deg(&still, seed, state, edge);
            (low, high) = (low.min(swept), high.max(fixed));
            assert!(
                swept > 5.0,
                "seed {seed} state {state}: mean β {swept:.2}° with the sweep"
            );
            assert!(
                fixed < 5.0,
                "seed {seed} state {state}: mean β {fixed:.2}° without it"
            );
        }
        eprintln!("state {state}: mean β >= {low:.2}° swept, <= {high:.2}° fixed");
    }
}

#[test]
fn a_sweep_needs_a_move_direction_and_an_angle_below_90_degrees() {
    let text = worlds::builtin_text("corner").expect("corner");
    let on_path = text.replacen(
        "wiggle_mm = 2.0",
        "wiggle_mm = 2.0\npush_sweep_deg = 5.0",
        1,
    );
    let err = World::from_toml_str(&on_path, "bad/corner.toml")
        .expect_err("path")
        .to_string();
    assert!(err.contains("push_sweep_deg"), "{err}");
    let wide = text.replacen("push_sweep_deg = 14.0", "push_sweep_deg = 95.0", 1);
    let err = World::from_toml_str(&wide, "bad/corner.toml")
        .expect_err("wide")
        .to_string();
    assert!(err.contains("[0, 90)"), "{err}");
}
