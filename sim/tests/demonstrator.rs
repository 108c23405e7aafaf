//! Statistical tests of the simulated demonstrator over 100 seeds per world:
//! every demonstration reaches the goal, never penetrates a piece by more
//! than 0.1 mm, passes every obstacle on the same side (thesis assumption 5,
//! test-line parity), and the corner world goes through the six contact
//! states of Fig. 4.10 in order with the thesis's nominal directions.

use phd_sim::{simulate, worlds, Simulated, World};

const SEEDS: u64 = 100;

fn run_all(world: &World) -> Vec<Simulated> {
    (0..SEEDS).map(|seed| simulate(world, seed, 0)).collect()
}

fn path_length(s: &Simulated) -> f64 {
    s.truth
        .true_position_mm
        .windows(2)
        .map(|w| {
            (0..3)
                .map(|k| (w[1][k] - w[0][k]).powi(2))
                .sum::<f64>()
                .sqrt()
        })
        .sum()
}

fn sequence(labels: &[u8]) -> Vec<u8> {
    let mut seq: Vec<u8> = Vec::new();
    for &l in labels {
        if seq.last() != Some(&l) {
            seq.push(l);
        }
    }
    seq
}

fn assert_goal_and_clearance(runs: &[Simulated]) {
    for s in runs {
        let who = format!("{} seed {}", s.truth.world, s.truth.seed);
        assert!(s.failure.is_none(), "{who}: {:?}", s.failure);
        assert!(
            s.reached_goal,
            "{who}: {:.2} mm from the goal",
            s.goal_error_mm
        );
        assert!(
            s.min_clearance_mm > -0.1,
            "{who}: penetrated {:.3} mm",
            -s.min_clearance_mm
        );
        let d = &s.demonstration;
        assert!(
            d.samples.windows(2).all(|w| w[1].t_s > w[0].t_s),
            "{who}: time"
        );
        assert_eq!(d.samples.len(), s.truth.labels.len());
        // The gripper closes once and opens once.
        let flips = d
            .samples
            .windows(2)
            .filter(|w| w[0].grip_closed != w[1].grip_closed)
            .count();
        assert_eq!(flips, 2, "{who}: gripper events");
    }
}

/// Crossings of the trajectory with the vertical test line through `c`:
/// (number above c, number below c), thesis §2.2.2 assumption 5.
fn test_line_crossings(s: &Simulated, c: [f64; 2]) -> (usize, usize) {
    let (mut above, mut below) = (0, 0);
    for w in s.truth.true_position_mm.windows(2) {
        let (p, q) = (w[0], w[1]);
        if (p[0] - c[0]) * (q[0] - c[0]) < 0.0 {
            let f = (c[0] - p[0]) / (q[0] - p[0]);
            let y = p[1] + f * (q[1] - p[1]);
            if y > c[1] {
                above += 1;
            } else {
                below += 1;
            }
        }
    }
    (above, below)
}

#[test]
fn obstacles2d_same_side_planar_and_thesis_lengths() {
    let world = worlds::builtin("obstacles2d").expect("world");
    let runs = run_all(&world);
    assert_goal_and_clearance(&runs);
    // O1 passed below, O2 above, O3 below: odd crossings on that side only.
    let obstacles = [
        ([100.0, 27.5], false),
        ([230.0, -58.3], true),
        ([355.0, 42.5], false),
    ];
    for s in &runs {
        for (c, above) in obstacles {
            let (a, b) = test_line_crossings(s, c);
            let (same, other) = if above { (a, b) } else { (b, a) };
            assert!(
                same % 2 == 1 && other % 2 == 0,
                "seed {}: {c:?} crossings {a}/{b}",
                s.truth.seed
            );
        }
        assert!(
            s.truth.true_position_mm.iter().all(|p| p[2] == 50.0),
            "left the plane"
        );
    }
    let lengths: Vec<f64> = runs.iter().map(path_length).collect();
    let mean = lengths.iter().sum::<f64>() / lengths.len() as f64;
    let min = lengths.iter().copied().fold(f64::INFINITY, f64::min);
    let max = lengths.iter().copied().fold(0.0, f64::max);
    println!("obstacles2d path length mean {mean:.0} min {min:.0} max {max:.0} mm");
    // Thesis §2.3: demonstrations of 507–547+ mm, robot path 449 mm.
    assert!(min > 450.0 && max < 600.0 && (480.0..560.0).contains(&mean));
}

#[test]
fn obstacles3d_passes_above_the_block() {
    let world = worlds::builtin("obstacles3d").expect("world");
    let runs = run_all(&world);
    assert_goal_and_clearance(&runs);
    for s in &runs {
        // Where it crosses the block's middle plane x = 210 it is above it.
        for w in s.truth.true_position_mm.windows(2) {
            if (w[0][0] - 210.0) * (w[1][0] - 210.0) <= 0.0 && w[0][0] != w[1][0] {
                assert!(
                    w[0][2] > 140.0,
                    "seed {}: crossed at z {}",
                    s.truth.seed,
                    w[0][2]
                );
            }
        }
        assert_eq!(s.truth.sample_rate_hz, 20.0);
    }
    let mean = runs.iter().map(path_length).sum::<f64>() / runs.len() as f64;
    println!("obstacles3d mean path length {mean:.0} mm");
    assert!(
        (480.0..580.0).contains(&mean),
        "App. III: mean 528 mm; got {mean}"
    );
}

fn unit(v: [f64; 3]) -> [f64; 3] {
    let n = (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
    [v[0] / n, v[1] / n, v[2] / n]
}

fn angle_deg(a: [f64; 3], b: [f64; 3]) -> f64 {
    let (a, b) = (unit(a), unit(b));
    (a[0] * b[0] + a[1] * b[1] + a[2] * b[2])
        .clamp(-1.0, 1.0)
        .acos()
        .to_degrees()
}

#[test]
fn corner_has_the_six_contact_states_of_fig_4_10() {
    let world = worlds::builtin("corner").expect("world");
    let runs = run_all(&world);
    assert_goal_and_clearance(&runs);
    let mut v_sum = [[0.0; 3]; 6];
    let mut fc_sum = [[0.0; 3]; 6];
    let g = 0.35 * 9.81;
    for s in &runs {
        let labels = &s.truth.labels;
        assert_eq!(
            sequence(labels),
            vec![0, 1, 2, 3, 4, 5],
            "seed {}",
            s.truth.seed
        );
        let x = &s.truth.true_position_mm;
        for state in 1..6u8 {
            let idx: Vec<usize> = (0..labels.len())
                .filter(|&i| labels[i] == state && s.truth.contact_count[i] > 0)
                .collect();
            // Direction of motion: chord of the state (in contact).
            let (a, b) = (x[idx[0]], x[idx[idx.len() - 1]]);
            let v = unit([b[0] - a[0], b[1] - a[1], b[2] - a[2]]);
            for k in 0..3 {
                v_sum[state as usize][k] += v[k];
            }
            // Constraint force: gravity removed, friction along v removed
            // (eq. 3.5–3.6), averaged over the state's sliding samples.
            for &i in &idx {
                let f = s.demonstration.samples[i].force_n;
                let f = [f[0], f[1], f[2] - g];
                let along = f[0] * v[0] + f[1] * v[1] + f[2] * v[2];
                for k in 0..3 {
                    fc_sum[state as usize][k] += f[k] - along * v[k];
                }
            }
            // Contact count: one constraint on the ramp and the floor, two
            // in the edges, for most samples of the state.
            let want = if state == 1 || state == 4 { 1 } else { 2 };
            let n = idx
                .iter()
                .filter(|&&i| s.truth.contact_count[i] == want)
                .count();
            // (State 4 starts in the three-surface corner while hesitating.)
            assert!(
                n * 10 >= idx.len() * 6,
                "seed {} state {}: {n}/{}",
                s.truth.seed,
                state + 1,
                idx.len()
            );
        }
    }
    // Thesis Fig. 4.10 nominal directions (states 2–6).
    let v_thesis = [
        (1, [0.0, 0.80, -0.60]),
        (2, [1.00, -0.03, 0.02]),
        (3, [0.03, 0.99, 0.08]),
        (5, [1.00, -0.03, -0.01]),
    ];
    for (state, nominal) in v_thesis {
        let a = angle_deg(v_sum[state], nominal);
        println!(
            "state {} v mean {:?}: {a:.1}° from thesis",
            state + 1,
            unit(v_sum[state])
        );
        // State 4: the thesis's 0.08 rise is not reproduced (see README).
        let tol = if state == 3 { 5.5 } else { 3.0 };
        assert!(a < tol, "state {}: {a:.1}°", state + 1);
    }
    for (state, nominal) in [(1, [0.0, -0.60, -0.80]), (4, [0.01, -0.03, -1.00])] {
        let a = angle_deg(fc_sum[state], nominal);
        println!(
            "state {} f_c mean {:?}: {a:.1}° from thesis",
            state + 1,
            unit(fc_sum[state])
        );
        assert!(a < 3.0, "state {}: {a:.1}°", state + 1);
    }
}

#[test]
fn corner_bounces_are_short_and_forces_are_thesis_sized() {
    let world = worlds::builtin("corner").expect("world");
    let mut bounces = 0;
    let mut f_max: f64 = 0.0;
    for seed in 0..20 {
        let s = simulate(&world, seed, 0);
        let (labels, counts) = (&s.truth.labels, &s.truth.contact_count);
        // Inside a contact state, a run without contact lasts < 0.3 s.
        let mut run = 0;
        for i in 0..labels.len() {
            if labels[i] > 0 && counts[i] == 0 {
                run += 1;
            } else {
                if run > 0 {
                    bounces += 1;
                    assert!(
                        run as f64 / 37.0 < 0.3,
                        "seed {seed}: {run} samples off contact"
                    );
                }
                run = 0;
            }
        }
        for smp in &s.demonstration.samples {
            let f = smp.force_n;
            f_max = f_max.max((f[0] * f[0] + f[1] * f[1] + (f[2] - 0.35 * 9.81).powi(2)).sqrt());
        }
    }
    println!("bounces in 20 demonstrations: {bounces}, largest force {f_max:.1} N");
    assert!(bounces > 0, "no bounce at all");
    // Thesis §3.6: largest total force 16 N.
    assert!((8.0..25.0).contains(&f_max), "{f_max}");
}

#[test]
fn lid_on_box_side_over_top_stop() {
    let world = worlds::builtin("lid_on_box").expect("world");
    let runs = run_all(&world);
    assert_goal_and_clearance(&runs);
    for s in &runs {
        assert_eq!(
            sequence(&s.truth.labels),
            vec![0, 1, 2, 3],
            "seed {}",
            s.truth.seed
        );
    }
}

#[test]
fn deterministic_per_seed_and_different_across_seeds() {
    let world = worlds::builtin("corner").expect("world");
    let a = simulate(&world, 42, 3);
    let b = simulate(&world, 42, 3);
    assert_eq!(a.demonstration, b.demonstration);
    assert_eq!(a.truth, b.truth);
    let c = simulate(&world, 43, 3);
    assert_ne!(a.truth.misalignment, c.truth.misalignment);
    let set = phd_sim::demonstrate(&world, 2, 42);
    assert_eq!(set[0].1.index, 0);
    assert_ne!(set[0].0.samples, set[1].0.samples);
}
