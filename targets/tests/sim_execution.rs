//! The generated lid-on-box command file, run by the emulator against the
//! phd-sim world placed by its `[placement]` table: succeeds on the nominal
//! box and on boxes misaligned within the world's (the demonstrations')
//! range. Success is the simulator's: the lid released within the goal
//! tolerance of the goal on the top, against the stop, and the program at
//! its final `ED`.

mod common;

use common::sim_cell::{corners, in_world, lid_on_box_world, run, seeded, Trial};
use phd_demo::Misalignment;

/// Runs examples/tasks/lid_on_box.phd on `seeds` misaligned boxes:
/// successes, how many slid along the top at least 50 mm past the side, and
/// the failures.
pub fn trials(seeds: u64) -> (u64, u64, Vec<String>) {
    let file = common::build_example("lid_on_box").expect("builds");
    let world = lid_on_box_world();
    let profile = common::profile();
    let mut failures = Vec::new();
    let (mut ok, mut on_top) = (0, 0);
    for seed in 0..seeds {
        let m = seeded(seed, &world);
        let t = run(&file, &world, &m, &profile, 110.0);
        if slid_along_the_top(&world, &t) {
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

/// The lid above the box's top (world z > 80 mm) and 50 mm past its side
/// (world x = 0) towards the stop (lid_on_box.toml, workpiece frame).
fn slid_along_the_top(world: &phd_sim::World, t: &Trial) -> bool {
    t.trace.iter().any(|(p, _)| {
        let w = in_world(world, *p);
        w.z > 80.0 && w.x > 50.0
    })
}

#[test]
fn lid_on_box_succeeds_on_the_nominal_box() {
    let file = common::build_example("lid_on_box").expect("builds");
    let world = lid_on_box_world();
    let t = run(
        &file,
        &world,
        &Misalignment::default(),
        &common::profile(),
        110.0,
    );
    assert!(slid_along_the_top(&world, &t), "{}", t.why);
    assert!(t.success, "{}", t.why);
}

#[test]
fn lid_on_box_fails_without_the_box() {
    // With the box moved out of the way the guarded move runs out and the
    // program ends at its failure `ED`.
    let file = common::build_example("lid_on_box").expect("builds");
    let world = lid_on_box_world();
    let away = Misalignment {
        translation_mm: [0.0, 400.0, 0.0],
        rotation_deg: [0.0; 3],
    };
    let t = run(&file, &world, &away, &common::profile(), 110.0);
    assert!(!t.success && !slid_along_the_top(&world, &t), "{}", t.why);
}

#[test]
fn lid_on_box_on_100_misaligned_boxes() {
    let seeds = 100;
    let (ok, on_top, failures) = trials(seeds);
    println!("lid_on_box: {ok}/{seeds} succeed, {on_top}/{seeds} slide along the top");
    // Every misaligned box within the demonstrated range gets the lid over
    // the edge and along the top (the contact sequence works), and at least
    // 95 % end with the lid released at the goal against the stop.
    assert_eq!(on_top, seeds, "{}", failures.join("\n"));
    assert!(ok >= 95, "{ok}/{seeds}:\n{}", failures.join("\n"));
}

/// Every corner of the world's misalignment range (± each translation and
/// rotation bound), where the passive wrist must absorb the most.
#[test]
fn lid_on_box_at_every_corner_of_the_misalignment_range() {
    let file = common::build_example("lid_on_box").expect("builds");
    let world = lid_on_box_world();
    let mut failures = Vec::new();
    for m in corners(&world) {
        let t = run(&file, &world, &m, &common::profile(), 110.0);
        if !t.success {
            failures.push(format!("{m:?}: {}", t.why));
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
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
