//! A hand-written parser for files without syntax errors: the grammar of
//! [`super::parser`] (grammar/phd.ebnf) as plain recursive descent over the
//! same tokens, giving the same tree with the same spans. It gives up
//! (`None`) at the first token the grammar does not take, and the chumsky
//! parser then parses the file again with its recovery and diagnostics, so
//! only clean files take this path. chumsky's rich errors, made for every
//! alternative it tries, cost several times the parse itself on a large
//! clean file.
//!
//! Giving up is always safe; taking a file is exact only if every choice
//! below is made as chumsky makes it: alternatives in the same order, each
//! optional part taken whenever it parses (PEG, no backtracking into a
//! part once taken), a node's span from the start of its first token to the
//! end of its last.

use super::ast::*;
use super::lexer::{RawComment, Token, Tokens};
use super::parser::is_keyword;
use super::span::Span;
use crate::diagnostics::Diagnostic;
use chumsky::span::SimpleSpan;

/// What the lexer gave besides tokens: comments and diagnostics.
pub(super) type Aside<'s> = (Vec<RawComment<'s>>, Vec<Diagnostic>);

/// The task of a file that parses without errors, with its comments and
/// lexer diagnostics, else `None`.
pub(super) fn parse_clean(source: &str) -> Option<(Task, Aside<'_>)> {
    let mut p = Fast {
        tokens: Tokens::new(source),
        taken: Vec::with_capacity(256),
        base: 0,
        pos: 0,
    };
    let task = p.task()?;
    p.peek().is_none().then_some(())?;
    Some((task, (p.tokens.comments, p.tokens.diagnostics)))
}

/// Recursive descent over the tokens as the lexer gives them. Token `i`
/// (counted from the file's start) is `taken[i - base]`: between the
/// task's items the tokens before the last one are forgotten, so a large
/// file is never held as tokens all at once.
struct Fast<'s> {
    tokens: Tokens<'s>,
    taken: Vec<(Token<'s>, SimpleSpan)>,
    base: usize,
    pos: usize,
}

impl<'s> Fast<'s> {
    fn at(&self, i: usize) -> &(Token<'s>, SimpleSpan) {
        &self.taken[i - self.base]
    }

    fn peek(&mut self) -> Option<Token<'s>> {
        while self.pos - self.base >= self.taken.len() {
            let next = self.tokens.next()?;
            self.taken.push(next);
        }
        Some(self.at(self.pos).0)
    }

    fn bump(&mut self) -> Option<Token<'s>> {
        let t = self.peek()?;
        self.pos += 1;
        Some(t)
    }

    /// The span from the token at `start` to the last one taken.
    fn span(&self, start: usize) -> Span {
        let end = self.at(self.pos.max(start + 1) - 1).1.end;
        Span::new(self.at(start).1.start..end)
    }

    /// The span from byte `offset` to the end of the last token taken.
    fn span_from(&self, offset: usize) -> Span {
        Span::new(offset..self.at(self.pos - 1).1.end)
    }

    /// Where the next token starts, bytes.
    fn offset(&mut self) -> Option<usize> {
        self.peek()?;
        Some(self.at(self.pos).1.start)
    }

    /// Forgets the tokens before the last one taken: no node still being
    /// parsed starts there (its start is kept as an offset).
    fn forget_taken(&mut self) {
        let keep_from = self.pos.saturating_sub(1).max(self.base);
        self.taken.drain(..keep_from - self.base);
        self.base = keep_from;
    }

    /// Takes `token` if it is next.
    fn eat(&mut self, token: Token<'_>) -> bool {
        let hit = self.peek() == Some(token);
        self.pos += usize::from(hit);
        hit
    }

    fn expect(&mut self, token: Token<'_>) -> Option<()> {
        self.eat(token).then_some(())
    }

    fn kw(&mut self, word: &str) -> Option<()> {
        self.expect(Token::Word(word))
    }

    /// A word taken as a name: `any` lets keywords through.
    fn name(&mut self, any: bool) -> Option<Ident> {
        let start = self.pos;
        let word = match self.peek()? {
            Token::Word(w) if any || !is_keyword(w) => w,
            _ => return None,
        };
        self.pos += 1;
        Some(Ident {
            name: word.to_string(),
            span: self.span(start),
        })
    }

    /// A word that is not a keyword, as written (a unit's part).
    fn word(&mut self) -> Option<&'s str> {
        match self.peek()? {
            Token::Word(w) if !is_keyword(w) => {
                self.pos += 1;
                Some(w)
            }
            _ => None,
        }
    }

    fn ident(&mut self) -> Option<Ident> {
        self.name(false)
    }

    fn number(&mut self) -> Option<f64> {
        match self.peek()? {
            Token::Number(n) => {
                self.pos += 1;
                Some(n)
            }
            _ => None,
        }
    }

    /// `p` if it parses, else nothing taken (chumsky's `or_not`).
    fn optional<T>(&mut self, p: impl FnOnce(&mut Self) -> Option<T>) -> Option<T> {
        let save = self.pos;
        let out = p(self);
        if out.is_none() {
            self.pos = save;
        }
        out
    }

    /// `item (sep item)*`, at least `at_least` (0 or 1) items; a trailing
    /// separator is taken when `trailing` (chumsky's `separated_by`).
    fn separated<T>(
        &mut self,
        sep: Token<'_>,
        trailing: bool,
        at_least: usize,
        mut item: impl FnMut(&mut Self) -> Option<T>,
    ) -> Option<Vec<T>> {
        let mut out = Vec::new();
        match self.optional(&mut item) {
            Some(first) => out.push(first),
            None if at_least > 0 => return None,
            None => return Some(out),
        }
        loop {
            let before_sep = self.pos;
            if !self.eat(sep) {
                return Some(out);
            }
            match self.optional(&mut item) {
                Some(next) => out.push(next),
                None => {
                    if !trailing {
                        self.pos = before_sep;
                    }
                    return Some(out);
                }
            }
        }
    }

    fn unit(&mut self) -> Option<UnitName> {
        let start = self.pos;
        let num = self.word()?;
        let den = self.optional(|p| {
            p.expect(Token::Ctrl('/'))?;
            p.word()
        });
        let text = crate::units::Unit::text(num, den);
        Some(UnitName {
            text,
            span: self.span(start),
        })
    }

    fn quantity(&mut self) -> Option<Quantity> {
        let start = self.pos;
        let value = self.number()?;
        let unit = self.optional(Self::unit);
        Some(Quantity {
            value,
            unit,
            span: self.span(start),
        })
    }

    fn vector(&mut self) -> Option<Vector> {
        let start = self.pos;
        self.expect(Token::Ctrl('['))?;
        let components = self.separated(Token::Ctrl(','), true, 0, Self::number)?;
        self.expect(Token::Ctrl(']'))?;
        Some(Vector {
            components,
            span: self.span(start),
        })
    }

    fn vector_quantity(&mut self) -> Option<VectorQuantity> {
        let start = self.pos;
        let vector = self.vector()?;
        let unit = self.optional(Self::unit);
        Some(VectorQuantity {
            vector,
            unit,
            span: self.span(start),
        })
    }

    fn comparison(&mut self) -> Option<Comparison> {
        let c = match self.peek()? {
            Token::Op("<") => Comparison::Lt,
            Token::Op("<=") => Comparison::Le,
            Token::Op(">") => Comparison::Gt,
            Token::Op(">=") => Comparison::Ge,
            _ => return None,
        };
        self.pos += 1;
        Some(c)
    }

    fn direction(&mut self) -> Option<Direction> {
        match self.peek()? {
            Token::Ctrl('[') => self.vector().map(Direction::Vector),
            _ => self.ident().map(Direction::Named),
        }
    }

    /// `{ item* }`: an item that does not parse gives up.
    fn block<K>(&mut self, mut item: impl FnMut(&mut Self) -> Option<K>) -> Option<Block<K>> {
        let start = self.pos;
        self.expect(Token::Ctrl('{'))?;
        let mut items = Vec::new();
        while !self.eat(Token::Ctrl('}')) {
            let at = self.pos;
            let kind = item(self)?;
            items.push(Item::new(kind, self.span(at)));
        }
        Some(Block::new(items, self.span(start)))
    }

    fn task(&mut self) -> Option<Task> {
        let start = self.offset()?;
        self.kw("task")?;
        let name = self.ident()?;
        let body = self.task_body()?;
        Some(Task {
            name,
            body,
            span: self.span_from(start),
        })
    }

    /// The task's `{ item* }` as [`Self::block`] parses it, the tokens of
    /// each item forgotten once it is parsed.
    fn task_body(&mut self) -> Option<Block<TaskItem>> {
        let open = self.offset()?;
        self.expect(Token::Ctrl('{'))?;
        let mut items = Vec::new();
        while !self.eat(Token::Ctrl('}')) {
            self.forget_taken();
            let at = self.pos;
            let kind = self.task_item()?;
            items.push(Item::new(kind, self.span(at)));
        }
        Some(Block::new(items, self.span_from(open)))
    }

    fn task_item(&mut self) -> Option<TaskItem> {
        let Token::Word(w) = self.peek()? else {
            return None;
        };
        match w {
            "robot" => {
                self.pos += 1;
                self.name(true).map(TaskItem::Robot)
            }
            "tool" => {
                self.pos += 1;
                let name = self.ident()?;
                self.kw("at")?;
                let offset = self.vector_quantity()?;
                Some(TaskItem::Tool(Tool { name, offset }))
            }
            "supervise" => {
                self.pos += 1;
                self.block(Self::limit).map(TaskItem::Supervise)
            }
            "guarded" => self.guarded().map(TaskItem::Guarded),
            "grip" => self.grip().map(TaskItem::Grip),
            "on" => self.recovery().map(TaskItem::Recovery),
            _ => None,
        }
    }
}

/// Statements inside the blocks, in the order of `parser.rs`.
impl Fast<'_> {
    fn limit(&mut self) -> Option<Limit> {
        let signal = match self.bump()? {
            Token::Word("force") => Signal::Force,
            Token::Word("speed") => Signal::Velocity,
            Token::Word("workspace") => {
                let min = self.vector()?;
                self.kw("to")?;
                let max = self.vector()?;
                let unit = self.optional(Self::unit);
                return Some(Limit::Workspace { min, max, unit });
            }
            _ => return None,
        };
        let comparison = self.comparison()?;
        let threshold = self.quantity()?;
        Some(Limit::Bound {
            signal,
            comparison,
            threshold,
        })
    }

    fn frame(&mut self) -> Option<Frame> {
        let start = self.pos;
        // `tool` is a keyword elsewhere but names a frame here.
        let kind = match self.peek()? {
            Token::Word("tool") => self.name(true)?,
            _ => self.ident()?,
        };
        let args = self.optional(|p| {
            p.expect(Token::Ctrl('('))?;
            let args = p.separated(Token::Ctrl(','), false, 0, |p| {
                let at = p.pos;
                let name = p.ident()?;
                let vector = p.vector()?;
                Some(FrameArg {
                    name,
                    vector,
                    span: p.span(at),
                })
            })?;
            p.expect(Token::Ctrl(')'))?;
            Some(args)
        });
        Some(Frame {
            kind,
            args: args.unwrap_or_default(),
            span: self.span(start),
        })
    }

    fn stiffness_bound(&mut self) -> Option<StiffnessBound> {
        let start = self.pos;
        // Any word is an axis here: `along` is a keyword elsewhere.
        let axis = self.name(true)?;
        let comparison = match self.peek()? {
            Token::Op("=") => {
                self.pos += 1;
                Comparison::Eq
            }
            _ => self.comparison()?,
        };
        let value = self.quantity()?;
        Some(StiffnessBound {
            axis,
            comparison,
            value,
            span: self.span(start),
        })
    }

    fn comply_item(&mut self) -> Option<ComplyItem> {
        let start = self.pos;
        match self.bump()? {
            Token::Word("stiffness") => self
                .separated(Token::Ctrl(','), false, 1, Self::stiffness_bound)
                .map(ComplyItem::Stiffness),
            Token::Word("force") => {
                let magnitude = self.quantity()?;
                let mode = match self.bump()? {
                    Token::Word("along") => ForceMode::Along,
                    Token::Word("into") => ForceMode::Into,
                    _ => return None,
                };
                let direction = self.direction()?;
                Some(ComplyItem::Force(NominalForce {
                    magnitude,
                    mode,
                    direction,
                    span: self.span(start),
                }))
            }
            _ => None,
        }
    }

    fn comply(&mut self) -> Option<Comply> {
        self.kw("comply")?;
        self.kw("in")?;
        let frame = self.frame()?;
        let body = self.block(Self::comply_item)?;
        Some(Comply { frame, body })
    }

    fn predicate(&mut self) -> Option<Predicate> {
        let start = self.pos;
        let kind = match self.bump()? {
            Token::Word(w @ ("force" | "velocity")) => {
                let signal = if w == "force" {
                    Signal::Force
                } else {
                    Signal::Velocity
                };
                let direction = self.optional(|p| {
                    p.kw("along")?;
                    p.direction()
                });
                let comparison = self.comparison()?;
                let threshold = self.quantity()?;
                let after = self.optional(|p| {
                    p.kw("after")?;
                    p.quantity()
                });
                PredicateKind::Component {
                    signal,
                    direction,
                    comparison,
                    threshold,
                    after,
                }
            }
            Token::Word("distance") => PredicateKind::Distance {
                comparison: self.comparison()?,
                threshold: self.quantity()?,
            },
            Token::Word("time") => PredicateKind::Time {
                comparison: self.comparison()?,
                threshold: self.quantity()?,
            },
            Token::Word("within") => {
                let radius = self.quantity()?;
                self.kw("of")?;
                let center = self.vector_quantity()?;
                PredicateKind::Within { radius, center }
            }
            _ => return None,
        };
        Some(Predicate {
            kind,
            span: self.span(start),
        })
    }

    fn grip(&mut self) -> Option<Grip> {
        let start = self.pos;
        self.kw("grip")?;
        let action = match self.bump()? {
            Token::Word("open") => GripAction::Open,
            Token::Word("close") => GripAction::Close,
            _ => return None,
        };
        Some(Grip {
            action,
            span: self.span(start),
        })
    }

    fn retract(&mut self) -> Option<Retract> {
        let start = self.pos;
        self.kw("retract")?;
        let target = if self.kw("to").is_some() {
            match self.peek()? {
                Token::Ctrl('[') => RetractTarget::To(self.vector_quantity()?),
                _ => RetractTarget::Named(self.ident()?),
            }
        } else {
            let distance = self.quantity()?;
            self.kw("along")?;
            let reversed = self.eat(Token::Ctrl('-'));
            let direction = self.direction()?;
            RetractTarget::Along {
                distance,
                reversed,
                direction,
            }
        };
        self.kw("at")?;
        let speed = self.quantity()?;
        Some(Retract {
            target,
            speed,
            span: self.span(start),
        })
    }

    fn recovery_item(&mut self) -> Option<RecoveryItem> {
        match self.peek()? {
            Token::Word("retract") => self.retract().map(RecoveryItem::Retract),
            Token::Word("grip") => self.grip().map(RecoveryItem::Grip),
            Token::Word("wait") => {
                self.pos += 1;
                self.quantity().map(RecoveryItem::Wait)
            }
            Token::Word("stop") => {
                self.pos += 1;
                Some(RecoveryItem::Stop)
            }
            _ => None,
        }
    }

    fn recovery(&mut self) -> Option<Recovery> {
        let start = self.pos;
        self.kw("on")?;
        self.kw("failure")?;
        let body = self.block(Self::recovery_item)?;
        Some(Recovery {
            body,
            span: self.span(start),
        })
    }

    fn guarded(&mut self) -> Option<Guarded> {
        self.kw("guarded")?;
        let name = self.ident()?;
        let body = self.block(Self::subtask_item)?;
        Some(Guarded { name, body })
    }

    fn subtask_item(&mut self) -> Option<SubtaskItem> {
        let Token::Word(w) = self.peek()? else {
            return None;
        };
        match w {
            "comply" => self.comply().map(SubtaskItem::Comply),
            "path" => self.path().map(SubtaskItem::Path),
            "move" => self.move_().map(SubtaskItem::Move),
            "speed" => {
                self.pos += 1;
                self.quantity().map(SubtaskItem::Speed)
            }
            "until" => {
                let start = self.pos;
                self.pos += 1;
                let predicates = self.separated(Token::Word("or"), false, 1, Self::predicate)?;
                Some(SubtaskItem::Until(Until {
                    predicates,
                    span: self.span(start),
                }))
            }
            "evidence" => self.evidence().map(SubtaskItem::Evidence),
            "limit" => {
                let start = self.pos;
                self.pos += 1;
                self.kw("distance")?;
                let distance = self.quantity()?;
                Some(SubtaskItem::Limit(SubtaskLimit {
                    distance,
                    span: self.span(start),
                }))
            }
            "on" => self.recovery().map(SubtaskItem::Recovery),
            _ => None,
        }
    }

    /// ` in frame`, when it parses.
    fn in_frame(&mut self) -> Option<Ident> {
        self.optional(|p| {
            p.kw("in")?;
            p.ident()
        })
    }

    fn path(&mut self) -> Option<Path> {
        let start = self.pos;
        self.kw("path")?;
        self.expect(Token::Ctrl('['))?;
        let points = self.separated(Token::Ctrl(','), true, 0, Self::vector)?;
        self.expect(Token::Ctrl(']'))?;
        let unit = self.optional(Self::unit);
        let frame = self.in_frame();
        self.kw("buffer")?;
        let buffer = self.quantity()?;
        Some(Path {
            points,
            unit,
            frame,
            buffer,
            span: self.span(start),
        })
    }

    fn move_(&mut self) -> Option<Move> {
        let start = self.pos;
        self.kw("move")?;
        let target = match self.bump()? {
            Token::Word("along") => MoveTarget::Along(self.direction()?),
            Token::Word("to") => {
                let point = self.vector_quantity()?;
                let frame = self.in_frame();
                MoveTarget::To { point, frame }
            }
            _ => return None,
        };
        Some(Move {
            target,
            span: self.span(start),
        })
    }

    fn evidence(&mut self) -> Option<Evidence> {
        let start = self.pos;
        self.kw("evidence")?;
        self.expect(Token::Ctrl('{'))?;
        let entries = self.separated(Token::Ctrl(','), true, 0, |p| {
            let at = p.pos;
            let key = p.name(true)?;
            let value = match p.peek()? {
                Token::Ctrl('[') => EvidenceValue::Vector(p.vector_quantity()?),
                _ => EvidenceValue::Scalar(p.quantity()?),
            };
            Some(EvidenceEntry {
                key,
                value,
                span: p.span(at),
            })
        })?;
        self.expect(Token::Ctrl('}'))?;
        Some(Evidence {
            entries,
            span: self.span(start),
        })
    }
}
