//! The number policy of the tree builder, checked on the printed text: a
//! number built for a measure prints with at most that measure's decimals
//! (or significant digits), lies on the side of the value its rounding asks
//! for and within one step of it, never prints as `-0`, and reads back as
//! the same tree.

use phd_compiler::printer::print;
use phd_compiler::syntax::ast::*;
use phd_compiler::syntax::build::{
    self, block, bound, direction, item, rounded, BuildError, Measure, Rounding,
};
use phd_compiler::Span;
use proptest::prelude::*;

const MEASURES: [Measure; 8] = [
    Measure::Direction,
    Measure::Number,
    Measure::Length,
    Measure::Force,
    Measure::Stiffness,
    Measure::Speed,
    Measure::Angle,
    Measure::Time,
];

/// The resolution LANGUAGE.md gives each measure: decimals, or (for
/// stiffness) significant digits.
fn decimals(m: Measure) -> Option<usize> {
    match m {
        Measure::Direction | Measure::Number | Measure::Length | Measure::Time => Some(3),
        Measure::Force | Measure::Speed | Measure::Angle => Some(2),
        Measure::Stiffness => None,
    }
}

/// Digits after the decimal point, and significant digits, of a printed
/// decimal (the printer never uses an exponent).
fn digits(text: &str) -> (usize, usize) {
    let t = text.trim_start_matches('-');
    let after = t.split_once('.').map_or(0, |(_, f)| f.len());
    let significant = t
        .replace('.', "")
        .trim_start_matches('0')
        .trim_end_matches('0')
        .len();
    (after, significant)
}

/// The step of the grid `v` was rounded on.
fn step(m: Measure, v: f64) -> f64 {
    match decimals(m) {
        Some(d) => 10f64.powi(-(d as i32)),
        None if v == 0.0 => 0.0,
        None => 10f64.powi(v.abs().log10().floor() as i32 - 3),
    }
}

/// One `speed` statement, printed: the printer's text for `q`.
fn printed(q: Quantity) -> String {
    let file = file(vec![item(SubtaskItem::Speed(q))]);
    let text = print(&file);
    let line = text
        .lines()
        .find_map(|l| l.trim().strip_prefix("speed "))
        .expect("a speed line")
        .to_string();
    line.split(' ').next().unwrap_or_default().to_string()
}

fn file(items: Vec<Item<SubtaskItem>>) -> File {
    File {
        leading: Vec::new(),
        task: Some(Task {
            name: build::ident("t"),
            body: block(vec![item(TaskItem::Guarded(Guarded {
                name: build::ident("g"),
                body: block(items),
            }))]),
            span: Span::DETACHED,
        }),
        trailing: Vec::new(),
        span: Span::DETACHED,
    }
}

fn rounding() -> impl Strategy<Value = Rounding> {
    prop_oneof![
        Just(Rounding::Nearest),
        Just(Rounding::Up),
        Just(Rounding::Down)
    ]
}

fn value() -> impl Strategy<Value = f64> {
    prop_oneof![
        -1e4f64..1e4,
        -1.0f64..1.0,
        (-100i32..100).prop_map(|i| f64::from(i) / 100.0),
        Just(-0.0),
        Just(-1e-9),
    ]
}

proptest! {
    #[test]
    fn a_built_number_prints_at_its_resolution_on_its_side(
        v in value(),
        m in (0..MEASURES.len()).prop_map(|i| MEASURES[i]),
        r in rounding(),
    ) {
        let q = bound(v, m, r).expect("finite");
        let text = printed(q.clone());
        prop_assert!(text != "-0", "{v} printed {text}");
        let (after, significant) = digits(&text);
        match decimals(m) {
            Some(d) => prop_assert!(after <= d, "{v} as {m:?}: {text}"),
            None => prop_assert!(significant <= 4, "{v} as {m:?}: {text}"),
        }
        let back: f64 = text.parse().expect("a decimal");
        prop_assert_eq!(back, q.value);
        let s = step(m, v);
        let slack = 1e-9 * v.abs().max(1.0);
        match r {
            Rounding::Nearest => prop_assert!((back - v).abs() <= s / 2.0 + slack, "{v} -> {back}"),
            Rounding::Up => prop_assert!(back >= v - slack && back - v <= s + slack, "{v} -> {back}"),
            Rounding::Down => prop_assert!(back <= v + slack && v - back <= s + slack, "{v} -> {back}"),
        }
        prop_assert_eq!(q.unit.map(|u| u.text.into_owned()), m.unit().map(str::to_string));
    }

    #[test]
    fn a_built_direction_is_a_unit_vector_that_reads_back(
        x in -1.0f64..1.0, y in -1.0f64..1.0, z in -1.0f64..1.0,
    ) {
        prop_assume!((x * x + y * y + z * z).sqrt() > 1e-6);
        let d = direction(&[x, y, z]).expect("non-zero");
        let norm = d.components.iter().map(|c| c * c).sum::<f64>().sqrt();
        // Three components each within 0.0005: the norm within 0.00087.
        prop_assert!((norm - 1.0).abs() < 1e-3, "{:?}", d.components);
        let f = file(vec![item(SubtaskItem::Move(Move {
            target: MoveTarget::Along(Direction::Vector(d)),
            span: Span::DETACHED,
        }))]);
        let text = print(&f);
        prop_assert!(!text.contains("-0,") && !text.contains("-0]"), "{text}");
        let parsed = phd_compiler::parse(&text);
        prop_assert!(parsed.diagnostics.is_empty(), "{:?}", parsed.diagnostics);
        prop_assert_eq!(parsed.file, f);
    }
}

#[test]
fn non_finite_numbers_do_not_enter_the_tree() {
    for v in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
        for m in MEASURES {
            assert_eq!(
                build::quantity(v, m).map(|_| ()).map_err(|e| match e {
                    BuildError::NotFinite { measure, .. } => measure,
                    BuildError::NoDirection => Measure::Direction,
                }),
                Err(m),
                "{v} as {m:?}"
            );
        }
        assert_eq!(direction(&[v, 0.0, 1.0]), Err(BuildError::NoDirection));
        assert!(build::path([[0.0, v].as_slice()], None, 1.0).is_err());
        assert!(rounded(v, Measure::Length, Rounding::Up).is_err());
    }
    assert_eq!(direction(&[0.0, 0.0, 0.0]), Err(BuildError::NoDirection));
}

/// The committed scripts once said `force along [1, -0, -0]`: a component
/// that rounds to zero from below prints as `0`.
#[test]
fn a_direction_with_tiny_negative_components_prints_without_minus_zero() {
    let d = direction(&[1.0, -0.0004, -0.0001]).expect("non-zero");
    let f = file(vec![item(SubtaskItem::Move(Move {
        target: MoveTarget::Along(Direction::Vector(d)),
        span: Span::DETACHED,
    }))]);
    assert!(print(&f).contains("move along [1, 0, 0]"), "{}", print(&f));
}

/// The printer alone (a tree not from the builder, e.g. a parsed `-0`)
/// writes zero as `0`.
#[test]
fn the_printer_writes_negative_zero_as_zero() {
    let q = Quantity {
        value: -0.0,
        unit: build::quantity(1.0, Measure::Speed).expect("finite").unit,
        span: Span::DETACHED,
    };
    assert_eq!(printed(q), "0");
}
