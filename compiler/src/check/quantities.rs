//! Checks of quantities and vectors: units fit their place (E0201–E0203),
//! directions are 3D unit vectors (E0301, E0303), values lie in range
//! (E0304).

use super::Checker;
use crate::diagnostics::{Code, Diagnostic};
use crate::printer;
use crate::syntax::ast::{Quantity, UnitName, Vector};
use crate::syntax::Span;
use crate::units::{Dimension, Unit};

/// How far a direction's norm may be from 1: people write directions to
/// two decimals (thesis Fig. 4.10 does too), which is good to about 1 %
/// (the analysis writes three, grammar/LANGUAGE.md).
pub const UNIT_VECTOR_TOLERANCE: f64 = 0.02;

/// What a place in the script expects of a number.
#[derive(Debug, Clone, Copy)]
pub enum Expect {
    /// One of these dimensions, with a unit.
    Dimension(&'static [Dimension]),
    /// A pure number: a count or a ratio.
    Dimensionless,
}

pub const LENGTH: Expect = Expect::Dimension(&[Dimension::Length]);
pub const FORCE: Expect = Expect::Dimension(&[Dimension::Force]);
pub const STIFFNESS: Expect = Expect::Dimension(&[Dimension::Stiffness]);
pub const VELOCITY: Expect = Expect::Dimension(&[Dimension::Velocity]);
pub const ANGLE: Expect = Expect::Dimension(&[Dimension::Angle]);
pub const TIME: Expect = Expect::Dimension(&[Dimension::Time]);
pub const FORCE_OR_VELOCITY: Expect = Expect::Dimension(&[Dimension::Force, Dimension::Velocity]);

fn describe(dims: &[Dimension]) -> String {
    dims.iter()
        .map(|d| d.to_string())
        .collect::<Vec<_>>()
        .join(" or ")
}

fn units_of(dims: &[Dimension]) -> String {
    dims.iter()
        .flat_map(|&d| Unit::of(d))
        .collect::<Vec<_>>()
        .join(", ")
}

impl Checker {
    /// Checks the unit of a number at `span` (the number and its unit) and
    /// returns the value in base units when the unit fits.
    pub(super) fn unit(
        &mut self,
        value: f64,
        unit: &Option<UnitName>,
        span: Span,
        what: &str,
        expect: Expect,
    ) -> Option<f64> {
        match (expect, unit) {
            (Expect::Dimensionless, None) => Some(value),
            (Expect::Dimensionless, Some(u)) => {
                self.report(
                    Diagnostic::error(Code::WrongUnit, format!("{what} takes no unit"))
                        .with_label(u.span, format!("`{}` given here", u.text))
                        .with_help(format!(
                            "{what} is a plain number: write `{}`",
                            printer::number(value)
                        )),
                );
                None
            }
            (Expect::Dimension(dims), None) => {
                // Vectors pass NaN: their unit follows the closing bracket.
                let shown = if value.is_nan() {
                    "[..]".to_string()
                } else {
                    printer::number(value)
                };
                let example = Unit::base(dims[0]).symbol();
                self.report(
                    Diagnostic::error(Code::MissingUnit, format!("{what} has no unit"))
                        .with_label(span, format!("{} needs a unit", describe(dims)))
                        .with_help(format!(
                            "write it with its unit, e.g. `{shown} {example}`; units of {}: {}",
                            describe(dims),
                            units_of(dims)
                        )),
                );
                None
            }
            (Expect::Dimension(dims), Some(u)) => match Unit::parse(&u.text) {
                None => {
                    let near = Unit::all()
                        .into_iter()
                        .find(|k| k.eq_ignore_ascii_case(&u.text));
                    let typo = crate::diagnostics::suggest::closest(&u.text, Unit::all());
                    let help = match (near, typo) {
                        (Some(k), _) => format!("units are case-sensitive: did you mean `{k}`?"),
                        (None, Some(k)) => format!(
                            "did you mean `{k}`? known units: {}",
                            Unit::all().join(", ")
                        ),
                        (None, None) => format!("known units: {}", Unit::all().join(", ")),
                    };
                    self.report(
                        Diagnostic::error(Code::UnknownUnit, format!("unknown unit `{}`", u.text))
                            .with_label(u.span, "not a unit phd knows")
                            .with_help(help),
                    );
                    None
                }
                Some(unit) if !dims.contains(&unit.dimension()) => {
                    self.report(
                        Diagnostic::error(
                            Code::WrongUnit,
                            format!(
                                "{what} needs {}, but `{}` is {}",
                                describe(dims),
                                u.text,
                                unit.dimension()
                            ),
                        )
                        .with_label(u.span, format!("{} unit", unit.dimension()))
                        .with_help(format!(
                            "units of {}: {}",
                            describe(dims),
                            units_of(dims)
                        )),
                    );
                    None
                }
                Some(unit) => Some(unit.to_base(value)),
            },
        }
    }

    pub(super) fn quantity(&mut self, q: &Quantity, what: &str, expect: Expect) -> Option<f64> {
        self.unit(q.value, &q.unit, q.span, what, expect)
    }

    /// A quantity that must be positive (or, with `allow_zero`, not negative).
    pub(super) fn positive(
        &mut self,
        q: &Quantity,
        what: &str,
        expect: Expect,
        allow_zero: bool,
    ) -> Option<f64> {
        let v = self.quantity(q, what, expect)?;
        let bad = if allow_zero { v < 0.0 } else { v <= 0.0 };
        if bad {
            let need = if allow_zero {
                "zero or more"
            } else {
                "more than zero"
            };
            self.report(
                Diagnostic::error(Code::OutOfRange, format!("{what} must be {need}"))
                    .with_label(q.span, format!("{} is out of range", printer::quantity(q)))
                    .with_help(format!("give {what} a value {need}")),
            );
            return None;
        }
        Some(v)
    }

    /// A vector of `dims` components (one of them).
    pub(super) fn dimension(&mut self, v: &Vector, what: &str, dims: &[usize]) -> bool {
        let n = v.components.len();
        if dims.contains(&n) {
            return true;
        }
        let want = dims
            .iter()
            .map(|d| format!("{d}"))
            .collect::<Vec<_>>()
            .join(" or ");
        self.report(
            Diagnostic::error(
                Code::WrongDimension,
                format!("{what} needs {want} components, not {n}"),
            )
            .with_label(v.span, format!("{n} components"))
            .with_help(format!(
                "write {what} as [{}]",
                ["x", "y", "z"][..dims[dims.len() - 1].min(3)].join(", ")
            )),
        );
        false
    }

    /// A direction: three components and a norm of 1 (E0303, E0301).
    pub(super) fn direction_vector(&mut self, v: &Vector, what: &str) {
        if !self.dimension(v, what, &[3]) {
            return;
        }
        let norm = v.components.iter().map(|c| c * c).sum::<f64>().sqrt();
        if (norm - 1.0).abs() <= UNIT_VECTOR_TOLERANCE {
            return;
        }
        let help = if norm > 1e-9 {
            let unit: Vec<String> = v
                .components
                .iter()
                .map(|c| printer::number((c / norm * 1000.0).round() / 1000.0))
                .collect();
            format!("normalise it: [{}]", unit.join(", "))
        } else {
            "a direction cannot be zero: give the axis it points along".to_string()
        };
        self.report(
            Diagnostic::error(Code::NotUnitVector, format!("{what} is not a unit vector"))
                .with_label(v.span, format!("its length is {norm:.4}"))
                .with_note(format!(
                    "directions must have length 1 within {UNIT_VECTOR_TOLERANCE}"
                ))
                .with_help(help),
        );
    }
}
