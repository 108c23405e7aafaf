//! Checks of compliance: frames and their arguments, stiffness axes and
//! non-empty stiffness ranges (E0302), the nominal force, named directions.

use super::quantities::{FORCE, STIFFNESS};
use super::{Checker, FrameScope};
use crate::diagnostics::{Code, Diagnostic};
use crate::printer;
use crate::syntax::ast::*;
use crate::syntax::Span;
use std::collections::HashMap;

/// Frame kinds and the argument each needs (thesis §3.4.2: one constraint
/// surface is known by its normal, two constraints by the free direction).
const FRAMES: &[(&str, Option<&str>)] = &[
    ("world", None),
    ("tool", None),
    ("surface", Some("normal")),
    ("edge", Some("direction")),
];
const FRAME_ARGS: &[&str] = &["normal", "direction"];
/// Stiffness axes. In a surface frame y is the normal and x, z lie in the
/// surface (eq. 3.26, 3.29); `along` and `across` are the edge's free and
/// constrained directions (eq. 3.33).
const AXES: &[&str] = &["x", "y", "z", "normal", "along", "across"];

impl Checker {
    pub(super) fn frame(&mut self, frame: &Frame) -> FrameScope {
        let kinds: Vec<&str> = FRAMES.iter().map(|f| f.0).collect();
        let Some(&(kind, required)) = FRAMES.iter().find(|f| f.0 == frame.kind.name) else {
            self.unknown(&frame.kind, "frame", &kinds);
            return FrameScope::default();
        };
        let mut scope = FrameScope {
            kind: Some(kind.to_string()),
            ..FrameScope::default()
        };
        let mut seen = HashMap::new();
        for arg in &frame.args {
            match arg.name.name.as_str() {
                "normal" => scope.has_normal = true,
                "direction" => scope.has_direction = true,
                _ => {
                    self.unknown(&arg.name, "frame argument", FRAME_ARGS);
                    continue;
                }
            }
            let clause = if arg.name.name == "normal" {
                "`normal`"
            } else {
                "`direction`"
            };
            self.once(&mut seen, clause, arg.span, "the frame");
            self.direction_vector(&arg.vector, &format!("the frame's {}", arg.name.name));
        }
        if required == Some("normal") && !scope.has_normal
            || required == Some("direction") && !scope.has_direction
        {
            let arg = required.unwrap_or_default();
            self.report(
                Diagnostic::error(
                    Code::MissingArgument,
                    format!("a `{kind}` frame needs its `{arg}`"),
                )
                .with_label(frame.span, format!("no `{arg}` given"))
                .with_help(format!(
                    "write `{kind}({arg} [x, y, z])` with a unit vector"
                )),
            );
        }
        if required.is_none() && !frame.args.is_empty() {
            self.report(
                Diagnostic::error(
                    Code::UnknownIdentifier,
                    format!("the `{kind}` frame takes no arguments"),
                )
                .with_label(frame.args[0].span, "not an argument of this frame")
                .with_help(format!(
                    "write `{kind}` alone, or use `surface(normal ..)` / `edge(direction ..)`"
                )),
            );
        }
        scope
    }

    pub(super) fn comply_body(&mut self, comply: &Comply, scope: &FrameScope) {
        let mut seen = HashMap::new();
        // Per axis: the tightest lower and upper bounds, with where they are.
        let mut lower: HashMap<String, (f64, bool, Span)> = HashMap::new();
        let mut upper: HashMap<String, (f64, bool, Span)> = HashMap::new();
        for item in &comply.body.items {
            match &item.kind {
                ComplyItem::Stiffness(bounds) => {
                    for b in bounds {
                        if !AXES.contains(&b.axis.name.as_str()) {
                            self.unknown(&b.axis, "stiffness axis", AXES);
                            continue;
                        }
                        let Some(k) = self.positive(&b.value, "a stiffness", STIFFNESS, true)
                        else {
                            continue;
                        };
                        let axis = if b.axis.name == "normal" {
                            "y".to_string()
                        } else {
                            b.axis.name.clone()
                        };
                        let strict = matches!(b.comparison, Comparison::Lt | Comparison::Gt);
                        if matches!(
                            b.comparison,
                            Comparison::Ge | Comparison::Gt | Comparison::Eq
                        ) {
                            let e = lower.entry(axis.clone()).or_insert((k, strict, b.span));
                            if k > e.0 {
                                *e = (k, strict, b.span);
                            }
                        }
                        if matches!(
                            b.comparison,
                            Comparison::Le | Comparison::Lt | Comparison::Eq
                        ) {
                            let e = upper.entry(axis).or_insert((k, strict, b.span));
                            if k < e.0 {
                                *e = (k, strict, b.span);
                            }
                        }
                    }
                }
                ComplyItem::Force(f) => {
                    self.once(&mut seen, "nominal `force`", item.span, "`comply`");
                    self.positive(&f.magnitude, "the nominal force", FORCE, true);
                    match (&f.mode, &f.direction) {
                        (ForceMode::Into, Direction::Named(n)) => {
                            if scope.kind.as_deref() != Some(n.name.as_str()) {
                                let known: Vec<&str> = scope.kind.as_deref().into_iter().collect();
                                self.unknown(n, "constraint", &known);
                            }
                        }
                        (_, d) => self.direction(d, "the nominal force direction", scope),
                    }
                }
                ComplyItem::Error => {}
            }
        }
        let mut axes: Vec<&String> = lower.keys().filter(|a| upper.contains_key(*a)).collect();
        axes.sort();
        for axis in axes {
            let (lo, lo_strict, lo_span) = lower[axis];
            let (hi, hi_strict, hi_span) = upper[axis];
            if lo > hi || (lo == hi && (lo_strict || hi_strict)) {
                self.report(
                    Diagnostic::error(Code::EmptyStiffnessRange, format!("no stiffness along `{axis}` meets both bounds"))
                        .with_label(lo_span, format!("at least {} N/mm", printer::number(lo)))
                        .with_label(hi_span, format!("at most {} N/mm", printer::number(hi)))
                        .with_note(format!("the lower bound is {} N/mm above the upper bound", printer::number(lo - hi)))
                        .with_help("re-derive the bounds from the evidence (thesis eq. 3.26, 3.29, 3.33), or relax one"),
                );
            }
        }
    }

    /// A direction by vector (3D, unit) or by name (a frame axis).
    pub(super) fn direction(&mut self, d: &Direction, what: &str, scope: &FrameScope) {
        match d {
            Direction::Vector(v) => self.direction_vector(v, what),
            Direction::Named(n) => {
                let mut known = vec!["x", "y", "z"];
                if scope.has_normal {
                    known.push("normal");
                }
                if scope.has_direction {
                    known.push("direction");
                }
                if !known.contains(&n.name.as_str()) {
                    self.unknown(n, "direction", &known);
                }
            }
        }
    }
}
