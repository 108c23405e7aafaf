//! Attaches comments to the statements they belong to, so that the printer
//! keeps them: a comment on the lines above a statement leads it, one after
//! a statement on its last line trails it, one on the line of a `{` opens
//! that block, and the rest dangle at the end of their block. A comment
//! inside a statement that has no block moves above that statement.

use super::ast::*;
use super::lexer::RawComment;
use super::span::Span;

struct Lines(Vec<u32>);

impl Lines {
    fn new(source: &str) -> Lines {
        let starts = std::iter::once(0)
            .chain(source.match_indices('\n').map(|(i, _)| i as u32 + 1))
            .collect();
        Lines(starts)
    }

    fn of(&self, offset: u32) -> usize {
        self.0.partition_point(|&s| s <= offset) - 1
    }
}

pub(super) fn attach(file: &mut File, raw: &[RawComment<'_>], source: &str) {
    let lines = Lines::new(source);
    let comments = raw.iter().map(|c| Comment {
        kind: c.kind,
        text: c.text.to_string(),
        span: c.span,
    });
    let Some(task) = &mut file.task else {
        file.leading.extend(comments);
        return;
    };
    let mut inner = Vec::new();
    for c in comments {
        if c.span.start >= task.span.end {
            file.trailing.push(c);
        } else if task.body.span.contains(c.span.start) {
            inner.push(c);
        } else {
            file.leading.push(c);
        }
    }
    attach_block(
        &mut task.body,
        inner,
        &lines,
        &mut |item, inside| match &mut item.kind {
            TaskItem::Supervise(block) => {
                let (inner, outer) = split(inside, block.span);
                item.comments.leading.extend(outer);
                attach_block(block, inner, &lines, &mut |item, inside| {
                    item.comments.leading.extend(inside)
                });
            }
            TaskItem::Guarded(guarded) => {
                let (inner, outer) = split(inside, guarded.body.span);
                item.comments.leading.extend(outer);
                attach_block(
                    &mut guarded.body,
                    inner,
                    &lines,
                    &mut |item, inside| match &mut item.kind {
                        SubtaskItem::Comply(comply) => {
                            let (inner, outer) = split(inside, comply.body.span);
                            item.comments.leading.extend(outer);
                            attach_block(&mut comply.body, inner, &lines, &mut |item, inside| {
                                item.comments.leading.extend(inside)
                            });
                        }
                        SubtaskItem::Recovery(r) => {
                            attach_recovery(&mut item.comments.leading, r, inside, &lines)
                        }
                        _ => item.comments.leading.extend(inside),
                    },
                );
            }
            TaskItem::Recovery(r) => attach_recovery(&mut item.comments.leading, r, inside, &lines),
            _ => item.comments.leading.extend(inside),
        },
    );
}

/// Comments inside `on failure { … }` go to its actions; the rest lead it.
fn attach_recovery(
    leading: &mut Vec<Comment>,
    recovery: &mut Recovery,
    inside: Vec<Comment>,
    lines: &Lines,
) {
    let (inner, outer) = split(inside, recovery.body.span);
    leading.extend(outer);
    attach_block(&mut recovery.body, inner, lines, &mut |item, inside| {
        item.comments.leading.extend(inside)
    });
}

fn split(comments: Vec<Comment>, block: Span) -> (Vec<Comment>, Vec<Comment>) {
    comments
        .into_iter()
        .partition(|c| block.contains(c.span.start))
}

/// Distributes the comments inside `block` (between its braces) over its
/// items; `inside` receives the comments that fall within an item's span.
fn attach_block<K>(
    block: &mut Block<K>,
    comments: Vec<Comment>,
    lines: &Lines,
    inside: &mut dyn FnMut(&mut Item<K>, Vec<Comment>),
) {
    // A run of comments after code continues on the line where the previous
    // one ended (a block comment may span lines).
    let line_after = |end: u32| lines.of(end.saturating_sub(1));
    let mut within: Vec<Vec<Comment>> = block.items.iter().map(|_| Vec::new()).collect();
    for c in comments {
        // Items are in source order: the first one that ends after the comment.
        let first = block
            .items
            .partition_point(|item| item.span.end <= c.span.start);
        let next = (first < block.items.len()).then_some(first);
        if let Some(i) = next.filter(|&i| block.items[i].span.start <= c.span.start) {
            within[i].push(c);
            continue;
        }
        let prev = match next {
            Some(i) => i.checked_sub(1),
            None => block.items.len().checked_sub(1),
        };
        let line = lines.of(c.span.start);
        let opening_end = block
            .opening
            .last()
            .map_or(block.span.start + 1, |o| o.span.end);
        match prev {
            Some(p)
                if line_after(
                    block.items[p]
                        .comments
                        .trailing
                        .last()
                        .map_or(block.items[p].span.end, |t| t.span.end),
                ) == line =>
            {
                block.items[p].comments.trailing.push(c)
            }
            None if line_after(opening_end) == line => block.opening.push(c),
            _ => match next {
                Some(i) => block.items[i].comments.leading.push(c),
                None => block.dangling.push(c),
            },
        }
    }
    for (item, comments) in block.items.iter_mut().zip(within) {
        if !comments.is_empty() {
            inside(item, comments);
        }
    }
}
