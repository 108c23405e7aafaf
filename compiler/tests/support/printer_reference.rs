//! The printer as it was before it wrote in place (kept verbatim but for
//! the paths): the reference the printer must match byte for byte.

#![allow(dead_code)]

use phd_compiler::syntax::ast::*;
use std::fmt::Write;

/// The column limit past which long statements are broken.
pub const WIDTH: usize = 100;

/// Prints a file. A tree with error nodes prints them as `/* unparsed */`;
/// callers format only trees that parsed cleanly.
pub fn print(file: &File) -> String {
    let mut p = Printer::default();
    for c in &file.leading {
        p.line(&c.text);
    }
    if let Some(task) = &file.task {
        p.task(task);
    }
    for c in &file.trailing {
        p.line(&c.text);
    }
    p.out
}

#[derive(Default)]
struct Printer {
    out: String,
    indent: usize,
}

pub fn number(v: f64) -> String {
    if v == 0.0 {
        return "0".to_string();
    }
    format!("{v}")
}

pub(crate) fn vector(v: &Vector) -> String {
    let parts: Vec<String> = v.components.iter().map(|&c| number(c)).collect();
    format!("[{}]", parts.join(", "))
}

fn with_unit(base: String, unit: &Option<UnitName>) -> String {
    match unit {
        Some(u) => format!("{base} {}", u.text),
        None => base,
    }
}

pub(crate) fn quantity(q: &Quantity) -> String {
    with_unit(number(q.value), &q.unit)
}

pub(crate) fn vector_quantity(v: &VectorQuantity) -> String {
    with_unit(vector(&v.vector), &v.unit)
}

pub(crate) fn comparison(c: Comparison) -> &'static str {
    match c {
        Comparison::Lt => "<",
        Comparison::Le => "<=",
        Comparison::Gt => ">",
        Comparison::Ge => ">=",
        Comparison::Eq => "=",
    }
}

pub(crate) fn direction(d: &Direction) -> String {
    match d {
        Direction::Vector(v) => vector(v),
        Direction::Named(n) => n.name.clone(),
    }
}

pub(crate) fn predicate(p: &Predicate) -> String {
    match &p.kind {
        PredicateKind::Component {
            signal,
            direction: dir,
            comparison: c,
            threshold,
            after,
        } => {
            let signal = match signal {
                Signal::Force => "force",
                Signal::Velocity => "velocity",
            };
            let along = dir
                .as_ref()
                .map(|d| format!(" along {}", direction(d)))
                .unwrap_or_default();
            let after = after
                .as_ref()
                .map(|a| format!(" after {}", quantity(a)))
                .unwrap_or_default();
            format!(
                "{signal}{along} {} {}{after}",
                comparison(*c),
                quantity(threshold)
            )
        }
        PredicateKind::Distance {
            comparison: c,
            threshold,
        } => {
            format!("distance {} {}", comparison(*c), quantity(threshold))
        }
        PredicateKind::Time {
            comparison: c,
            threshold,
        } => {
            format!("time {} {}", comparison(*c), quantity(threshold))
        }
        PredicateKind::Within { radius, center } => {
            format!("within {} of {}", quantity(radius), vector_quantity(center))
        }
    }
}

pub(crate) fn frame(f: &Frame) -> String {
    if f.args.is_empty() {
        return f.kind.name.clone();
    }
    let args: Vec<String> = f
        .args
        .iter()
        .map(|a| format!("{} {}", a.name.name, vector(&a.vector)))
        .collect();
    format!("{}({})", f.kind.name, args.join(", "))
}

fn grip(g: &Grip) -> String {
    match g.action {
        GripAction::Open => "grip open".to_string(),
        GripAction::Close => "grip close".to_string(),
    }
}

pub(crate) fn retract(r: &Retract) -> String {
    let target = match &r.target {
        RetractTarget::Along {
            distance,
            reversed,
            direction: d,
        } => {
            let minus = if *reversed { "-" } else { "" };
            format!("{} along {minus}{}", quantity(distance), direction(d))
        }
        RetractTarget::To(point) => format!("to {}", vector_quantity(point)),
        RetractTarget::Named(name) => format!("to {}", name.name),
    };
    format!("retract {target} at {}", quantity(&r.speed))
}

fn evidence_value(v: &EvidenceValue) -> String {
    match v {
        EvidenceValue::Scalar(q) => quantity(q),
        EvidenceValue::Vector(v) => vector_quantity(v),
    }
}

impl Printer {
    fn line(&mut self, text: &str) {
        for _ in 0..self.indent {
            self.out.push_str("  ");
        }
        self.out.push_str(text);
        self.out.push('\n');
    }

    fn blank(&mut self) {
        self.out.push('\n');
    }

    fn fits(&self, text: &str) -> bool {
        self.indent * 2 + text.chars().count() <= WIDTH
    }

    /// Prints `head {`, the items, and `}`.
    fn block<K>(
        &mut self,
        head: &str,
        block: &Block<K>,
        mut item: impl FnMut(&mut Self, &Item<K>),
    ) {
        let mut open = format!("{head} {{");
        for c in &block.opening {
            let _ = write!(open, " {}", c.text);
        }
        self.line(&open);
        self.indent += 1;
        for it in &block.items {
            item(self, it);
        }
        for c in &block.dangling {
            self.line(&c.text);
        }
        self.indent -= 1;
        self.line("}");
    }

    /// Prints a statement's leading comments, its lines, and its trailing
    /// comments after the last line.
    fn statement(&mut self, comments: &Trivia, lines: Vec<String>) {
        for c in &comments.leading {
            self.line(&c.text);
        }
        let count = lines.len();
        for (i, mut l) in lines.into_iter().enumerate() {
            if i + 1 == count {
                for c in &comments.trailing {
                    let _ = write!(l, " {}", c.text);
                }
            }
            self.line(&l);
        }
    }

    /// A statement with a block: comments lead it and trail its `}`.
    fn block_statement<K>(
        &mut self,
        comments: &Trivia,
        head: &str,
        block: &Block<K>,
        item: impl FnMut(&mut Self, &Item<K>),
    ) {
        for c in &comments.leading {
            self.line(&c.text);
        }
        self.block(head, block, item);
        if !comments.trailing.is_empty() {
            self.out.pop();
            for c in &comments.trailing {
                let _ = write!(self.out, " {}", c.text);
            }
            self.out.push('\n');
        }
    }

    fn task(&mut self, task: &Task) {
        let head = format!("task {}", task.name.name);
        let items = &task.body.items;
        let is_header = |k: &TaskItem| matches!(k, TaskItem::Robot(_) | TaskItem::Tool(_));
        let mut open = format!("{head} {{");
        for c in &task.body.opening {
            let _ = write!(open, " {}", c.text);
        }
        self.line(&open);
        self.indent += 1;
        for (i, it) in items.iter().enumerate() {
            if i > 0 && !(is_header(&items[i - 1].kind) && is_header(&it.kind)) {
                self.blank();
            }
            self.task_item(it);
        }
        if !items.is_empty() && !task.body.dangling.is_empty() {
            self.blank();
        }
        for c in &task.body.dangling {
            self.line(&c.text);
        }
        self.indent -= 1;
        self.line("}");
    }

    fn task_item(&mut self, item: &Item<TaskItem>) {
        let simple = |s: String| vec![s];
        match &item.kind {
            TaskItem::Robot(name) => {
                self.statement(&item.comments, simple(format!("robot {}", name.name)))
            }
            TaskItem::Tool(tool) => self.statement(
                &item.comments,
                simple(format!(
                    "tool {} at {}",
                    tool.name.name,
                    vector_quantity(&tool.offset)
                )),
            ),
            TaskItem::Grip(g) => self.statement(&item.comments, simple(grip(g))),
            TaskItem::Recovery(r) => self.recovery(&item.comments, r),
            TaskItem::Supervise(block) => {
                self.block_statement(&item.comments, "supervise", block, |p, it| {
                    let text = match &it.kind {
                        Limit::Bound {
                            signal,
                            comparison: c,
                            threshold,
                        } => {
                            let s = match signal {
                                Signal::Force => "force",
                                Signal::Velocity => "speed",
                            };
                            format!("{s} {} {}", comparison(*c), quantity(threshold))
                        }
                        Limit::Workspace { min, max, unit } => with_unit(
                            format!("workspace {} to {}", vector(min), vector(max)),
                            unit,
                        ),
                        Limit::Error => "/* unparsed */".to_string(),
                    };
                    p.statement(&it.comments, vec![text])
                })
            }
            TaskItem::Guarded(g) => {
                let head = format!("guarded {}", g.name.name);
                self.block_statement(&item.comments, &head, &g.body, |p, it| p.subtask_item(it))
            }
            TaskItem::Error => self.statement(&item.comments, simple("/* unparsed */".into())),
        }
    }

    fn subtask_item(&mut self, item: &Item<SubtaskItem>) {
        let lines = match &item.kind {
            SubtaskItem::Recovery(r) => return self.recovery(&item.comments, r),
            SubtaskItem::Comply(c) => {
                let head = format!("comply in {}", frame(&c.frame));
                return self
                    .block_statement(&item.comments, &head, &c.body, |p, it| p.comply_item(it));
            }
            SubtaskItem::Path(path) => self.path(path),
            SubtaskItem::Move(m) => vec![match &m.target {
                MoveTarget::Along(d) => format!("move along {}", direction(d)),
                MoveTarget::To { point, frame } => {
                    let frame = frame
                        .as_ref()
                        .map(|f| format!(" in {}", f.name))
                        .unwrap_or_default();
                    format!("move to {}{frame}", vector_quantity(point))
                }
            }],
            SubtaskItem::Speed(q) => vec![format!("speed {}", quantity(q))],
            SubtaskItem::Limit(l) => vec![format!("limit distance {}", quantity(&l.distance))],
            SubtaskItem::Until(u) => {
                let preds: Vec<String> = u.predicates.iter().map(predicate).collect();
                let flat = format!("until {}", preds.join(" or "));
                if self.fits(&flat) {
                    vec![flat]
                } else {
                    let mut lines = vec![format!("until {}", preds[0])];
                    lines.extend(preds[1..].iter().map(|p| format!("  or {p}")));
                    lines
                }
            }
            SubtaskItem::Evidence(ev) => {
                let entries: Vec<String> = ev
                    .entries
                    .iter()
                    .map(|e| format!("{} {}", e.key.name, evidence_value(&e.value)))
                    .collect();
                let flat = if entries.is_empty() {
                    "evidence {}".to_string()
                } else {
                    format!("evidence {{ {} }}", entries.join(", "))
                };
                if self.fits(&flat) {
                    vec![flat]
                } else {
                    let mut lines = vec!["evidence {".to_string()];
                    lines.extend(entries.iter().map(|e| format!("  {e},")));
                    lines.push("}".to_string());
                    lines
                }
            }
            SubtaskItem::Error => vec!["/* unparsed */".to_string()],
        };
        self.statement(&item.comments, lines);
    }

    fn recovery(&mut self, comments: &Trivia, r: &Recovery) {
        self.block_statement(comments, "on failure", &r.body, |p, it| {
            let text = match &it.kind {
                RecoveryItem::Retract(r) => retract(r),
                RecoveryItem::Grip(g) => grip(g),
                RecoveryItem::Wait(q) => format!("wait {}", quantity(q)),
                RecoveryItem::Stop => "stop".to_string(),
                RecoveryItem::Error => "/* unparsed */".to_string(),
            };
            p.statement(&it.comments, vec![text])
        })
    }

    fn path(&self, path: &Path) -> Vec<String> {
        let unit = path
            .unit
            .as_ref()
            .map(|u| format!(" {}", u.text))
            .unwrap_or_default();
        let frame = path
            .frame
            .as_ref()
            .map(|f| format!(" in {}", f.name))
            .unwrap_or_default();
        let tail = format!("]{unit}{frame} buffer {}", quantity(&path.buffer));
        let points: Vec<String> = path.points.iter().map(vector).collect();
        let flat = format!("path [{}{tail}", points.join(", "));
        if self.fits(&flat) || points.is_empty() {
            return vec![flat];
        }
        let mut lines = vec!["path [".to_string()];
        lines.extend(points.iter().map(|p| format!("  {p},")));
        lines.push(tail);
        lines
    }

    fn comply_item(&mut self, item: &Item<ComplyItem>) {
        let text = match &item.kind {
            ComplyItem::Stiffness(bounds) => {
                let parts: Vec<String> = bounds
                    .iter()
                    .map(|b| {
                        format!(
                            "{} {} {}",
                            b.axis.name,
                            comparison(b.comparison),
                            quantity(&b.value)
                        )
                    })
                    .collect();
                format!("stiffness {}", parts.join(", "))
            }
            ComplyItem::Force(f) => {
                let mode = match f.mode {
                    ForceMode::Along => "along",
                    ForceMode::Into => "into",
                };
                format!(
                    "force {} {mode} {}",
                    quantity(&f.magnitude),
                    direction(&f.direction)
                )
            }
            ComplyItem::Error => "/* unparsed */".to_string(),
        };
        self.statement(&item.comments, vec![text]);
    }
}
