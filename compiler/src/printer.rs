//! The canonical printer: one layout for every tree, so `phd fmt` is
//! idempotent and a diff of two scripts shows only what changed.
//!
//! Layout: two-space indent; a blank line between task-level statements
//! except between `robot` and `tool`; a `path`, `until` or `evidence` wider
//! than [`WIDTH`] columns is broken one point, predicate or entry per line.
//! Numbers print as the shortest decimal that reads back to the same f64,
//! and zero as `0` whatever its sign (−0 and 0 compare equal, so
//! `parse(print(ast)) == ast` still holds).

mod words;

use crate::syntax::ast::*;

/// The column limit past which long statements are broken.
pub const WIDTH: usize = 100;

/// Prints a file. A tree with error nodes prints them as `/* unparsed */`;
/// callers format only trees that parsed cleanly.
pub fn print(file: &File) -> String {
    // The canonical text runs about as long as the source it was parsed
    // from: reserved once, a large file's output is not grown and copied.
    let mut p = Printer {
        out: String::with_capacity(file.span.end as usize * 9 / 8),
        indent: 0,
    };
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

struct Printer {
    out: String,
    indent: usize,
}

/// A piece as its own `String`, for the diff's messages.
fn piece(write: impl FnOnce(&mut String)) -> String {
    let mut s = String::new();
    write(&mut s);
    s
}

pub fn number(v: f64) -> String {
    piece(|s| words::number(s, v))
}

pub(crate) fn vector(v: &Vector) -> String {
    piece(|s| words::vector(s, v))
}

pub(crate) fn quantity(q: &Quantity) -> String {
    piece(|s| words::quantity(s, q))
}

pub(crate) fn vector_quantity(v: &VectorQuantity) -> String {
    piece(|s| words::vector_quantity(s, v))
}

pub(crate) fn comparison(c: Comparison) -> &'static str {
    words::comparison(c)
}

pub(crate) fn direction(d: &Direction) -> String {
    piece(|s| words::direction(s, d))
}

pub(crate) fn predicate(p: &Predicate) -> String {
    piece(|s| words::predicate(s, p))
}

pub(crate) fn frame(f: &Frame) -> String {
    piece(|s| words::frame(s, f))
}

pub(crate) fn retract(r: &Retract) -> String {
    piece(|s| words::retract(s, r))
}

const UNPARSED: &str = "/* unparsed */";

impl Printer {
    /// Starts a line at the indentation; returns where its text begins.
    fn open_line(&mut self) -> usize {
        for _ in 0..self.indent {
            self.out.push_str("  ");
        }
        self.out.len()
    }

    fn line(&mut self, text: &str) {
        self.open_line();
        self.out.push_str(text);
        self.out.push('\n');
    }

    /// A line written by `write`.
    fn line_with(&mut self, write: impl FnOnce(&mut String)) {
        self.open_line();
        write(&mut self.out);
        self.out.push('\n');
    }

    fn blank(&mut self) {
        self.out.push('\n');
    }

    /// Whether the line whose text began at `start` (not yet ended) fits.
    fn fits_since(&self, start: usize) -> bool {
        self.indent * 2 + self.out[start..].chars().count() <= WIDTH
    }

    /// Drops the line whose text began at `start`, indentation included.
    fn retract_line(&mut self, start: usize) {
        self.out.truncate(start - self.indent * 2);
    }

    /// Prints `head {`, the items, and `}`.
    fn block<K>(
        &mut self,
        head: impl FnOnce(&mut String),
        block: &Block<K>,
        mut item: impl FnMut(&mut Self, &Item<K>),
    ) {
        self.open_block(head, &block.opening);
        for it in &block.items {
            item(self, it);
        }
        self.close_block(&block.dangling);
    }

    fn open_block(&mut self, head: impl FnOnce(&mut String), opening: &[Comment]) {
        self.line_with(|out| {
            head(out);
            out.push_str(" {");
            for c in opening {
                out.push(' ');
                out.push_str(&c.text);
            }
        });
        self.indent += 1;
    }

    fn close_block(&mut self, dangling: &[Comment]) {
        for c in dangling {
            self.line(&c.text);
        }
        self.indent -= 1;
        self.line("}");
    }

    /// Prints a statement's leading comments, its lines (`write`), and its
    /// trailing comments after the last line.
    fn statement(&mut self, comments: &Trivia, write: impl FnOnce(&mut Self)) {
        for c in &comments.leading {
            self.line(&c.text);
        }
        write(self);
        if !comments.trailing.is_empty() {
            self.out.pop();
            for c in &comments.trailing {
                self.out.push(' ');
                self.out.push_str(&c.text);
            }
            self.out.push('\n');
        }
    }

    /// A statement of one line.
    fn simple(&mut self, comments: &Trivia, write: impl FnOnce(&mut String)) {
        self.statement(comments, |p| p.line_with(write));
    }

    /// A statement with a block: comments lead it and trail its `}`.
    fn block_statement<K>(
        &mut self,
        comments: &Trivia,
        head: impl FnOnce(&mut String),
        block: &Block<K>,
        item: impl FnMut(&mut Self, &Item<K>),
    ) {
        self.statement(comments, |p| p.block(head, block, item));
    }

    fn task(&mut self, task: &Task) {
        let items = &task.body.items;
        let is_header = |k: &TaskItem| matches!(k, TaskItem::Robot(_) | TaskItem::Tool(_));
        self.open_block(
            |out| {
                out.push_str("task ");
                out.push_str(&task.name.name);
            },
            &task.body.opening,
        );
        for (i, it) in items.iter().enumerate() {
            if i > 0 && !(is_header(&items[i - 1].kind) && is_header(&it.kind)) {
                self.blank();
            }
            self.task_item(it);
        }
        if !items.is_empty() && !task.body.dangling.is_empty() {
            self.blank();
        }
        self.close_block(&task.body.dangling);
    }

    fn task_item(&mut self, item: &Item<TaskItem>) {
        let comments = &item.comments;
        match &item.kind {
            TaskItem::Robot(name) => self.simple(comments, |out| {
                out.push_str("robot ");
                out.push_str(&name.name);
            }),
            TaskItem::Tool(tool) => self.simple(comments, |out| {
                out.push_str("tool ");
                out.push_str(&tool.name.name);
                out.push_str(" at ");
                words::vector_quantity(out, &tool.offset);
            }),
            TaskItem::Grip(g) => self.simple(comments, |out| words::grip(out, g)),
            TaskItem::Recovery(r) => self.recovery(comments, r),
            TaskItem::Supervise(block) => {
                let head = |out: &mut String| out.push_str("supervise");
                self.block_statement(comments, head, block, |p, it| {
                    p.simple(&it.comments, |out| limit(out, &it.kind))
                })
            }
            TaskItem::Guarded(g) => {
                let head = |out: &mut String| {
                    out.push_str("guarded ");
                    out.push_str(&g.name.name);
                };
                self.block_statement(comments, head, &g.body, |p, it| p.subtask_item(it))
            }
            TaskItem::Error => self.simple(comments, |out| out.push_str(UNPARSED)),
        }
    }

    fn subtask_item(&mut self, item: &Item<SubtaskItem>) {
        let comments = &item.comments;
        match &item.kind {
            SubtaskItem::Recovery(r) => self.recovery(comments, r),
            SubtaskItem::Comply(c) => {
                let head = |out: &mut String| {
                    out.push_str("comply in ");
                    words::frame(out, &c.frame);
                };
                self.block_statement(comments, head, &c.body, |p, it| p.comply_item(it))
            }
            SubtaskItem::Path(path) => self.statement(comments, |p| p.path(path)),
            SubtaskItem::Move(m) => self.simple(comments, |out| move_(out, m)),
            SubtaskItem::Speed(q) => self.simple(comments, |out| {
                out.push_str("speed ");
                words::quantity(out, q);
            }),
            SubtaskItem::Limit(l) => self.simple(comments, |out| {
                out.push_str("limit distance ");
                words::quantity(out, &l.distance);
            }),
            SubtaskItem::Until(u) => self.statement(comments, |p| p.until(u)),
            SubtaskItem::Evidence(ev) => self.statement(comments, |p| p.evidence(ev)),
            SubtaskItem::Error => self.simple(comments, |out| out.push_str(UNPARSED)),
        }
    }

    fn recovery(&mut self, comments: &Trivia, r: &Recovery) {
        let head = |out: &mut String| out.push_str("on failure");
        self.block_statement(comments, head, &r.body, |p, it| {
            p.simple(&it.comments, |out| match &it.kind {
                RecoveryItem::Retract(r) => words::retract(out, r),
                RecoveryItem::Grip(g) => words::grip(out, g),
                RecoveryItem::Wait(q) => {
                    out.push_str("wait ");
                    words::quantity(out, q);
                }
                RecoveryItem::Stop => out.push_str("stop"),
                RecoveryItem::Error => out.push_str(UNPARSED),
            })
        })
    }

    /// `until a or b`, else one predicate a line.
    fn until(&mut self, u: &Until) {
        let start = self.open_line();
        self.out.push_str("until ");
        for (i, p) in u.predicates.iter().enumerate() {
            if i > 0 {
                self.out.push_str(" or ");
            }
            words::predicate(&mut self.out, p);
        }
        if self.fits_since(start) {
            self.out.push('\n');
            return;
        }
        self.retract_line(start);
        for (i, p) in u.predicates.iter().enumerate() {
            self.line_with(|out| {
                out.push_str(if i == 0 { "until " } else { "  or " });
                words::predicate(out, p);
            });
        }
    }

    /// `evidence { a, b }`, else one entry a line.
    fn evidence(&mut self, ev: &Evidence) {
        let start = self.open_line();
        if ev.entries.is_empty() {
            self.out.push_str("evidence {}");
        } else {
            self.out.push_str("evidence { ");
            for (i, e) in ev.entries.iter().enumerate() {
                if i > 0 {
                    self.out.push_str(", ");
                }
                words::evidence_entry(&mut self.out, e);
            }
            self.out.push_str(" }");
        }
        if self.fits_since(start) {
            self.out.push('\n');
            return;
        }
        self.retract_line(start);
        self.line("evidence {");
        for e in &ev.entries {
            self.line_with(|out| {
                out.push_str("  ");
                words::evidence_entry(out, e);
                out.push(',');
            });
        }
        self.line("}");
    }

    /// `path [a, b] mm buffer q`, else one point a line.
    fn path(&mut self, path: &Path) {
        let tail = |out: &mut String| {
            out.push(']');
            words::unit(out, &path.unit);
            if let Some(f) = &path.frame {
                out.push_str(" in ");
                out.push_str(&f.name);
            }
            out.push_str(" buffer ");
            words::quantity(out, &path.buffer);
        };
        let start = self.open_line();
        self.out.push_str("path [");
        for (i, v) in path.points.iter().enumerate() {
            if i > 0 {
                self.out.push_str(", ");
            }
            words::vector(&mut self.out, v);
        }
        tail(&mut self.out);
        if self.fits_since(start) || path.points.is_empty() {
            self.out.push('\n');
            return;
        }
        self.retract_line(start);
        self.line("path [");
        for v in &path.points {
            self.line_with(|out| {
                out.push_str("  ");
                words::vector(out, v);
                out.push(',');
            });
        }
        self.line_with(tail);
    }

    fn comply_item(&mut self, item: &Item<ComplyItem>) {
        self.simple(&item.comments, |out| match &item.kind {
            ComplyItem::Stiffness(bounds) => {
                out.push_str("stiffness ");
                for (i, b) in bounds.iter().enumerate() {
                    if i > 0 {
                        out.push_str(", ");
                    }
                    words::stiffness_bound(out, b);
                }
            }
            ComplyItem::Force(f) => words::nominal_force(out, f),
            ComplyItem::Error => out.push_str(UNPARSED),
        });
    }
}

fn limit(out: &mut String, l: &Limit) {
    match l {
        Limit::Bound {
            signal,
            comparison: c,
            threshold,
        } => {
            out.push_str(match signal {
                Signal::Force => "force ",
                Signal::Velocity => "speed ",
            });
            out.push_str(words::comparison(*c));
            out.push(' ');
            words::quantity(out, threshold);
        }
        Limit::Workspace { min, max, unit } => {
            out.push_str("workspace ");
            words::vector(out, min);
            out.push_str(" to ");
            words::vector(out, max);
            words::unit(out, unit);
        }
        Limit::Error => out.push_str(UNPARSED),
    }
}

fn move_(out: &mut String, m: &Move) {
    out.push_str("move ");
    match &m.target {
        MoveTarget::Along(d) => {
            out.push_str("along ");
            words::direction(out, d);
        }
        MoveTarget::To { point, frame } => {
            out.push_str("to ");
            words::vector_quantity(out, point);
            if let Some(f) = frame {
                out.push_str(" in ");
                out.push_str(&f.name);
            }
        }
    }
}
