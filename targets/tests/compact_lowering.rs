//! The compact lowerings of a guarded move (an `RC` … `NX` loop, or a
//! counter counted down) against the unrolled one, run by the emulator in
//! phd-sim's worlds: on every example the RV-M1 can do, the same seeded
//! workpieces (the world's 64 misalignment-range corners and seeds 0–99,
//! as tests/sim_execution.rs) give the same run in every form: the same
//! commanded moves and wrist forces after each, the same release point,
//! the same end. The unrolled file is the one the backend wrote before
//! the compact forms existed (877 commands for lid_on_box).

mod common;

use common::sim_cell::{corners, run, seeded, Trial};
use phd_targets::profile::StepLowering;
use phd_targets::Profile;

/// The examples the RV-M1 can do (corner's stiffness bounds exclude the
/// wrist: tests/diagnostics.rs).
const DOABLE: [&str; 3] = ["lid_on_box", "obstacles2d", "obstacles3d"];

fn profile_with(form: StepLowering) -> Profile {
    let mut p = common::profile();
    p.guarded.lowering = form;
    for m in ["SC", "DC", "CP", "NE"] {
        p.commands.unverified.push(m.into());
    }
    p
}

fn file(name: &str, form: StepLowering) -> String {
    let text = common::read(&format!("examples/tasks/{name}.phd"));
    common::build_text(&format!("{name}.phd"), &text, &profile_with(form))
        .unwrap_or_else(|ds| panic!("{}", common::rendered(name, &text, &ds)))
}

fn commands(file: &str) -> usize {
    file.lines().filter(|l| !l.starts_with(';')).count()
}

fn tool_mm(file: &str) -> f64 {
    file.lines()
        .find_map(|l| l.strip_prefix("TL "))
        .and_then(|n| n.parse().ok())
        .expect("a TL line")
}

/// What must agree between two forms of one run.
fn same(a: &Trial, b: &Trial) -> bool {
    a.trace == b.trace && a.ended == b.ended && a.released_at == b.released_at
}

#[test]
fn unrolled_lid_on_box_is_the_file_of_before() {
    // 877 commands: NW, TL, 3 PD and 872 program lines, 850 of them the
    // steps (433 `DW`) and their tests (417 `TB`).
    let f = file("lid_on_box", StepLowering::Unrolled);
    assert_eq!(commands(&f), 877);
    let count = |m: &str| f.lines().filter(|l| l.contains(m)).count();
    assert_eq!((count(" DW "), count(" TB ")), (433, 417));
}

#[test]
fn compact_forms_are_shorter_and_use_their_loop_commands() {
    let unrolled = file("lid_on_box", StepLowering::Unrolled);
    for (form, needs) in [
        (StepLowering::Repeat, [" RC ", " NX"]),
        (StepLowering::Counter, [" SC ", " NE "]),
    ] {
        let f = file("lid_on_box", form);
        assert!(
            commands(&f) * 5 < commands(&unrolled),
            "{form:?}: {}",
            commands(&f)
        );
        for n in needs {
            assert!(f.lines().any(|l| l.contains(n)), "{form:?} has no {n}");
        }
    }
}

#[test]
fn every_form_runs_every_example_alike_on_the_same_workpieces() {
    let forms = [
        StepLowering::Unrolled,
        StepLowering::Repeat,
        StepLowering::Counter,
    ];
    for name in DOABLE {
        let world = phd_sim::worlds::builtin(name).expect("built-in world");
        let files: Vec<String> = forms.iter().map(|f| file(name, *f)).collect();
        let workpieces: Vec<_> = corners(&world)
            .into_iter()
            .chain((0..100).map(|s| seeded(s, &world)))
            .collect();
        let mut ok = 0;
        for m in &workpieces {
            let trials: Vec<Trial> = files
                .iter()
                .map(|f| {
                    run(
                        f,
                        &world,
                        m,
                        &profile_with(StepLowering::Unrolled),
                        tool_mm(f),
                    )
                })
                .collect();
            for (t, form) in trials.iter().zip(forms).skip(1) {
                assert!(
                    same(&trials[0], t),
                    "{name} {m:?}: {form:?} ran unlike unrolled:\n{}\n{}",
                    trials[0].why,
                    t.why
                );
            }
            ok += usize::from(trials[0].success);
        }
        println!(
            "{name}: {ok}/{} succeed in every form; commands {:?} (unrolled, repeat, counter)",
            workpieces.len(),
            files.iter().map(|f| commands(f)).collect::<Vec<_>>()
        );
    }
}

#[test]
fn memory_limits_hold_for_every_form() {
    use phd_compiler::Code;
    let text = common::read("examples/tasks/lid_on_box.phd");
    let build = |form, lines, positions| {
        let mut p = profile_with(form);
        p.memory.program_lines = lines;
        p.memory.positions = positions;
        common::build_text("lid_on_box.phd", &text, &p).map_err(|ds| {
            ds.iter()
                .filter(|d| d.severity == phd_compiler::diagnostics::Severity::Error)
                .map(|d| d.code)
                .collect::<Vec<_>>()
        })
    };
    // 67 program lines in loops (repeat), 872 unrolled.
    assert!(build(StepLowering::Repeat, 67, 629).is_ok());
    assert_eq!(
        build(StepLowering::Repeat, 66, 629),
        Err(vec![Code::TooManyLines])
    );
    assert_eq!(
        build(StepLowering::Unrolled, 871, 629),
        Err(vec![Code::TooManyLines])
    );
    assert!(build(StepLowering::Unrolled, 872, 629).is_ok());
    // Three positions, whatever the form.
    for form in [
        StepLowering::Unrolled,
        StepLowering::Repeat,
        StepLowering::Counter,
    ] {
        assert!(build(form, 2048, 3).is_ok());
        assert_eq!(build(form, 2048, 2), Err(vec![Code::TooManyPositions]));
    }
}
