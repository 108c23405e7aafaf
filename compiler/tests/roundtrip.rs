//! parse(print(ast)) == ast over generated trees, and printing is a fixed
//! point. Spans compare equal by design, so this compares content. The
//! printer also matches, byte for byte, the one it replaced
//! (support/printer_reference.rs) on those trees and on every script here.

#[path = "support/printer_reference.rs"]
mod reference;

use phd_compiler::printer::print;
use phd_compiler::syntax::ast::*;
use phd_compiler::syntax::{is_keyword, Span};
use proptest::collection::vec;
use proptest::option;
use proptest::prelude::*;

const S: Span = Span::DETACHED;

fn name() -> impl Strategy<Value = String> {
    "[a-z_][a-z0-9_]{0,8}".prop_filter("not a keyword", |s| !is_keyword(s))
}

fn ident() -> impl Strategy<Value = Ident> {
    name().prop_map(|name| Ident { name, span: S })
}

fn word() -> impl Strategy<Value = Ident> {
    let keyword = prop_oneof![Just("buffer"), Just("along"), Just("tool")];
    prop_oneof![
        ident(),
        keyword.prop_map(|k| Ident {
            name: k.into(),
            span: S
        })
    ]
}

fn number() -> impl Strategy<Value = f64> {
    prop_oneof![
        (-1000i32..1000).prop_map(f64::from),
        (-1e4f64..1e4),
        // Printed `0`, read back as +0, which compares equal.
        Just(-0.0),
        any::<f64>().prop_filter("finite", |v| v.is_finite()),
    ]
}

fn unit() -> impl Strategy<Value = Option<UnitName>> {
    option::of((name(), option::of(name())).prop_map(|(a, b)| {
        UnitName {
            text: match b {
                Some(b) => format!("{a}/{b}"),
                None => a,
            }
            .into(),
            span: S,
        }
    }))
}

fn quantity() -> impl Strategy<Value = Quantity> {
    (number(), unit()).prop_map(|(value, unit)| Quantity {
        value,
        unit,
        span: S,
    })
}

fn vector() -> impl Strategy<Value = Vector> {
    vec(number(), 0..4).prop_map(|components| Vector {
        components,
        span: S,
    })
}

fn vector_quantity() -> impl Strategy<Value = VectorQuantity> {
    (vector(), unit()).prop_map(|(vector, unit)| VectorQuantity {
        vector,
        unit,
        span: S,
    })
}

fn comparison() -> impl Strategy<Value = Comparison> {
    prop_oneof![
        Just(Comparison::Lt),
        Just(Comparison::Le),
        Just(Comparison::Gt),
        Just(Comparison::Ge)
    ]
}

fn direction() -> impl Strategy<Value = Direction> {
    prop_oneof![
        vector().prop_map(Direction::Vector),
        ident().prop_map(Direction::Named)
    ]
}

fn block_comment() -> impl Strategy<Value = Comment> {
    "[a-z \n*/]{0,12}".prop_map(|t| Comment {
        kind: CommentKind::Block,
        // A block comment ends at its first `*/`.
        text: format!("/*{}*/", t.replace("*/", "* /")),
        span: S,
    })
}

fn line_comment() -> impl Strategy<Value = Comment> {
    "[a-z /*]{0,12}".prop_map(|t| Comment {
        kind: CommentKind::Line,
        text: format!("//{}", t.trim_end()),
        span: S,
    })
}

fn comment() -> impl Strategy<Value = Comment> {
    prop_oneof![block_comment(), line_comment()]
}

/// Comments after code on one line: block comments, then at most one line comment.
fn same_line() -> impl Strategy<Value = Vec<Comment>> {
    (vec(block_comment(), 0..2), option::of(line_comment())).prop_map(|(mut v, l)| {
        v.extend(l);
        v
    })
}

fn trivia() -> impl Strategy<Value = Trivia> {
    (vec(comment(), 0..2), same_line()).prop_map(|(leading, trailing)| Trivia { leading, trailing })
}

fn item<K: std::fmt::Debug>(kind: impl Strategy<Value = K>) -> impl Strategy<Value = Item<K>> {
    (kind, trivia()).prop_map(|(kind, comments)| Item {
        kind,
        comments,
        span: S,
    })
}

fn block<K: std::fmt::Debug + Clone>(
    kind: impl Strategy<Value = K>,
    max: usize,
) -> impl Strategy<Value = Block<K>> {
    (vec(item(kind), 0..max), same_line(), vec(comment(), 0..2)).prop_map(
        |(items, opening, dangling)| Block {
            items,
            opening,
            dangling,
            span: S,
        },
    )
}

fn predicate() -> impl Strategy<Value = Predicate> {
    let signal = prop_oneof![Just(Signal::Force), Just(Signal::Velocity)];
    let kind = prop_oneof![
        (
            signal,
            option::of(direction()),
            comparison(),
            quantity(),
            option::of(quantity())
        )
            .prop_map(|(signal, direction, comparison, threshold, after)| {
                PredicateKind::Component {
                    signal,
                    direction,
                    comparison,
                    threshold,
                    after,
                }
            }),
        (comparison(), quantity()).prop_map(|(comparison, threshold)| PredicateKind::Distance {
            comparison,
            threshold
        }),
        (comparison(), quantity()).prop_map(|(comparison, threshold)| PredicateKind::Time {
            comparison,
            threshold
        }),
        (quantity(), vector_quantity())
            .prop_map(|(radius, center)| PredicateKind::Within { radius, center }),
    ];
    kind.prop_map(|kind| Predicate { kind, span: S })
}

fn comply_item() -> impl Strategy<Value = ComplyItem> {
    let op = prop_oneof![comparison(), Just(Comparison::Eq)];
    let bound = (word(), op, quantity()).prop_map(|(axis, comparison, value)| StiffnessBound {
        axis,
        comparison,
        value,
        span: S,
    });
    let mode = prop_oneof![Just(ForceMode::Along), Just(ForceMode::Into)];
    prop_oneof![
        vec(bound, 1..4).prop_map(ComplyItem::Stiffness),
        (quantity(), mode, direction()).prop_map(|(magnitude, mode, direction)| ComplyItem::Force(
            NominalForce {
                magnitude,
                mode,
                direction,
                span: S
            }
        )),
    ]
}

fn recovery() -> impl Strategy<Value = Recovery> {
    let target = prop_oneof![
        (quantity(), any::<bool>(), direction()).prop_map(|(distance, reversed, direction)| {
            RetractTarget::Along {
                distance,
                reversed,
                direction,
            }
        }),
        vector_quantity().prop_map(RetractTarget::To),
        ident().prop_map(RetractTarget::Named),
    ];
    let retract = (target, quantity()).prop_map(|(target, speed)| {
        RecoveryItem::Retract(Retract {
            target,
            speed,
            span: S,
        })
    });
    let grip = prop_oneof![Just(GripAction::Open), Just(GripAction::Close)];
    let item = prop_oneof![
        retract,
        grip.prop_map(|action| RecoveryItem::Grip(Grip { action, span: S })),
        quantity().prop_map(RecoveryItem::Wait),
        Just(RecoveryItem::Stop),
    ];
    block(item, 4).prop_map(|body| Recovery { body, span: S })
}

fn subtask_item() -> impl Strategy<Value = SubtaskItem> {
    let arg = (ident(), vector()).prop_map(|(name, vector)| FrameArg {
        name,
        vector,
        span: S,
    });
    let kind = prop_oneof![
        ident(),
        Just(Ident {
            name: "tool".into(),
            span: S
        })
    ];
    let frame = (kind, vec(arg, 0..3)).prop_map(|(kind, args)| Frame {
        kind,
        args,
        span: S,
    });
    let comply = (frame, block(comply_item(), 3))
        .prop_map(|(frame, body)| SubtaskItem::Comply(Comply { frame, body }));
    let path = (
        vec(vector(), 0..30),
        unit(),
        option::of(ident()),
        quantity(),
    )
        .prop_map(|(points, unit, frame, buffer)| {
            SubtaskItem::Path(Path {
                points,
                unit,
                frame,
                buffer,
                span: S,
            })
        });
    let target = prop_oneof![
        direction().prop_map(MoveTarget::Along),
        (vector_quantity(), option::of(ident()))
            .prop_map(|(point, frame)| MoveTarget::To { point, frame }),
    ];
    let entry = (
        word(),
        prop_oneof![
            quantity().prop_map(EvidenceValue::Scalar),
            vector_quantity().prop_map(EvidenceValue::Vector)
        ],
    )
        .prop_map(|(key, value)| EvidenceEntry {
            key,
            value,
            span: S,
        });
    prop_oneof![
        comply,
        path,
        target.prop_map(|target| SubtaskItem::Move(Move { target, span: S })),
        quantity().prop_map(SubtaskItem::Speed),
        vec(predicate(), 1..6).prop_map(|predicates| SubtaskItem::Until(Until {
            predicates,
            span: S
        })),
        vec(entry, 0..12).prop_map(|entries| SubtaskItem::Evidence(Evidence { entries, span: S })),
        recovery().prop_map(SubtaskItem::Recovery),
        quantity().prop_map(|distance| SubtaskItem::Limit(SubtaskLimit { distance, span: S })),
    ]
}

fn task_item() -> impl Strategy<Value = TaskItem> {
    let limit = (
        prop_oneof![Just(Signal::Force), Just(Signal::Velocity)],
        comparison(),
        quantity(),
    )
        .prop_map(|(signal, comparison, threshold)| Limit::Bound {
            signal,
            comparison,
            threshold,
        });
    let workspace = (vector(), vector(), unit()).prop_map(|(min, max, unit)| Limit::Workspace {
        min,
        max,
        unit,
    });
    let limit = prop_oneof![3 => limit, 1 => workspace];
    let grip = prop_oneof![Just(GripAction::Open), Just(GripAction::Close)];
    prop_oneof![
        word().prop_map(TaskItem::Robot),
        (ident(), vector_quantity())
            .prop_map(|(name, offset)| TaskItem::Tool(Tool { name, offset })),
        block(limit, 3).prop_map(TaskItem::Supervise),
        (ident(), block(subtask_item(), 6))
            .prop_map(|(name, body)| TaskItem::Guarded(Guarded { name, body })),
        grip.prop_map(|action| TaskItem::Grip(Grip { action, span: S })),
        recovery().prop_map(TaskItem::Recovery),
    ]
}

fn file() -> impl Strategy<Value = File> {
    (
        vec(comment(), 0..2),
        ident(),
        block(task_item(), 6),
        vec(comment(), 0..2),
    )
        .prop_map(|(leading, name, body, trailing)| File {
            leading,
            task: Some(Task {
                name,
                body,
                span: S,
            }),
            trailing,
            span: S,
        })
}

proptest! {
    // 256 cases by default; PROPTEST_CASES=100000 for a long run.

    #[test]
    fn parse_of_print_is_the_tree(ast in file()) {
        let text = print(&ast);
        prop_assert_eq!(&text, &reference::print(&ast));
        let parsed = phd_compiler::parse(&text);
        prop_assert!(parsed.diagnostics.is_empty(), "{text}\n{:?}", parsed.diagnostics);
        prop_assert_eq!(&parsed.file, &ast, "{}", text);
        prop_assert_eq!(print(&parsed.file), text);
    }
}

fn scripts(dir: &std::path::Path, out: &mut Vec<std::path::PathBuf>) {
    for e in std::fs::read_dir(dir).into_iter().flatten().flatten() {
        let (p, name) = (e.path(), e.file_name());
        if p.is_dir() && name != "target" && name != ".git" {
            scripts(&p, out);
        } else if p.extension().is_some_and(|x| x == "phd") {
            out.push(p);
        }
    }
}

/// Every script of the repository, clean or not (error nodes print as
/// `/* unparsed */`), and one with lines past the width.
#[test]
fn printer_matches_the_reference_on_every_script() {
    let mut paths = Vec::new();
    scripts(
        &std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join(".."),
        &mut paths,
    );
    assert!(paths.len() >= 50, "found only {} scripts", paths.len());
    let mut sources: Vec<String> = paths
        .iter()
        .map(|p| std::fs::read_to_string(p).unwrap_or_else(|e| panic!("{}: {e}", p.display())))
        .collect();
    let long = (0..30)
        .map(|i| format!("[{i}.25, 1, 2]"))
        .collect::<Vec<_>>()
        .join(", ");
    sources.push(format!(
        "task t {{ guarded g {{ path [{long}] mm buffer 1 mm // why\n until force > 1 N or \
         distance > 2 mm or time > 30 s or within 1 mm of [1, 2, 3] mm or velocity < 1 mm/s\n \
         evidence {{ demos 10, misalignment 1.5 deg, f_max 12 N, mu 0.66, start [1, 2, 3] mm, x 1 }} }} }}\n"
    ));
    for source in &sources {
        let parsed = phd_compiler::parse(source);
        assert_eq!(
            print(&parsed.file),
            reference::print(&parsed.file),
            "{source}"
        );
    }
}
