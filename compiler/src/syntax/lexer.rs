//! Characters to tokens. Comments are kept aside (the printer needs them);
//! the lexer never fails: bad characters become diagnostics and are skipped.

use super::ast::CommentKind;
use super::span::Span;
use crate::diagnostics::{Code, Diagnostic};
use chumsky::prelude::*;
use std::fmt;

#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Token<'src> {
    /// An identifier, keyword or unit: which one is up to the parser.
    Word(&'src str),
    Number(f64),
    /// One of `{ } [ ] ( ) , /`.
    Ctrl(char),
    /// One of `< <= > >= =`.
    Op(&'src str),
}

impl fmt::Display for Token<'_> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Token::Word(w) => write!(f, "`{w}`"),
            Token::Number(n) => write!(f, "number `{n}`"),
            Token::Ctrl(c) => write!(f, "`{c}`"),
            Token::Op(o) => write!(f, "`{o}`"),
        }
    }
}

/// A comment as lexed, before it is attached to a statement.
#[derive(Debug, Clone)]
pub struct RawComment<'src> {
    pub kind: CommentKind,
    pub text: &'src str,
    pub span: Span,
}

/// What the lexer produces: tokens with spans, comments, diagnostics.
#[derive(Debug, Default)]
pub struct Lexed<'src> {
    pub tokens: Vec<(Token<'src>, SimpleSpan)>,
    pub comments: Vec<RawComment<'src>>,
    pub diagnostics: Vec<Diagnostic>,
}

#[derive(Clone)]
enum Lexeme<'src> {
    Token(Token<'src>),
    Comment(CommentKind, bool),
    Text(&'src str),
}

// `Simple` errors carry only a span: the lexer words its own message, and
// building `Rich` expected-sets on every failed alternative cost most of the
// lexing time.
type LexErr<'src> = extra::Err<Simple<'src, char, SimpleSpan>>;

fn lexer<'src>() -> impl Parser<'src, &'src str, Vec<(Lexeme<'src>, SimpleSpan)>, LexErr<'src>> {
    let digits = text::digits(10);
    let number = just('-')
        .or_not()
        .then(digits)
        .then(just('.').then(digits).or_not())
        .then(
            one_of("eE")
                .then(one_of("+-").or_not())
                .then(digits)
                .or_not(),
        )
        .to_slice()
        .map(|s: &str| Lexeme::Text(s));

    let word = text::ascii::ident().map(|w: &str| Lexeme::Token(Token::Word(w)));

    let op = choice((just("<="), just(">="), just("<"), just(">"), just("=")))
        .map(|o: &str| Lexeme::Token(Token::Op(o)));

    let line_comment = just("//")
        .then(any().and_is(just('\n').not()).repeated())
        .to(Lexeme::Comment(CommentKind::Line, true));
    let block_comment = just("/*")
        .then(any().and_is(just("*/").not()).repeated())
        .then(just("*/").or_not())
        .map(|(_, close)| Lexeme::Comment(CommentKind::Block, close.is_some()));

    let ctrl = one_of("{}[](),/").map(|c| Lexeme::Token(Token::Ctrl(c)));

    // Most frequent first; comments before `/`.
    let lexeme = choice((word, number, line_comment, block_comment, op, ctrl));

    lexeme
        .map_with(|l, e| (l, e.span()))
        .padded()
        .recover_with(skip_then_retry_until(any().ignored(), end()))
        .repeated()
        .collect()
        .padded()
        .then_ignore(end())
}

/// Splits `source` into tokens and comments.
pub fn lex(source: &str) -> Lexed<'_> {
    let (lexemes, errors) = lexer().parse(source).into_output_errors();
    let mut out = Lexed::default();
    for e in errors {
        let span = Span::from(*e.span());
        let found = source.get(span.range()).unwrap_or("").chars().next();
        let message = match found {
            Some(c) => format!("invalid character `{}`", c.escape_debug()),
            None => "unexpected end of input".to_string(),
        };
        out.diagnostics.push(
            Diagnostic::error(Code::InvalidCharacter, message)
                .with_label(span, "not part of any token")
                .with_help("a script is made of words, numbers, `{ } [ ] ( ) , /`, comparisons and comments"),
        );
    }
    for (lexeme, span) in lexemes.unwrap_or_default() {
        let text = &source[span.into_range()];
        match lexeme {
            Lexeme::Token(t) => out.tokens.push((t, span)),
            Lexeme::Text(t) => match t.parse::<f64>() {
                Ok(v) if v.is_finite() => out.tokens.push((Token::Number(v), span)),
                _ => {
                    out.diagnostics.push(
                        Diagnostic::error(
                            Code::InvalidNumber,
                            format!("number `{t}` is out of range"),
                        )
                        .with_label(span.into(), "not a finite 64-bit number")
                        .with_help("write a number between about -1.8e308 and 1.8e308"),
                    );
                    out.tokens.push((Token::Number(0.0), span));
                }
            },
            Lexeme::Comment(kind, terminated) => {
                if !terminated {
                    out.diagnostics.push(
                        Diagnostic::error(
                            Code::UnterminatedComment,
                            "block comment is never closed",
                        )
                        .with_label(Span::new(span.start..span.start + 2), "opened here")
                        .with_help("close it with `*/`; block comments do not nest"),
                    );
                    continue;
                }
                out.comments.push(RawComment {
                    kind,
                    text: text.trim_end(),
                    span: span.into(),
                });
            }
        }
    }
    out
}
