//! Shared by the termination tests: a learned termination as a one-subtask
//! task, printed, parsed back and checked.

use phd_analysis::termination::{evidence_entries, until_clause, Termination};
use phd_compiler::syntax::ast::{
    Block, Direction, Evidence, File, Guarded, Ident, Item, MoveTarget, Quantity, SubtaskItem,
    Task, TaskItem, UnitName, Vector,
};
use phd_compiler::Span;

fn detached_ident(name: &str) -> Ident {
    Ident {
        name: name.into(),
        span: Span::DETACHED,
    }
}

/// A one-subtask task around a learned termination.
fn task_with(t: &Termination) -> File {
    let d = Span::DETACHED;
    let dir = match t {
        Termination::Condition {
            direction_world, ..
        }
        | Termination::Distance {
            direction_world, ..
        } => direction_world,
    };
    let items = vec![
        SubtaskItem::Move(phd_compiler::syntax::ast::Move {
            target: MoveTarget::Along(Direction::Vector(Vector {
                components: dir.iter().map(|c| (c * 1000.0).round() / 1000.0).collect(),
                span: d,
            })),
            span: d,
        }),
        SubtaskItem::Speed(Quantity {
            value: 20.0,
            unit: Some(UnitName {
                text: "mm/s".into(),
                span: d,
            }),
            span: d,
        }),
        SubtaskItem::Until(until_clause(t).expect("finite numbers")),
        SubtaskItem::Evidence(Evidence {
            entries: evidence_entries(t).expect("finite numbers"),
            span: d,
        }),
    ];
    File {
        leading: Vec::new(),
        task: Some(Task {
            name: detached_ident("learned"),
            body: Block::new(
                vec![Item::new(
                    TaskItem::Guarded(Guarded {
                        name: detached_ident("subtask"),
                        body: Block::new(items.into_iter().map(|k| Item::new(k, d)).collect(), d),
                    }),
                    d,
                )],
                d,
            ),
            span: d,
        }),
        trailing: Vec::new(),
        span: d,
    }
}

/// Prints, parses back to the same tree, and passes every check.
pub fn assert_prints_parses_and_checks(t: &Termination) -> String {
    let file = task_with(t);
    let text = phd_compiler::printer::print(&file);
    let parsed = phd_compiler::parse(&text);
    assert!(
        parsed.diagnostics.is_empty(),
        "{:?}\n{text}",
        parsed.diagnostics
    );
    assert_eq!(parsed.file, file, "{text}");
    // The task is this one subtask: no `supervise` around it (E0308).
    let diags: Vec<_> = phd_compiler::check::check_all(&text, &Default::default())
        .into_iter()
        .filter(|d| d.code != phd_compiler::Code::MissingSupervise)
        .collect();
    assert!(diags.is_empty(), "{diags:?}\n{text}");
    text
}
