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
    // Scripts run about 3.5 bytes per token: reserved once, a large file's
    // tokens are not grown (and copied) a dozen times.
    let mut tokens = Tokens::new(source);
    let mut all = Vec::with_capacity(source.len() / 3 + 16);
    all.extend(tokens.by_ref());
    Lexed {
        tokens: all,
        comments: tokens.comments,
        diagnostics: tokens.diagnostics,
    }
}

/// The tokens of `source` as they are lexed, comments and diagnostics
/// kept aside: the hand-written parser takes a clean file's tokens from
/// here one at a time instead of from a vector of the whole file's.
pub struct Tokens<'src> {
    lexer: logos::Lexer<'src, Lexeme>,
    /// Consecutive bad characters make one report.
    bad: Option<std::ops::Range<usize>>,
    done: bool,
    pub comments: Vec<RawComment<'src>>,
    pub diagnostics: Vec<Diagnostic>,
}

impl<'src> Tokens<'src> {
    pub fn new(source: &'src str) -> Self {
        Tokens {
            lexer: Lexeme::lexer(source),
            bad: None,
            done: false,
            comments: Vec::new(),
            diagnostics: Vec::new(),
        }
    }

    fn flush_bad(&mut self) {
        if let Some(b) = self.bad.take() {
            self.diagnostics.push(invalid(self.lexer.source(), b));
        }
    }

    /// A lexeme that is a token as a token, else kept aside (`None`).
    fn token(&mut self, lexeme: Lexeme) -> Option<(Token<'src>, SimpleSpan)> {
        let range = self.lexer.span();
        let text = self.lexer.slice();
        let span = SimpleSpan::from(range.clone());
        let token = match lexeme {
            Lexeme::Word => Token::Word(text),
            Lexeme::Op => Token::Op(text),
            Lexeme::Ctrl => Token::Ctrl(text.chars().next().unwrap_or('?')),
            Lexeme::Number => match text.parse::<f64>() {
                Ok(v) if v.is_finite() => Token::Number(v),
                _ => {
                    self.diagnostics.push(out_of_range(text, span));
                    Token::Number(0.0)
                }
            },
            Lexeme::LineComment | Lexeme::BlockComment => {
                let (kind, text) = match lexeme {
                    Lexeme::LineComment => (CommentKind::Line, text.trim_end()),
                    _ => (CommentKind::Block, text),
                };
                let span = span.into();
                self.comments.push(RawComment { kind, text, span });
                return None;
            }
            Lexeme::UnterminatedComment => {
                self.diagnostics.push(
                    Diagnostic::error(Code::UnterminatedComment, "block comment is never closed")
                        .with_label(Span::new(range.start..range.start + 2), "opened here")
                        .with_help("close it with `*/`; block comments do not nest"),
                );
                self.done = true;
                return None;
            }
        };
        Some((token, span))
    }
}

impl<'src> Iterator for Tokens<'src> {
    type Item = (Token<'src>, SimpleSpan);

    fn next(&mut self) -> Option<Self::Item> {
        while !self.done {
            let Some(lexeme) = self.lexer.next() else {
                self.done = true;
                break;
            };
            let range = self.lexer.span();
            let Ok(lexeme) = lexeme else {
                self.bad = Some(match self.bad.take() {
                    Some(b) if b.end == range.start => b.start..range.end,
                    Some(b) => {
                        self.diagnostics.push(invalid(self.lexer.source(), b));
                        range
                    }
                    None => range,
                });
                continue;
            };
            self.flush_bad();
            if let Some(token) = self.token(lexeme) {
                return Some(token);
            }
        }
        self.flush_bad();
        None
    }
}

fn out_of_range(text: &str, span: SimpleSpan) -> Diagnostic {
    Diagnostic::error(
        Code::InvalidNumber,
        format!("number `{text}` is out of range"),
    )
    .with_label(span.into(), "not a finite 64-bit number")
    .with_help("write a number between about -1.8e308 and 1.8e308")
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
