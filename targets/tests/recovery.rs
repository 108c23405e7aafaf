//! `on failure` on the Movemaster, run by the emulator in phd-sim's
//! lid_on_box world with the box moved 400 mm out of the way, so that the
//! guarded move to its side runs out (the one failure the controller can
//! see). The recovery must run from there and end the program at its own
//! `ED`, away from where the failure left the tool, in every form of the
//! guarded moves alike.

mod common;

use common::sim_cell::{lid_on_box_world, run, Ended, Trial};
use nalgebra::Vector3;
use phd_demo::Misalignment;
use phd_targets::profile::StepLowering;

/// lid_on_box.phd with `block` added to the task (before its last `}`).
fn with_recovery(block: &str) -> String {
    let text = common::read("examples/tasks/lid_on_box.phd");
    let end = text.rfind('}').expect("the task's }");
    format!("{}{block}\n}}\n", &text[..end])
}

fn trial(script: &str, form: StepLowering) -> (String, Trial) {
    let mut profile = common::profile();
    profile.guarded.lowering = form;
    profile
        .commands
        .unverified
        .extend(["SC", "DC", "CP", "NE"].map(String::from));
    let file = common::build_text("lid_on_box.phd", script, &profile)
        .unwrap_or_else(|ds| panic!("{}", common::rendered("lid_on_box.phd", script, &ds)));
    let away = Misalignment {
        translation_mm: [0.0, 400.0, 0.0],
        rotation_deg: [0.0; 3],
    };
    let t = run(&file, &lid_on_box_world(), &away, &profile, 110.0);
    (file, t)
}

/// Where the tool was when the guarded move ran out: the last position of
/// the trace before the recovery's moves (`moves` of them at the end).
fn at_failure(t: &Trial, moves: usize) -> Vector3<f64> {
    t.trace[t.trace.len() - 1 - moves].0
}

#[test]
fn a_task_recovery_retracts_and_opens_the_hand_after_the_guard_runs_out() {
    let script = with_recovery(
        "\n  on failure {\n    retract 20 mm along [0, 0, 1] at 30 mm/s\n    grip open\n  }\n",
    );
    let (file, unrolled) = trial(&script, StepLowering::Unrolled);
    assert!(
        file.contains("; failure: recovery (lid_on_box.phd:"),
        "{file}"
    );
    assert_eq!(unrolled.ended, Ended::FailureEnd, "{}", unrolled.why);
    // One DW of 20 mm (at most `max_step_mm` = 50 mm per step): the tool
    // ends 20 mm above where the failure left it, clear of everything.
    let end = unrolled.trace.last().expect("moves").0;
    let lift = end - at_failure(&unrolled, 1);
    assert!(
        (lift - Vector3::new(0.0, 0.0, 20.0)).norm() < 1e-6,
        "{lift:?}"
    );
    // The hand opened at the end of the recovery, not at the goal.
    assert_eq!(unrolled.released_at, Some(end));
    for form in [StepLowering::Repeat, StepLowering::Counter] {
        let (_, t) = trial(&script, form);
        assert!(
            t.trace == unrolled.trace && t.ended == unrolled.ended,
            "{form:?}"
        );
    }
}

#[test]
fn a_subtask_recovery_goes_back_to_where_the_subtask_began() {
    // to_side's own recovery: back to its start (stored by `HE`), then up.
    let text = common::read("examples/tasks/lid_on_box.phd");
    let script = text.replacen(
        "    until force along [-1, 0, 0] > 2.5 N // type 1: touching the side\n",
        "    until force along [-1, 0, 0] > 2.5 N // type 1: touching the side\n    on failure {\n      retract to start at 40 mm/s\n      retract 30 mm along [0, 0, 1] at 40 mm/s\n    }\n",
        1,
    );
    assert_ne!(script, text);
    let (file, t) = trial(&script, StepLowering::Repeat);
    // The start lives in the controller's last position, 629.
    assert!(file.lines().any(|l| l.ends_with(" HE 629")), "{file}");
    assert!(file.lines().any(|l| l.ends_with(" MS 629, 1, C")), "{file}");
    assert_eq!(t.ended, Ended::FailureEnd, "{}", t.why);
    // to_side begins where grip close left the lid: at to_lid's point,
    // [330, -80, 25] mm.
    let n = t.trace.len();
    let back = t.trace[n - 2].0;
    assert!(
        (back - Vector3::new(330.0, -80.0, 25.0)).norm() < 1e-6,
        "{back:?}"
    );
    let up = t.trace[n - 1].0 - back;
    assert!((up - Vector3::new(0.0, 0.0, 30.0)).norm() < 1e-6, "{up:?}");
}

#[test]
fn no_recovery_keeps_the_plain_failure_end() {
    let text = common::read("examples/tasks/lid_on_box.phd");
    let (file, t) = trial(&text, StepLowering::Repeat);
    assert!(!file.contains("recovery"));
    assert!(file.contains("; failure: a guarded move ran out before its event"));
    assert_eq!(t.ended, Ended::FailureEnd);
}

#[test]
fn a_distance_limit_cuts_the_guarded_move_short_and_fails_there() {
    // to_side starts at [330, -80, 25] mm (where grip close left the lid)
    // and runs 35 + 207.06 + 55 = 297.06 mm along its path; its steps would
    // go on 40 mm (`guarded.max_travel_mm`) past the end. `limit distance
    // 310 mm` leaves 12.94 of them: the move runs out there and fails.
    let text = common::read("examples/tasks/lid_on_box.phd");
    let script = text.replacen(
        "    until force along [-1, 0, 0] > 2.5 N // type 1: touching the side\n",
        "    until force along [-1, 0, 0] > 2.5 N // type 1: touching the side\n    limit distance 310 mm\n",
        1,
    );
    assert_ne!(script, text);
    let start = Vector3::new(330.0, -80.0, 25.0);
    let points = [
        Vector3::new(330.0, -80.0, 60.0),
        Vector3::new(380.0, 120.0, 40.0),
        Vector3::new(325.0, 120.0, 40.0),
    ];
    let run_mm = (points[0] - start).norm()
        + (points[1] - points[0]).norm()
        + (points[2] - points[1]).norm();
    let expected: Vector3<f64> = points[2] + (points[2] - points[1]).normalize() * (310.0 - run_mm);
    for form in [StepLowering::Unrolled, StepLowering::Repeat] {
        let (file, t) = trial(&script, form);
        assert!(file.contains("; failure: a guarded move ran out before its event"));
        assert_eq!(t.ended, Ended::FailureEnd, "{form:?}: {}", t.why);
        let at: Vector3<f64> = at_failure(&t, 0);
        // To the controller's 0.1 mm position resolution.
        assert!(
            (at - expected).norm() < 0.05,
            "{form:?}: {at:?} vs {expected:?}"
        );
        assert!((at - start).norm() <= 310.0, "{form:?}: {at:?}");
    }
}
