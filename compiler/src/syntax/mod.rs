//! Text to AST: lexer, parser, comment attachment.

pub mod ast;
pub mod build;
mod comments;
mod fast;
#[cfg(test)]
mod fast_tests;
mod lexer;
mod parser;
mod span;

pub use parser::{is_keyword, KEYWORDS};
pub use span::Span;

use crate::diagnostics::{Code, Diagnostic};
use chumsky::error::{Rich, RichPattern, RichReason};
use chumsky::prelude::*;

/// The result of parsing: always a tree (perhaps with error nodes, or with
/// no task when nothing could be recognised) and the syntax diagnostics.
#[derive(Debug)]
pub struct Parsed {
    pub file: ast::File,
    pub diagnostics: Vec<Diagnostic>,
}

/// Parses a `.phd` source. Never panics, never fails.
pub fn parse(source: &str) -> Parsed {
    parse_with(source, true)
}

/// Parses by the hand-written parser when it takes the file (`fast`), else
/// by chumsky's with recovery and diagnostics.
fn parse_with(source: &str, fast: bool) -> Parsed {
    let clean = fast.then(|| fast::parse_clean(source)).flatten();
    let (task, (comments, diagnostics)) = match clean {
        Some((task, aside)) => (Some(task), aside),
        None => {
            // Lexed again, as a whole: chumsky's parser wants a slice.
            let lexed = lexer::lex(source);
            let mut diagnostics = lexed.diagnostics;
            let task = recovering_parse(&lexed.tokens, source, &mut diagnostics);
            (task, (lexed.comments, diagnostics))
        }
    };
    let mut file = ast::File {
        leading: Vec::new(),
        task,
        trailing: Vec::new(),
        span: parser::file_span(source.len()),
    };
    comments::attach(&mut file, &comments, source);
    Parsed { file, diagnostics }
}

/// chumsky's parse, its errors added to `diagnostics`.
fn recovering_parse(
    tokens: &[(lexer::Token<'_>, SimpleSpan)],
    source: &str,
    diagnostics: &mut Vec<Diagnostic>,
) -> Option<ast::Task> {
    let open = unclosed_brace(tokens, source);
    let eoi = SimpleSpan::from(source.len()..source.len());
    let (task, errors) = parser::file_parser()
        .parse(tokens.map(eoi, |(t, s)| (t, s)))
        .into_output_errors();
    for mut d in errors.iter().map(syntax_diagnostic) {
        if error_at_end(&d, source) {
            // A comment left open swallowed the rest: its E0002 says so.
            if diagnostics
                .iter()
                .any(|e| e.code == Code::UnterminatedComment)
            {
                continue;
            }
            if let Some(brace) = open {
                d = left_open(d, brace);
            }
        }
        // Recovery at two levels can report one mistake twice.
        let seen = diagnostics
            .iter()
            .any(|e| e.primary_span().same_location(d.primary_span()) && e.message == d.message);
        if !seen {
            diagnostics.push(d);
        }
    }
    task
}

/// The `{` a missing `}` leaves open: the innermost one whose block holds
/// a line indented less than the `{`'s own line (the text after it was
/// written for an outer block), else the innermost never closed.
fn unclosed_brace(tokens: &[(lexer::Token<'_>, SimpleSpan)], source: &str) -> Option<Span> {
    let indent = |offset: usize| {
        let start = source[..offset.min(source.len())]
            .rfind('\n')
            .map_or(0, |i| i + 1);
        source[start..].len() - source[start..].trim_start_matches(' ').len()
    };
    let mut stack: Vec<(usize, usize)> = Vec::new();
    let mut culprit = None;
    for (t, s) in tokens {
        match t {
            lexer::Token::Ctrl('{') => stack.push((s.start, indent(s.start))),
            lexer::Token::Ctrl('}') => {
                let here = indent(s.start);
                // A `}` less indented than the `{` it closes closes an outer one.
                if let Some(&(start, opened)) = stack.last() {
                    if here < opened && culprit.is_none() {
                        culprit = Some(start);
                    }
                }
                stack.pop();
            }
            _ => {}
        }
    }
    if stack.is_empty() {
        return None;
    }
    let start = culprit.or(stack.last().map(|&(s, _)| s))?;
    Some(Span::new(start..start + 1))
}

fn error_at_end(d: &Diagnostic, source: &str) -> bool {
    d.message == "unexpected end of file"
        || d.primary_span().start as usize >= source.trim_end().len()
}

/// Points a missing-brace report at the block it leaves open.
fn left_open(d: Diagnostic, brace: Span) -> Diagnostic {
    let mut labels = vec![ast_label(brace, "this `{` is never closed")];
    labels.extend(d.labels.iter().cloned().map(|mut l| {
        l.message = format!("the file ends here: {}", l.message);
        l
    }));
    Diagnostic {
        message: "a block is missing its closing `}`".to_string(),
        labels,
        help: Some(
            "close the block that opens here with `}` on a line of its own, at its indentation"
                .to_string(),
        ),
        ..d
    }
}

fn ast_label(span: Span, message: &str) -> crate::diagnostics::Label {
    crate::diagnostics::Label {
        span,
        message: message.to_string(),
    }
}

fn syntax_diagnostic(error: &Rich<'_, lexer::Token<'_>, SimpleSpan>) -> Diagnostic {
    let span = Span::from(*error.span());
    if let RichReason::Custom(message) = error.reason() {
        return Diagnostic::error(Code::UnexpectedToken, message.clone())
            .with_label(span, "here")
            .with_help("move anything after the task into comments, or into the task's block");
    }
    let found = match error.found() {
        Some(token) => format!("unexpected {token}"),
        None => "unexpected end of file".to_string(),
    };
    let mut expected: Vec<String> = error
        .expected()
        .map(|p| match p {
            RichPattern::Token(t) => t.to_string(),
            RichPattern::Label(l) => l.to_string(),
            RichPattern::Identifier(i) => format!("`{i}`"),
            RichPattern::EndOfInput => "end of file".to_string(),
            _ => "something else".to_string(),
        })
        .collect();
    expected.sort();
    expected.dedup();
    let label = match expected.len() {
        0 => "not expected here".to_string(),
        1 => format!("expected {}", expected[0]),
        _ => format!("expected one of {}", expected.join(", ")),
    };
    let help = match error.found() {
        Some(lexer::Token::Word(w)) if is_keyword(w) => {
            format!("`{w}` is a keyword and cannot be a name or unit here; see grammar/LANGUAGE.md")
        }
        Some(lexer::Token::Word(w)) => {
            match crate::diagnostics::suggest::closest(w, parser::KEYWORDS.iter().copied()) {
                Some(k) => format!("did you mean `{k}`?"),
                None => "see grammar/phd.ebnf for what may follow here".to_string(),
            }
        }
        None => "a block is missing its closing `}`, or a statement is cut short".to_string(),
        _ => "see grammar/phd.ebnf for what may follow here".to_string(),
    };
    Diagnostic::error(Code::UnexpectedToken, found)
        .with_label(span, label)
        .with_help(help)
}
