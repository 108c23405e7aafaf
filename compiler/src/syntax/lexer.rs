//! Characters to tokens. Comments are kept aside (the printer needs them);
//! the lexer never fails: bad characters become diagnostics and are skipped.
//! logos does the matching: chumsky's character parsers cost ten times more.

use super::ast::CommentKind;
use super::span::Span;
use crate::diagnostics::{Code, Diagnostic};
use chumsky::span::SimpleSpan;
use logos::Logos;
use std::fmt;

#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Token<'src> {
    /// An identifier, keyword or unit: which one is up to the parser.
    Word(&'src str),
    Number(f64),
    /// One of `{ } [ ] ( ) , / -` (a `-` not part of a number negates a
    /// direction: `-normal`).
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

/// The lexemes, as logos recognises them (longest match wins, so a closed
/// block comment beats a bare `/*`, and `<=` beats `<`).
#[derive(Logos, Debug, Clone, Copy, PartialEq)]
#[logos(skip r"\s+")]
enum Lexeme {
    #[regex(r"[A-Za-z_][A-Za-z0-9_]*")]
    Word,
    #[regex(r"-?[0-9]+(\.[0-9]+)?([eE][+-]?[0-9]+)?")]
    Number,
    #[regex(r"//[^\n]*", allow_greedy = true)] // a line comment ends at its newline
    LineComment,
    #[regex(r"/\*([^*]|\*+[^*/])*\*+/")]
    BlockComment,
    /// `/*` with no `*/` after it: the rest of the file is comment.
    #[token("/*")]
    UnterminatedComment,
    #[regex(r"<=|>=|<|>|=")]
    Op,
    #[regex(r"[{}\[\](),/-]")]
    Ctrl,
}

/// Splits `source` into tokens and comments.
pub fn lex(source: &str) -> Lexed<'_> {
    // About a token per four bytes of script: reserved once, not grown
    // (and copied) a dozen times on a large file.
    let mut out = Lexed {
        tokens: Vec::with_capacity(source.len() / 4),
        ..Lexed::default()
    };
    let mut lexer = Lexeme::lexer(source);
    // Consecutive bad characters make one report.
    let mut bad: Option<std::ops::Range<usize>> = None;
    while let Some(lexeme) = lexer.next() {
        let range = lexer.span();
        let Ok(lexeme) = lexeme else {
            bad = Some(match bad.take() {
                Some(b) if b.end == range.start => b.start..range.end,
                Some(b) => {
                    out.diagnostics.push(invalid(source, b));
                    range
                }
                None => range,
            });
            continue;
        };
        if let Some(b) = bad.take() {
            out.diagnostics.push(invalid(source, b));
        }
        let text = &source[range.clone()];
        let span = SimpleSpan::from(range.clone());
        match lexeme {
            Lexeme::Word => out.tokens.push((Token::Word(text), span)),
            Lexeme::Op => out.tokens.push((Token::Op(text), span)),
            Lexeme::Ctrl => out
                .tokens
                .push((Token::Ctrl(text.chars().next().unwrap_or('?')), span)),
            Lexeme::Number => match text.parse::<f64>() {
                Ok(v) if v.is_finite() => out.tokens.push((Token::Number(v), span)),
                _ => {
                    out.diagnostics.push(
                        Diagnostic::error(
                            Code::InvalidNumber,
                            format!("number `{text}` is out of range"),
                        )
                        .with_label(span.into(), "not a finite 64-bit number")
                        .with_help("write a number between about -1.8e308 and 1.8e308"),
                    );
                    out.tokens.push((Token::Number(0.0), span));
                }
            },
            Lexeme::LineComment => out.comments.push(RawComment {
                kind: CommentKind::Line,
                text: text.trim_end(),
                span: span.into(),
            }),
            Lexeme::BlockComment => out.comments.push(RawComment {
                kind: CommentKind::Block,
                text,
                span: span.into(),
            }),
            Lexeme::UnterminatedComment => {
                out.diagnostics.push(
                    Diagnostic::error(Code::UnterminatedComment, "block comment is never closed")
                        .with_label(Span::new(range.start..range.start + 2), "opened here")
                        .with_help("close it with `*/`; block comments do not nest"),
                );
                return out;
            }
        }
    }
    if let Some(b) = bad {
        out.diagnostics.push(invalid(source, b));
    }
    out
}

fn invalid(source: &str, range: std::ops::Range<usize>) -> Diagnostic {
    let found = source.get(range.clone()).and_then(|s| s.chars().next());
    let message = match found {
        Some(c) => format!("invalid character `{}`", c.escape_debug()),
        None => "invalid character".to_string(),
    };
    Diagnostic::error(Code::InvalidCharacter, message)
        .with_label(Span::new(range), "not part of any token")
        .with_help(
            "a script is made of words, numbers, `{ } [ ] ( ) , / -`, comparisons and comments",
        )
}
