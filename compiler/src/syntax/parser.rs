//! Tokens to the AST, following grammar/phd.ebnf. Parsing never fails: a
//! statement that does not parse becomes an `Error` node, its diagnostic is
//! reported, and parsing goes on with the next statement.

use super::ast::*;
use super::lexer::Token;
use super::span::Span;
use chumsky::input::ValueInput;
use chumsky::prelude::*;

type Err<'t, 's> = extra::Err<Rich<'t, Token<'s>, SimpleSpan>>;

/// Words that cannot be identifiers or units (grammar/phd.ebnf, `keyword`).
pub const KEYWORDS: &[&str] = &[
    "task",
    "robot",
    "tool",
    "at",
    "supervise",
    "guarded",
    "comply",
    "in",
    "stiffness",
    "force",
    "along",
    "into",
    "path",
    "buffer",
    "move",
    "to",
    "speed",
    "until",
    "or",
    "velocity",
    "distance",
    "within",
    "of",
    "after",
    "evidence",
    "grip",
    "workspace",
    "on",
    "failure",
    "retract",
    "wait",
    "stop",
    "limit",
];

/// Keywords that begin a statement: where recovery after an error resumes.
const STATEMENT_STARTS: &[&str] = &[
    "robot",
    "tool",
    "supervise",
    "guarded",
    "grip",
    "comply",
    "path",
    "move",
    "speed",
    "until",
    "evidence",
    "stiffness",
    "force",
    "on",
    "retract",
    "wait",
    "stop",
    "limit",
];

pub fn is_keyword(word: &str) -> bool {
    KEYWORDS.contains(&word)
}

fn kw<'t, 's: 't, I>(word: &'static str) -> impl Parser<'t, I, (), Err<'t, 's>> + Clone
where
    I: ValueInput<'t, Token = Token<'s>, Span = SimpleSpan> + 't,
{
    just(Token::Word(word)).ignored()
}

fn ctrl<'t, 's: 't, I>(c: char) -> impl Parser<'t, I, (), Err<'t, 's>> + Clone
where
    I: ValueInput<'t, Token = Token<'s>, Span = SimpleSpan> + 't,
{
    just(Token::Ctrl(c)).ignored()
}

fn ident<'t, 's: 't, I>() -> impl Parser<'t, I, Ident, Err<'t, 's>> + Clone
where
    I: ValueInput<'t, Token = Token<'s>, Span = SimpleSpan> + 't,
{
    select! { Token::Word(w) if !is_keyword(w) => w }
        .map_with(|w, e| Ident {
            name: w.to_string(),
            span: sp(e.span()),
        })
        .labelled("identifier")
        .boxed()
}

/// Any word, keywords included (evidence keys).
fn word<'t, 's: 't, I>() -> impl Parser<'t, I, Ident, Err<'t, 's>> + Clone
where
    I: ValueInput<'t, Token = Token<'s>, Span = SimpleSpan> + 't,
{
    select! { Token::Word(w) => w }
        .map_with(|w, e| Ident {
            name: w.to_string(),
            span: sp(e.span()),
        })
        .labelled("name")
        .boxed()
}

fn number<'t, 's: 't, I>() -> impl Parser<'t, I, f64, Err<'t, 's>> + Clone
where
    I: ValueInput<'t, Token = Token<'s>, Span = SimpleSpan> + 't,
{
    select! { Token::Number(n) => n }.labelled("number").boxed()
}

fn unit<'t, 's: 't, I>() -> impl Parser<'t, I, UnitName, Err<'t, 's>> + Clone
where
    I: ValueInput<'t, Token = Token<'s>, Span = SimpleSpan> + 't,
{
    ident()
        .then(ctrl('/').ignore_then(ident()).or_not())
        .map_with(|(num, den), e| UnitName {
            text: crate::units::Unit::text(&num.name, den.as_ref().map(|d| d.name.as_str())),
            span: sp(e.span()),
        })
        .labelled("unit")
        .boxed()
}

fn quantity<'t, 's: 't, I>() -> impl Parser<'t, I, Quantity, Err<'t, 's>> + Clone
where
    I: ValueInput<'t, Token = Token<'s>, Span = SimpleSpan> + 't,
{
    number()
        .then(unit().or_not())
        .map_with(|(value, unit), e| Quantity {
            value,
            unit,
            span: sp(e.span()),
        })
        .boxed()
}

fn vector<'t, 's: 't, I>() -> impl Parser<'t, I, Vector, Err<'t, 's>> + Clone
where
    I: ValueInput<'t, Token = Token<'s>, Span = SimpleSpan> + 't,
{
    number()
        .separated_by(ctrl(','))
        .allow_trailing()
        .collect()
        .delimited_by(ctrl('['), ctrl(']'))
        .map_with(|components, e| Vector {
            components,
            span: sp(e.span()),
        })
        .labelled("vector")
        .boxed()
}

fn vector_quantity<'t, 's: 't, I>() -> impl Parser<'t, I, VectorQuantity, Err<'t, 's>> + Clone
where
    I: ValueInput<'t, Token = Token<'s>, Span = SimpleSpan> + 't,
{
    vector()
        .then(unit().or_not())
        .map_with(|(vector, unit), e| VectorQuantity {
            vector,
            unit,
            span: sp(e.span()),
        })
        .boxed()
}

fn comparison<'t, 's: 't, I>() -> impl Parser<'t, I, Comparison, Err<'t, 's>> + Clone
where
    I: ValueInput<'t, Token = Token<'s>, Span = SimpleSpan> + 't,
{
    select! {
        Token::Op("<") => Comparison::Lt,
        Token::Op("<=") => Comparison::Le,
        Token::Op(">") => Comparison::Gt,
        Token::Op(">=") => Comparison::Ge,
    }
    .labelled("comparison")
    .boxed()
}

fn direction<'t, 's: 't, I>() -> impl Parser<'t, I, Direction, Err<'t, 's>> + Clone
where
    I: ValueInput<'t, Token = Token<'s>, Span = SimpleSpan> + 't,
{
    vector()
        .map(Direction::Vector)
        .or(ident().map(Direction::Named))
        .labelled("direction")
        .boxed()
}

/// Skips the tokens of a statement that did not parse: everything up to the
/// next statement keyword or the `}` of the enclosing block, with bracketed
/// groups skipped whole.
fn skip_statement<'t, 's: 't, I>() -> impl Parser<'t, I, (), Err<'t, 's>> + Clone
where
    I: ValueInput<'t, Token = Token<'s>, Span = SimpleSpan> + 't,
{
    let others = [
        (Token::Ctrl('['), Token::Ctrl(']')),
        (Token::Ctrl('('), Token::Ctrl(')')),
    ];
    let group = nested_delimiters(Token::Ctrl('{'), Token::Ctrl('}'), others, |_| ())
        .or(nested_delimiters(
            Token::Ctrl('['),
            Token::Ctrl(']'),
            [
                (Token::Ctrl('{'), Token::Ctrl('}')),
                (Token::Ctrl('('), Token::Ctrl(')')),
            ],
            |_| (),
        ))
        .or(nested_delimiters(
            Token::Ctrl('('),
            Token::Ctrl(')'),
            [
                (Token::Ctrl('{'), Token::Ctrl('}')),
                (Token::Ctrl('['), Token::Ctrl(']')),
            ],
            |_| (),
        ));
    let start = select! { Token::Word(w) if STATEMENT_STARTS.contains(&w) => () };
    let plain = any().and_is(ctrl('}').not()).ignored();
    let first = group.clone().or(plain.clone());
    let rest = group.or(plain.and_is(start.not()));
    first.then(rest.repeated()).ignored().boxed()
}

/// `{ item* }`, where an item that fails to parse becomes `error`.
fn block<'t, 's: 't, I, K: Clone + 't>(
    item: impl Parser<'t, I, K, Err<'t, 's>> + Clone + 't,
    error: K,
) -> impl Parser<'t, I, Block<K>, Err<'t, 's>> + Clone
where
    I: ValueInput<'t, Token = Token<'s>, Span = SimpleSpan> + 't,
{
    let fallback = error.clone();
    item.recover_with(via_parser(skip_statement().map(move |_| error.clone())))
        .map_with(|kind, e| Item::new(kind, sp(e.span())))
        .repeated()
        .collect()
        .delimited_by(ctrl('{'), ctrl('}'))
        .map_with(|items, e| Block::new(items, sp(e.span())))
        .recover_with(via_parser(nested_delimiters(
            Token::Ctrl('{'),
            Token::Ctrl('}'),
            [
                (Token::Ctrl('['), Token::Ctrl(']')),
                (Token::Ctrl('('), Token::Ctrl(')')),
            ],
            move |span: SimpleSpan| {
                Block::new(vec![Item::new(fallback.clone(), sp(span))], sp(span))
            },
        )))
        .boxed()
}

fn limit<'t, 's: 't, I>() -> impl Parser<'t, I, Limit, Err<'t, 's>> + Clone
where
    I: ValueInput<'t, Token = Token<'s>, Span = SimpleSpan> + 't,
{
    let signal = kw("force")
        .to(Signal::Force)
        .or(kw("speed").to(Signal::Velocity));
    let bound =
        signal
            .then(comparison())
            .then(quantity())
            .map(|((signal, comparison), threshold)| Limit::Bound {
                signal,
                comparison,
                threshold,
            });
    let workspace = kw("workspace")
        .ignore_then(vector())
        .then_ignore(kw("to"))
        .then(vector())
        .then(unit().or_not())
        .map(|((min, max), unit)| Limit::Workspace { min, max, unit });
    bound
        .or(workspace)
        .labelled("limit (force, speed or workspace)")
        .boxed()
}

fn comply<'t, 's: 't, I>() -> impl Parser<'t, I, Comply, Err<'t, 's>> + Clone + 't
where
    I: ValueInput<'t, Token = Token<'s>, Span = SimpleSpan> + 't,
{
    let frame_arg = ident()
        .then(vector())
        .map_with(|(name, vector), e| FrameArg {
            name,
            vector,
            span: sp(e.span()),
        });
    // `tool` is a keyword elsewhere but names a frame here.
    let frame_kind = ident().or(just(Token::Word("tool")).map_with(|_, e| Ident {
        name: "tool".to_string(),
        span: sp(e.span()),
    }));
    let frame = frame_kind
        .then(
            frame_arg
                .separated_by(ctrl(','))
                .collect()
                .delimited_by(ctrl('('), ctrl(')'))
                .or_not(),
        )
        .map_with(|(kind, args), e| Frame {
            kind,
            args: args.unwrap_or_default(),
            span: sp(e.span()),
        });
    let bound_op = comparison().or(just(Token::Op("=")).to(Comparison::Eq));
    // Any word is an axis here: `along` is a keyword elsewhere.
    let bound =
        word()
            .then(bound_op)
            .then(quantity())
            .map_with(|((axis, comparison), value), e| StiffnessBound {
                axis,
                comparison,
                value,
                span: sp(e.span()),
            });
    let stiffness = kw("stiffness")
        .ignore_then(bound.separated_by(ctrl(',')).at_least(1).collect())
        .map(ComplyItem::Stiffness);
    let mode = kw("along")
        .to(ForceMode::Along)
        .or(kw("into").to(ForceMode::Into));
    let force = kw("force")
        .ignore_then(quantity())
        .then(mode)
        .then(direction())
        .map_with(|((magnitude, mode), direction), e| {
            ComplyItem::Force(NominalForce {
                magnitude,
                mode,
                direction,
                span: sp(e.span()),
            })
        });
    let item = stiffness
        .or(force)
        .labelled("compliance statement (stiffness or force)");
    kw("comply")
        .ignore_then(kw("in"))
        .ignore_then(frame)
        .then(block(item, ComplyItem::Error))
        .map(|(frame, body)| Comply { frame, body })
        .boxed()
}

fn predicate<'t, 's: 't, I>() -> impl Parser<'t, I, Predicate, Err<'t, 's>> + Clone
where
    I: ValueInput<'t, Token = Token<'s>, Span = SimpleSpan> + 't,
{
    let signal = kw("force")
        .to(Signal::Force)
        .or(kw("velocity").to(Signal::Velocity));
    let component = signal
        .then(kw("along").ignore_then(direction()).or_not())
        .then(comparison())
        .then(quantity())
        .then(kw("after").ignore_then(quantity()).or_not())
        .map(
            |((((signal, direction), comparison), threshold), after)| PredicateKind::Component {
                signal,
                direction,
                comparison,
                threshold,
                after,
            },
        );
    let distance = kw("distance")
        .ignore_then(comparison())
        .then(quantity())
        .map(|(comparison, threshold)| PredicateKind::Distance {
            comparison,
            threshold,
        });
    let time = just(Token::Word("time"))
        .ignore_then(comparison())
        .then(quantity())
        .map(|(comparison, threshold)| PredicateKind::Time {
            comparison,
            threshold,
        });
    let within = kw("within")
        .ignore_then(quantity())
        .then_ignore(kw("of"))
        .then(vector_quantity())
        .map(|(radius, center)| PredicateKind::Within { radius, center });
    choice((component, distance, time, within))
        .map_with(|kind, e| Predicate {
            kind,
            span: sp(e.span()),
        })
        .labelled("predicate (force, velocity, distance, time or within)")
        .boxed()
}

fn grip<'t, 's: 't, I>() -> impl Parser<'t, I, Grip, Err<'t, 's>> + Clone
where
    I: ValueInput<'t, Token = Token<'s>, Span = SimpleSpan> + 't,
{
    let action = select! {
        Token::Word("open") => GripAction::Open,
        Token::Word("close") => GripAction::Close,
    }
    .labelled("`open` or `close`");
    kw("grip")
        .ignore_then(action)
        .map_with(|action, e| Grip {
            action,
            span: sp(e.span()),
        })
        .boxed()
}

/// `retract 10 mm along -normal at 20 mm/s`, `retract to start at …`.
fn retract<'t, 's: 't, I>() -> impl Parser<'t, I, Retract, Err<'t, 's>> + Clone
where
    I: ValueInput<'t, Token = Token<'s>, Span = SimpleSpan> + 't,
{
    let along = quantity()
        .then_ignore(kw("along"))
        .then(ctrl('-').or_not().map(|m| m.is_some()))
        .then(direction())
        .map(|((distance, reversed), direction)| RetractTarget::Along {
            distance,
            reversed,
            direction,
        });
    let to = kw("to").ignore_then(
        vector_quantity()
            .map(RetractTarget::To)
            .or(ident().map(RetractTarget::Named))
            .labelled("point (a vector or `start`)"),
    );
    kw("retract")
        .ignore_then(along.or(to))
        .then_ignore(kw("at"))
        .then(quantity())
        .map_with(|(target, speed), e| Retract {
            target,
            speed,
            span: sp(e.span()),
        })
        .boxed()
}

/// `on failure { … }`.
fn recovery<'t, 's: 't, I>() -> impl Parser<'t, I, Recovery, Err<'t, 's>> + Clone + 't
where
    I: ValueInput<'t, Token = Token<'s>, Span = SimpleSpan> + 't,
{
    let item = choice((
        retract().map(RecoveryItem::Retract),
        grip().map(RecoveryItem::Grip),
        kw("wait").ignore_then(quantity()).map(RecoveryItem::Wait),
        kw("stop").to(RecoveryItem::Stop),
    ))
    .labelled("recovery action (retract, grip, wait, stop)");
    kw("on")
        .ignore_then(kw("failure"))
        .ignore_then(block(item, RecoveryItem::Error))
        .map_with(|body, e| Recovery {
            body,
            span: sp(e.span()),
        })
        .boxed()
}

fn guarded<'t, 's: 't, I>() -> impl Parser<'t, I, Guarded, Err<'t, 's>> + Clone + 't
where
    I: ValueInput<'t, Token = Token<'s>, Span = SimpleSpan> + 't,
{
    let path = kw("path")
        .ignore_then(
            vector()
                .separated_by(ctrl(','))
                .allow_trailing()
                .collect()
                .delimited_by(ctrl('['), ctrl(']')),
        )
        .then(unit().or_not())
        .then(kw("in").ignore_then(ident()).or_not())
        .then_ignore(kw("buffer"))
        .then(quantity())
        .map_with(|(((points, unit), frame), buffer), e| {
            SubtaskItem::Path(Path {
                points,
                unit,
                frame,
                buffer,
                span: sp(e.span()),
            })
        });
    let move_along = kw("along").ignore_then(direction()).map(MoveTarget::Along);
    let move_to = kw("to")
        .ignore_then(vector_quantity())
        .then(kw("in").ignore_then(ident()).or_not())
        .map(|(point, frame)| MoveTarget::To { point, frame });
    let move_ = kw("move")
        .ignore_then(move_along.or(move_to))
        .map_with(|target, e| {
            SubtaskItem::Move(Move {
                target,
                span: sp(e.span()),
            })
        });
    let speed = kw("speed").ignore_then(quantity()).map(SubtaskItem::Speed);
    let until = kw("until")
        .ignore_then(predicate().separated_by(kw("or")).at_least(1).collect())
        .map_with(|predicates, e| {
            SubtaskItem::Until(Until {
                predicates,
                span: sp(e.span()),
            })
        });
    let entry = word()
        .then(
            vector_quantity()
                .map(EvidenceValue::Vector)
                .or(quantity().map(EvidenceValue::Scalar)),
        )
        .map_with(|(key, value), e| EvidenceEntry {
            key,
            value,
            span: sp(e.span()),
        });
    let evidence = kw("evidence")
        .ignore_then(
            entry
                .separated_by(ctrl(','))
                .allow_trailing()
                .collect()
                .delimited_by(ctrl('{'), ctrl('}')),
        )
        .map_with(|entries, e| {
            SubtaskItem::Evidence(Evidence {
                entries,
                span: sp(e.span()),
            })
        });
    let limit = kw("limit")
        .ignore_then(kw("distance").labelled("`distance`"))
        .ignore_then(quantity())
        .map_with(|distance, e| {
            SubtaskItem::Limit(SubtaskLimit {
                distance,
                span: sp(e.span()),
            })
        });
    let item = choice((
        comply().map(SubtaskItem::Comply),
        path,
        move_,
        speed,
        until,
        evidence,
        recovery().map(SubtaskItem::Recovery),
        limit,
    ))
    .labelled("subtask statement (comply, path, move, speed, until, limit, evidence, on failure)");
    kw("guarded")
        .ignore_then(ident())
        .then(block(item, SubtaskItem::Error))
        .map(|(name, body)| Guarded { name, body })
        .boxed()
}

fn task<'t, 's: 't, I>() -> impl Parser<'t, I, Task, Err<'t, 's>> + Clone + 't
where
    I: ValueInput<'t, Token = Token<'s>, Span = SimpleSpan> + 't,
{
    // A robot is named as its URDF names it, keywords included (`robot robot`).
    let robot = kw("robot").ignore_then(word()).map(TaskItem::Robot);
    let tool = kw("tool")
        .ignore_then(ident())
        .then_ignore(kw("at"))
        .then(vector_quantity())
        .map(|(name, offset)| TaskItem::Tool(Tool { name, offset }));
    let supervise = kw("supervise")
        .ignore_then(block(limit(), Limit::Error))
        .map(TaskItem::Supervise);
    let item = choice((
        robot,
        tool,
        supervise,
        guarded().map(TaskItem::Guarded),
        grip().map(TaskItem::Grip),
        recovery().map(TaskItem::Recovery),
    ))
    .labelled("task statement (robot, tool, supervise, guarded, grip, on failure)");
    kw("task")
        .ignore_then(ident())
        .then(block(item, TaskItem::Error))
        .map_with(|(name, body), e| Task {
            name,
            body,
            span: sp(e.span()),
        })
        .boxed()
}

/// The whole file: one task, then nothing but comments.
pub fn file_parser<'t, 's: 't, I>() -> impl Parser<'t, I, Task, Err<'t, 's>> + 't
where
    I: ValueInput<'t, Token = Token<'s>, Span = SimpleSpan> + 't,
{
    task()
        .then(
            any()
                .map_with(|_, e| e.span())
                .repeated()
                .collect::<Vec<SimpleSpan>>(),
        )
        .validate(|(task, junk), _, emitter| {
            if let (Some(first), Some(last)) = (junk.first(), junk.last()) {
                emitter.emit(Rich::custom(
                    SimpleSpan::from(first.start..last.end),
                    "a file holds one task: nothing may follow its closing `}`",
                ));
            }
            task
        })
}

/// The span of a whole source of `len` bytes.
pub fn file_span(len: usize) -> Span {
    Span::new(0..len)
}

fn sp(span: SimpleSpan) -> Span {
    Span::from(span)
}
