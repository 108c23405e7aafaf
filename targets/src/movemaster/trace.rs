//! The source map: every `PD` and every program line that tests whether a
//! subtask has ended (`TB`, and a loop's `NX` or `NE` when a distance or
//! the profile's travel bounds it, and the `GT` to the failure end) linked
//! to the script line it comes from, so that a reviewer can trace it. The
//! command set has no comment the controller stores (MOVEMASTER.md §2
//! lists none; the command file's `;` lines are never sent), so the map
//! is a sidecar file (`phd build` writes it beside the command file).

use super::lower::Origin;
use phd_compiler::syntax::ast::{self, MoveTarget, SubtaskItem, TaskItem};
use phd_compiler::Span;

/// One linked command: the command as the file has it (`PD 3` or
/// `12 TB +1, 30`), the script line and that line's statement.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Link {
    pub command: String,
    pub script_line: u32,
    pub statement: String,
}

/// Resolves origins to script lines through the script's syntax tree.
pub struct Resolver<'a> {
    text: &'a str,
    file: ast::File,
}

impl<'a> Resolver<'a> {
    pub fn new(text: &'a str) -> Resolver<'a> {
        Resolver {
            text,
            file: phd_compiler::parse(text).file,
        }
    }

    /// The span of what `origin` names, or the subtask's when the tree
    /// does not have it.
    fn span_of(&self, origin: Origin) -> Span {
        let at = origin.subtask();
        let whole = Span {
            start: at.start,
            end: at.end,
        };
        if let Origin::Statement { source } = origin {
            return Span {
                start: source.start,
                end: source.end,
            };
        }
        let Some(g) = self.subtask(at.start) else {
            return whole;
        };
        let items = g.body.items.iter().map(|i| (&i.kind, i.span));
        let found = match origin {
            Origin::Point { index, .. } => items
                .filter_map(|(k, span)| match k {
                    SubtaskItem::Path(p) => Some(p.points.iter().map(|v| v.span).collect()),
                    SubtaskItem::Move(m) if matches!(m.target, MoveTarget::To { .. }) => {
                        Some(vec![span])
                    }
                    _ => None,
                })
                .flat_map(|v: Vec<Span>| v)
                .nth(index),
            Origin::Until { index, .. } => items
                .filter_map(|(k, _)| match k {
                    SubtaskItem::Until(u) => Some(u.predicates.iter().map(|p| p.span)),
                    _ => None,
                })
                .flatten()
                .nth(index),
            Origin::Press { .. } => items
                .filter_map(|(k, _)| match k {
                    SubtaskItem::Comply(c) => c.body.items.iter().find_map(|i| match &i.kind {
                        ast::ComplyItem::Force(f) => Some(f.span),
                        _ => None,
                    }),
                    _ => None,
                })
                .next(),
            Origin::Subtask { .. } | Origin::Statement { .. } => None,
        };
        found.unwrap_or(whole)
    }

    fn subtask(&self, start: u32) -> Option<&ast::Guarded> {
        let task = self.file.task.as_ref()?;
        task.body.items.iter().find_map(|i| match &i.kind {
            TaskItem::Guarded(g) if i.span.start == start => Some(g),
            _ => None,
        })
    }

    /// The 1-based script line of `origin` and its statement's text.
    pub fn resolve(&self, origin: Origin) -> (u32, String) {
        let span = self.span_of(origin);
        let start = (span.start as usize).min(self.text.len());
        let line = self.text[..start].matches('\n').count() as u32 + 1;
        let statement = self.text.lines().nth(line as usize - 1).unwrap_or_default();
        // The statement without its trailing comment.
        let code = statement.split("//").next().unwrap_or_default();
        (line, code.split_whitespace().collect::<Vec<_>>().join(" "))
    }

    pub fn link(&self, command: String, origin: Origin) -> Link {
        let (script_line, statement) = self.resolve(origin);
        Link {
            command,
            script_line,
            statement,
        }
    }
}
