//! Free motion that begins where a contact ended follows the workpiece
//! that contact found. On lid_on_box the lid leaves the side over the top
//! edge and is carried over the top; with the box misaligned 8.2 mm
//! towards the robot (inside the range the demonstrations span), a path
//! fixed in the base frame ran the lid into the edge it had just left: the
//! next subtask took that knock for landing on the top, and the lid slid
//! down the side, 124 mm from the goal. A tuning seed (1001) and the
//! trial's own misalignment; the success test is the evaluation's own.

use phd::pipeline::analyze::{analyze, AnalyzeOptions};
use phd::pipeline::demonstrate::write_demonstrations;
use phd_demo::Misalignment;
use phd_eval::trial::{task_trial, Criteria, TrialConfig};
use phd_eval::Cell;

#[test]
fn lid_over_a_box_misaligned_towards_the_robot() {
    let (world, text) = phd::pipeline::world::resolve("lid_on_box").expect("built-in world");
    let tmp = tempfile::tempdir().expect("temporary folder");
    let demos = tmp.path().join("demos");
    write_demonstrations(&world, &text, 10, 1001, &demos).expect("demonstrations");
    let analyzed = analyze(&AnalyzeOptions::new(demos), false).expect("analyses");
    // The free subtask after the side is relative to where it starts.
    assert!(
        analyzed.script.contains("mm in start buffer"),
        "{}",
        analyzed.script
    );
    let parsed = phd_compiler::parse(&analyzed.script);
    let plan = phd_compiler::plan::lower(&parsed.file, &analyzed.script).expect("lowers");
    let cell = Cell::of(world);
    let criteria = Criteria::of(&plan, &cell);
    let misalignment = Misalignment {
        translation_mm: [-8.237, 2.616, 0.496],
        rotation_deg: [0.438, -0.229, 1.122],
    };
    let config = TrialConfig {
        rate_hz: 250.0,
        seed: 0,
    };
    let trial = task_trial(&plan, &cell, &criteria, &config, 0, misalignment);
    assert!(trial.success, "{trial:?}\n{}", analyzed.script);
}
