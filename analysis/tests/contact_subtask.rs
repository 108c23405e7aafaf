//! The contact analysis as script: `comply_block`, `evidence_entries` and
//! `motion` of every contact state of simulated `corner` demonstrations,
//! printed in a task, parse back to the same tree and pass the compiler's
//! checks, so the checker re-derives from the printed evidence the bounds the
//! analysis wrote (no E0306); and a hand edit that loosens a bound beyond
//! what the evidence allows is reported as E0306.

use phd_analysis::contact::{
    analyze_contact_state, comply_block, evidence_entries, motion, ContactAnalysis, ContactOptions,
    GravityLoad, StateSamples,
};
use phd_compiler::check::{check_all, Against};
use phd_compiler::syntax::ast::{
    Block, Evidence, File, Guarded, Ident, Item, Path, Quantity, SubtaskItem, Task, TaskItem,
    UnitName, Vector,
};
use phd_compiler::{Code, Span};
use phd_sim::{demonstrate, worlds};

mod support;
use support::state;

const D: Span = Span::DETACHED;

fn ident(name: &str) -> Ident {
    Ident {
        name: name.into(),
        span: D,
    }
}

fn mm(value: f64) -> Quantity {
    Quantity {
        value,
        unit: Some(UnitName {
            text: "mm".into(),
            span: D,
        }),
        span: D,
    }
}

/// Corner's five contact states, analysed over 10 demonstrations.
fn corner_analyses(seed: u64) -> Vec<(u8, ContactAnalysis)> {
    let world = worlds::builtin("corner").expect("corner");
    let demos = demonstrate(&world, 10, seed);
    let mut opts = ContactOptions {
        gravity: GravityLoad {
            tool_mass_kg: demos[0].1.tool_mass_kg,
            gravity_m_per_s2: demos[0].1.gravity_m_per_s2,
        },
        ..ContactOptions::default()
    };
    opts.configuration.position_noise_sigma_mm = world.spec.noise.position_mm;
    (1..=5u8)
        .map(|label| {
            let states: Vec<StateSamples<'_>> = demos
                .iter()
                .map(|(d, t)| StateSamples {
                    demo: &d.name,
                    samples: state(d, t, label),
                })
                .collect();
            let a = analyze_contact_state(&states, &opts).expect("analysed");
            (label, a)
        })
        .collect()
}

/// The subtask of one state: its comply block, its motion (a short path in
/// the surface standing in for the free-space planner's when the contact
/// analysis has none to say), its evidence.
fn subtask(label: u8, a: &ContactAnalysis) -> Guarded {
    let comply = comply_block(a)
        .expect("the evidence as printed yields bounds")
        .expect("a contact state has a comply block");
    let mut items = vec![Item::new(SubtaskItem::Comply(comply), D)];
    items.push(match motion(a) {
        Some(m) => Item::new(SubtaskItem::Move(m), D),
        None => Item::new(
            SubtaskItem::Path(Path {
                points: [[0.0, 0.0], [50.0, 0.0]]
                    .iter()
                    .map(|p| Vector {
                        components: p.to_vec(),
                        span: D,
                    })
                    .collect(),
                unit: Some(UnitName {
                    text: "mm".into(),
                    span: D,
                }),
                frame: Some(ident("surface")),
                buffer: mm(10.0),
                span: D,
            }),
            D,
        ),
    });
    items.push(Item::new(
        SubtaskItem::Evidence(Evidence {
            entries: evidence_entries(a).expect("finite numbers"),
            span: D,
        }),
        D,
    ));
    Guarded {
        name: ident(&format!("state_{label}")),
        body: Block::new(items, D),
    }
}

fn task(subtasks: Vec<Guarded>) -> File {
    File {
        leading: Vec::new(),
        task: Some(Task {
            name: ident("corner_contact"),
            body: Block::new(
                subtasks
                    .into_iter()
                    .map(|g| Item::new(TaskItem::Guarded(g), D))
                    .collect(),
                D,
            ),
            span: D,
        }),
        trailing: Vec::new(),
        span: D,
    }
}

/// The checks of a contact state alone: these fragments have no
/// `supervise`, `speed` or `until` (the task around them adds those), so
/// the codes about a whole task are left out.
fn fragment_checks(text: &str) -> Vec<phd_compiler::Diagnostic> {
    check_all(text, &Against::default())
        .into_iter()
        .filter(|d| !matches!(d.code, Code::MissingSupervise | Code::MotionCannotEnd))
        .collect()
}

fn codes(text: &str) -> Vec<Code> {
    fragment_checks(text).into_iter().map(|d| d.code).collect()
}

#[test]
fn every_corner_state_prints_parses_and_checks_against_its_own_evidence() {
    for seed in [3, 11] {
        let analyses = corner_analyses(seed);
        let file = task(analyses.iter().map(|(l, a)| subtask(*l, a)).collect());
        let text = phd_compiler::printer::print(&file);
        let parsed = phd_compiler::parse(&text);
        assert!(
            parsed.diagnostics.is_empty(),
            "{:?}\n{text}",
            parsed.diagnostics
        );
        assert_eq!(parsed.file, file, "parse(print(ast)) differs:\n{text}");
        let diagnostics = fragment_checks(&text);
        assert!(
            diagnostics.is_empty(),
            "seed {seed}: {:#?}\n{text}",
            diagnostics
        );
        // The frames the thesis's configurations call for (§3.4.2): corner's
        // ramp is ambiguous, its floor one surface, its corners edges.
        for (kind, count) in [
            ("comply in surface(normal", 2),
            ("comply in edge(direction", 3),
            ("move along direction", 4),
            ("stiffness across <=", 3),
        ] {
            assert_eq!(text.matches(kind).count(), count, "{kind}:\n{text}");
        }
        if seed == 3 {
            eprintln!("{text}");
        }
    }
}

/// Finds `AXIS OP VALUE N/mm` in the printed text and scales VALUE.
fn edit_bound(text: &str, axis_op: &str, factor: f64) -> String {
    let at = text.find(axis_op).expect("the bound is printed") + axis_op.len();
    let end = at + text[at..].find(" N/mm").expect("unit");
    let value: f64 = text[at..end].trim().parse().expect("a number");
    format!(
        "{}{}{}",
        &text[..at],
        format_args!(" {}", value * factor),
        &text[end..]
    )
}

#[test]
fn hand_edits_past_the_derived_bounds_are_e0306() {
    let analyses = corner_analyses(5);
    let (_, floor) = analyses.iter().find(|(l, _)| *l == 4).expect("state 4");
    let (_, edge) = analyses.iter().find(|(l, _)| *l == 3).expect("state 3");
    let text = phd_compiler::printer::print(&task(vec![subtask(4, floor), subtask(3, edge)]));
    assert!(codes(&text).is_empty(), "{text}");
    let e0306 = |t: &str| {
        codes(t)
            .iter()
            .filter(|c| **c == Code::StiffnessAgainstEvidence)
            .count()
    };
    // eq. 3.29 on the floor: y allowed twice as stiff as d and φ_max permit.
    assert_eq!(e0306(&edit_bound(&text, "y <=", 2.0)), 1);
    // eq. 3.26: x half as stiff as the buffer needs.
    assert_eq!(e0306(&edit_bound(&text, "x >=", 0.5)), 1);
    // eq. 3.33 on the edge: across 1.5 times too stiff: one report for the
    // one term written (it bounds y and z).
    assert_eq!(e0306(&edit_bound(&text, "across <=", 1.5)), 1);
    // Inside the 5 % rounding slack, and tightening, are not errors.
    assert_eq!(e0306(&edit_bound(&text, "y <=", 1.04)), 0);
    assert_eq!(e0306(&edit_bound(&text, "across <=", 0.5)), 0);
}
