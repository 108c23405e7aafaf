//! The generated lid-on-box command file, run by the emulator against the
//! phd-sim world: succeeds on the nominal box and on boxes misaligned within
//! the world's (the demonstrations') range. Success is the simulator's: the
//! lid released within the goal tolerance of the goal on the top, against
//! the stop, and the program at its final `ED`. Today the run stops at the
//! RV-M1's reach before the stop (see the nominal test).

mod common;

use common::sim_cell::{lid_on_box_world, run};
use phd_demo::Misalignment;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

fn misalignment(seed: u64, world: &phd_sim::World) -> Misalignment {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let r = world.spec.workpiece.misalignment;
    Misalignment {
        translation_mm: r.translation_mm.map(|x| rng.random_range(-x..=x)),
        rotation_deg: r.rotation_deg.map(|x| rng.random_range(-x..=x)),
    }
}

/// Runs `seeds` misaligned boxes: successes, how many slid along the top
/// at least 50 mm past the side, and the failures.
pub fn trials(seeds: u64) -> (u64, u64, Vec<String>) {
    let file = common::build_example("lid_on_box").expect("builds");
    let world = lid_on_box_world(0.0);
    let profile = common::profile();
    let mut failures = Vec::new();
    let (mut ok, mut on_top) = (0, 0);
    for seed in 0..seeds {
        let m = misalignment(seed, &world);
        let t = run(&file, &world, &m, &profile, 110.0);
        if slid_along_the_top(&t) {
            on_top += 1;
        }
        if t.success {
            ok += 1;
        } else {
            failures.push(format!("seed {seed}: {}", t.why));
        }
    }
    (ok, on_top, failures)
}

/// The lid above the box's top (z > 80 mm) and 50 mm past its side (robot
/// x = 325 mm) towards the stop.
fn slid_along_the_top(t: &common::sim_cell::Trial) -> bool {
    t.trace.iter().any(|(p, _)| p.z > 80.0 && p.x < 275.0)
}

#[test]
fn lid_on_box_gets_over_the_edge_and_along_the_top_on_the_nominal_box() {
    let file = common::build_example("lid_on_box").expect("builds");
    let world = lid_on_box_world(0.0);
    let nominal = Misalignment {
        translation_mm: [0.0; 3],
        rotation_deg: [0.0; 3],
    };
    let t = run(&file, &world, &nominal, &common::profile(), 110.0);
    assert!(slid_along_the_top(&t), "{}", t.why);
    // It does not reach the stop: the RV-M1 model cannot put the tool down
    // at x = 243.7 mm, z = 90 mm (elbow limit), before the stop at 235 mm.
    assert!(!t.success && t.why.contains("elbow"), "{}", t.why);
}

#[test]
fn lid_on_box_fails_without_the_box() {
    // With the box moved out of the way the guarded move runs out and the
    // program ends at its failure `ED`.
    let file = common::build_example("lid_on_box").expect("builds");
    let world = lid_on_box_world(0.0);
    let away = Misalignment {
        translation_mm: [0.0, 400.0, 0.0],
        rotation_deg: [0.0; 3],
    };
    let t = run(&file, &world, &away, &common::profile(), 110.0);
    assert!(!t.success && !slid_along_the_top(&t), "{}", t.why);
}

#[test]
fn lid_on_box_on_100_misaligned_boxes() {
    let seeds = 100;
    let (ok, on_top, failures) = trials(seeds);
    println!("lid_on_box: {ok}/{seeds} succeed, {on_top}/{seeds} slide along the top");
    // Every misaligned box within the demonstrated range gets the lid over
    // the edge and along the top (the contact sequence works).
    assert_eq!(on_top, seeds, "{}", failures.join("\n"));
}

/// The same task moved 120 mm along +y, where the stop is within reach:
/// successes over `seeds` misaligned boxes.
pub fn moved_trials(seeds: u64) -> (u64, Vec<String>) {
    let text = common::read("targets/tests/cases/lid_on_box_y120.phd");
    let file =
        common::build_text("lid_on_box_y120.phd", &text, &common::profile()).expect("builds");
    let world = lid_on_box_world(120.0);
    let profile = common::profile();
    let mut failures = Vec::new();
    let mut ok = 0;
    for seed in 0..seeds {
        let m = misalignment(seed, &world);
        let t = run(&file, &world, &m, &profile, 110.0);
        if t.success {
            ok += 1;
        } else {
            failures.push(format!("seed {seed}: {}", t.why));
        }
    }
    (ok, failures)
}

#[test]
fn moved_lid_on_box_succeeds_on_the_nominal_box() {
    let (ok, failures) = moved_trials(1);
    assert_eq!(ok, 1, "{}", failures.join("\n"));
}

#[test]
fn moved_lid_on_box_on_100_misaligned_boxes() {
    let (ok, failures) = moved_trials(100);
    println!("lid_on_box moved +120 mm in y: {ok}/100 succeed");
    assert!(ok >= 95, "{ok}/100:\n{}", failures.join("\n"));
}

#[test]
#[ignore = "1,000 seeds: run with --ignored --nocapture for the success rate"]
fn moved_lid_on_box_success_rate_over_1000_seeds() {
    let (ok, failures) = moved_trials(1000);
    println!("lid_on_box moved +120 mm in y: {ok}/1000 succeed");
    for f in failures.iter().take(5) {
        println!("{f}");
    }
}

#[test]
#[ignore = "1,000 seeds: run with --ignored --nocapture for the success rate"]
fn lid_on_box_success_rate_over_1000_seeds() {
    let (ok, on_top, failures) = trials(1000);
    println!("lid_on_box: {ok}/1000 succeed, {on_top}/1000 slide along the top");
    for f in failures.iter().take(5) {
        println!("{f}");
    }
}
