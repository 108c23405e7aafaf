//! Quick fixes for the diagnostics whose cure the checker can name: a
//! direction normalised to unit length (E0301), a stiffness re-derived from
//! the subtask's evidence (E0306: eq. 3.26/3.29 on one surface, 3.33 on an
//! edge), and a termination threshold moved into (steady_max,
//! transition_min] (E0307, E0313: thesis §5.2 sets it at the smallest
//! transition maximum). Each fix is one text edit; applied, the subtask
//! checks clean on that code.

use phd_compiler::check::evidence::{derive, force_thresholds, StiffnessBounds};
use phd_compiler::diagnostics::{Code, Diagnostic};
use phd_compiler::plan::{FrameKind, Plan, Step, Subtask};
use phd_compiler::printer::number;
use phd_compiler::syntax::ast::{Comply, ComplyItem, File, Guarded, SubtaskItem, TaskItem};
use phd_compiler::syntax::build::{rounded, Measure, Rounding};
use phd_compiler::Span;

/// One edit that cures one diagnostic.
#[derive(Debug, Clone)]
pub struct Fix {
    pub title: String,
    /// The bytes replaced (empty: an insertion).
    pub span: Span,
    pub new_text: String,
    pub code: Code,
}

/// The fixes for `diagnostics` of `text`, one per edited range.
pub fn fixes(text: &str, diagnostics: &[&Diagnostic]) -> Vec<Fix> {
    let parsed = phd_compiler::parse(text);
    let plan = phd_compiler::plan::lower(&parsed.file, text).ok();
    let mut out: Vec<Fix> = Vec::new();
    for d in diagnostics {
        let at = d.primary_span();
        let fix = match (d.code, &plan) {
            (Code::NotUnitVector, _) => normalise(text, at),
            (Code::StiffnessAgainstEvidence, Some(plan)) => rederive(text, &parsed.file, plan, at),
            (Code::ThresholdBelowSteadyState | Code::ThresholdAboveTransition, Some(plan)) => {
                threshold(&parsed.file, plan, at)
            }
            _ => None,
        };
        let Some(fix) = fix else { continue };
        if !out.iter().any(|f| f.span.same_location(fix.span)) {
            out.push(Fix {
                code: d.code,
                ..fix
            });
        }
    }
    out
}

fn fix(title: String, span: Span, new_text: String) -> Option<Fix> {
    Some(Fix {
        title,
        span,
        new_text,
        code: Code::NotUnitVector, // replaced by the diagnostic's
    })
}

fn normalise(text: &str, at: Span) -> Option<Fix> {
    let fixed = normalised(text.get(at.range())?)?;
    fix(format!("normalise to {fixed}"), at, fixed)
}

/// `[0, 0, -2]` as the unit vector `[0, 0, -1]`, to the analysis's 3 decimals.
pub fn normalised(vector: &str) -> Option<String> {
    let inner = vector.trim().strip_prefix('[')?.strip_suffix(']')?;
    let v: Vec<f64> = inner
        .split(',')
        .map(|c| c.trim().parse().ok())
        .collect::<Option<_>>()?;
    let norm = v.iter().map(|x| x * x).sum::<f64>().sqrt();
    if norm == 0.0 || !norm.is_finite() {
        return None;
    }
    let parts: Vec<String> = v
        .iter()
        .map(|x| rounded(x / norm, Measure::Direction, Rounding::Nearest).map(number))
        .collect::<Result<_, _>>()
        .ok()?;
    Some(format!("[{}]", parts.join(", ")))
}

/// The subtask whose statement holds byte `at`, with its lowering.
fn subtask_at<'a>(file: &'a File, plan: &'a Plan, at: Span) -> Option<(&'a Guarded, &'a Subtask)> {
    let g = file
        .task
        .iter()
        .flat_map(|t| &t.body.items)
        .find_map(|i| match &i.kind {
            TaskItem::Guarded(g) if i.span.contains(at.start) => Some(g),
            _ => None,
        })?;
    let s = plan.steps.iter().find_map(|s| match s {
        Step::Subtask(s) if s.name == g.name.name => Some(s),
        _ => None,
    })?;
    Some((g, s))
}

fn comply_of(g: &Guarded) -> Option<&Comply> {
    g.body.items.iter().find_map(|i| match &i.kind {
        SubtaskItem::Comply(c) => Some(c),
        _ => None,
    })
}

/// A stiffness bound rounded outwards to the number policy's 4 significant
/// digits, so the printed bound still satisfies its inequality.
fn term(axis: &str, op: &str, k: Option<f64>) -> Option<String> {
    let rounding = if op == ">=" {
        Rounding::Up
    } else {
        Rounding::Down
    };
    let k = rounded(k?, Measure::Stiffness, rounding).ok()?;
    Some(format!("{axis} {op} {} N/mm", number(k)))
}

/// The terms the analysis writes for these bounds (grammar/LANGUAGE.md's
/// axis names): x, z from eq. 3.26 and y from 3.29 on a surface; `across`
/// from 3.33 on an edge.
fn terms(frame: FrameKind, b: &StiffnessBounds) -> Vec<String> {
    let k = |r: Option<phd_compiler::check::evidence::Bound>| r.map(|b| b.stiffness_n_per_mm);
    let wanted = match frame {
        FrameKind::Edge => vec![("across", "<=", k(b.y.at_most))],
        _ => vec![
            ("x", ">=", k(b.x.at_least)),
            ("y", "<=", k(b.y.at_most)),
            ("z", ">=", k(b.z.at_least)),
        ],
    };
    wanted
        .into_iter()
        .filter_map(|(axis, op, v)| term(axis, op, v))
        .collect()
}

/// Replaces the subtask's `stiffness` statement by the one its evidence
/// implies (or inserts it at the top of the `comply` block).
fn rederive(text: &str, file: &File, plan: &Plan, at: Span) -> Option<Fix> {
    let (g, s) = subtask_at(file, plan, at)?;
    let (c, comply) = (s.compliance.as_ref()?, comply_of(g)?);
    let bounds = derive(c, comply.frame.args.len() > 1, &s.evidence)?;
    let terms = terms(c.frame, &bounds);
    if terms.is_empty() {
        return None;
    }
    let statement = format!("stiffness {}", terms.join(", "));
    let title = format!("re-derive from the evidence: {statement}");
    let existing = comply
        .body
        .items
        .iter()
        .find(|i| matches!(i.kind, ComplyItem::Stiffness(_)));
    match existing {
        Some(item) => fix(title, item.span, statement),
        None => {
            let open = comply.body.span.start as usize + 1;
            let line_start = text[..open].rfind('\n').map_or(0, |i| i + 1);
            let indent: String = text[line_start..]
                .chars()
                .take_while(|c| *c == ' ')
                .collect();
            let new_text = format!("\n{indent}  {statement}");
            fix(title, Span::new(open..open), new_text)
        }
    }
}

/// Sets a force threshold to the smallest transition maximum, when that
/// lies above the steady-state maximum (else no threshold fits).
fn threshold(file: &File, plan: &Plan, at: Span) -> Option<Fix> {
    let (g, s) = subtask_at(file, plan, at)?;
    let transition = *s.evidence.get("transition_min")?;
    if s.evidence
        .get("steady_max")
        .is_some_and(|m| transition <= *m)
    {
        return None;
    }
    let (_, span) = force_thresholds(g)
        .into_iter()
        .find(|(_, span)| span.same_location(at))?;
    let value = rounded(transition, Measure::Force, Rounding::Nearest).ok()?;
    fix(
        format!(
            "set the threshold to transition_min, {} N (thesis §5.2)",
            number(value)
        ),
        span,
        format!("{} N", number(value)),
    )
}
