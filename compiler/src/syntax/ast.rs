//! The abstract syntax tree of a `.phd` task script.
//!
//! One tree serves the parser (which builds it from text), the analysis
//! (which builds it from demonstrations), the printer and the checker. Every
//! node carries a [`Span`]; statements carry the comments that belong to them
//! so that formatting keeps them. Quantities keep the unit as written: the
//! checker, not the parser, decides whether it is the right one.

use super::span::Span;
use std::borrow::Cow;

/// A name, as written.
#[derive(Debug, Clone, PartialEq)]
pub struct Ident {
    pub name: String,
    pub span: Span,
}

/// A unit as written after a number (`mm`, `N/mm`); resolved by the checker.
/// A known unit's text is its static symbol: no allocation per quantity.
#[derive(Debug, Clone, PartialEq)]
pub struct UnitName {
    pub text: Cow<'static, str>,
    pub span: Span,
}

/// A number with an optional unit (`2.5 mm`).
#[derive(Debug, Clone, PartialEq)]
pub struct Quantity {
    pub value: f64,
    pub unit: Option<UnitName>,
    pub span: Span,
}

/// A bracketed list of numbers (`[0, -0.6, -0.8]`).
#[derive(Debug, Clone, PartialEq)]
pub struct Vector {
    pub components: Vec<f64>,
    pub span: Span,
}

/// A vector with an optional unit (`[0, 0, 105] mm`).
#[derive(Debug, Clone, PartialEq)]
pub struct VectorQuantity {
    pub vector: Vector,
    pub unit: Option<UnitName>,
    pub span: Span,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum CommentKind {
    Line,
    Block,
}

/// A comment, with its delimiters (`// …` or `/* … */`).
#[derive(Debug, Clone, PartialEq)]
pub struct Comment {
    pub kind: CommentKind,
    pub text: String,
    pub span: Span,
}

/// Comments attached to a statement: the ones on the lines above it, and
/// the ones after it on its last line.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Trivia {
    pub leading: Vec<Comment>,
    pub trailing: Vec<Comment>,
}

/// A statement in a block: its kind, its comments and its span.
#[derive(Debug, Clone, PartialEq)]
pub struct Item<K> {
    pub kind: K,
    pub comments: Trivia,
    pub span: Span,
}

impl<K> Item<K> {
    pub fn new(kind: K, span: Span) -> Item<K> {
        Item {
            kind,
            comments: Trivia::default(),
            span,
        }
    }
}

/// A braced block of statements, with the comments after its last one.
#[derive(Debug, Clone, PartialEq)]
pub struct Block<K> {
    pub items: Vec<Item<K>>,
    /// Comments on the line of the opening `{`, before any statement.
    pub opening: Vec<Comment>,
    /// Comments after the last statement, on lines of their own.
    pub dangling: Vec<Comment>,
    /// From `{` to `}`.
    pub span: Span,
}

impl<K> Block<K> {
    pub fn new(items: Vec<Item<K>>, span: Span) -> Block<K> {
        Block {
            items,
            opening: Vec::new(),
            dangling: Vec::new(),
            span,
        }
    }
}

/// A whole source file: one task, and the comments around it.
#[derive(Debug, Clone, PartialEq)]
pub struct File {
    pub leading: Vec<Comment>,
    /// `None` only when the file could not be parsed at all.
    pub task: Option<Task>,
    pub trailing: Vec<Comment>,
    pub span: Span,
}

#[derive(Debug, Clone, PartialEq)]
pub struct Task {
    pub name: Ident,
    pub body: Block<TaskItem>,
    pub span: Span,
}

#[derive(Debug, Clone, PartialEq)]
pub enum TaskItem {
    Robot(Ident),
    Tool(Tool),
    Supervise(Block<Limit>),
    Guarded(Guarded),
    Grip(Grip),
    /// What to do when a subtask with no recovery of its own fails.
    Recovery(Recovery),
    /// A statement that did not parse; its diagnostic was reported.
    Error,
}

/// `tool gripper at [0, 0, 105] mm`: the tool frame in the robot's flange frame.
#[derive(Debug, Clone, PartialEq)]
pub struct Tool {
    pub name: Ident,
    pub offset: VectorQuantity,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum GripAction {
    Open,
    Close,
}

#[derive(Debug, Clone, PartialEq)]
pub struct Grip {
    pub action: GripAction,
    pub span: Span,
}

/// What a limit or predicate measures.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Signal {
    Force,
    /// Speed of the tool (supervise) or a velocity component (until).
    Velocity,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Comparison {
    Lt,
    Le,
    Gt,
    Ge,
    /// Only in stiffness bounds: a value, not a range.
    Eq,
}

/// One limit of the `supervise` envelope (`force < 16 N`).
#[derive(Debug, Clone, PartialEq)]
pub enum Limit {
    Bound {
        signal: Signal,
        comparison: Comparison,
        threshold: Quantity,
    },
    /// `workspace [x, y, z] to [x, y, z] mm`: the box in the base frame
    /// that every motion stays inside (its least and greatest corners).
    Workspace {
        min: Vector,
        max: Vector,
        unit: Option<UnitName>,
    },
    Error,
}

/// A subtask: one contact state (`guarded name { … }`).
#[derive(Debug, Clone, PartialEq)]
pub struct Guarded {
    pub name: Ident,
    pub body: Block<SubtaskItem>,
}

#[derive(Debug, Clone, PartialEq)]
pub enum SubtaskItem {
    Comply(Comply),
    Path(Path),
    Move(Move),
    Speed(Quantity),
    Until(Until),
    Evidence(Evidence),
    /// What to do when this subtask fails.
    Recovery(Recovery),
    /// `limit distance 120 mm`: past it the subtask fails.
    Limit(SubtaskLimit),
    Error,
}

/// `limit distance 120 mm`: how far the tool point may get from where the
/// subtask started (the measure of the `distance` predicate). Reaching it
/// *fails* the subtask, into its `on failure` (else the task's, else a safe
/// stop), where an `until distance` would end it normally.
#[derive(Debug, Clone, PartialEq)]
pub struct SubtaskLimit {
    pub distance: Quantity,
    pub span: Span,
}

/// `comply in surface(normal [..]) { … }`: compliance in a constraint frame.
#[derive(Debug, Clone, PartialEq)]
pub struct Comply {
    pub frame: Frame,
    pub body: Block<ComplyItem>,
}

/// A frame: `world`, `surface(normal [..])`, `edge(direction [..])`.
#[derive(Debug, Clone, PartialEq)]
pub struct Frame {
    pub kind: Ident,
    pub args: Vec<FrameArg>,
    pub span: Span,
}

#[derive(Debug, Clone, PartialEq)]
pub struct FrameArg {
    pub name: Ident,
    pub vector: Vector,
    pub span: Span,
}

#[derive(Debug, Clone, PartialEq)]
pub enum ComplyItem {
    Stiffness(Vec<StiffnessBound>),
    Force(NominalForce),
    Error,
}

/// `x >= 0.8 N/mm`: a bound on the stiffness along one frame axis.
#[derive(Debug, Clone, PartialEq)]
pub struct StiffnessBound {
    pub axis: Ident,
    pub comparison: Comparison,
    pub value: Quantity,
    pub span: Span,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ForceMode {
    /// Push along the direction.
    Along,
    /// Push into the named constraint.
    Into,
}

/// `force 6 N along normal`: the nominal force f_n of the compliance.
#[derive(Debug, Clone, PartialEq)]
pub struct NominalForce {
    pub magnitude: Quantity,
    pub mode: ForceMode,
    pub direction: Direction,
    pub span: Span,
}

/// A direction: a literal vector or a frame axis by name (`normal`, `x`).
#[derive(Debug, Clone, PartialEq)]
pub enum Direction {
    Vector(Vector),
    Named(Ident),
}

/// `path [[..], [..]] mm in surface buffer 2.5 mm`.
#[derive(Debug, Clone, PartialEq)]
pub struct Path {
    pub points: Vec<Vector>,
    pub unit: Option<UnitName>,
    pub frame: Option<Ident>,
    pub buffer: Quantity,
    pub span: Span,
}

#[derive(Debug, Clone, PartialEq)]
pub enum MoveTarget {
    Along(Direction),
    To {
        point: VectorQuantity,
        frame: Option<Ident>,
    },
}

#[derive(Debug, Clone, PartialEq)]
pub struct Move {
    pub target: MoveTarget,
    pub span: Span,
}

/// `until p or q`: the first predicate that holds ends the subtask.
#[derive(Debug, Clone, PartialEq)]
pub struct Until {
    pub predicates: Vec<Predicate>,
    pub span: Span,
}

#[derive(Debug, Clone, PartialEq)]
pub enum PredicateKind {
    /// A force or velocity component (or magnitude, without a direction).
    Component {
        signal: Signal,
        direction: Option<Direction>,
        comparison: Comparison,
        threshold: Quantity,
        /// `after 32 mm`: counts only once the robot is this far from where
        /// the subtask started (a departure's knock is not the landing).
        after: Option<Quantity>,
    },
    Distance {
        comparison: Comparison,
        threshold: Quantity,
    },
    Time {
        comparison: Comparison,
        threshold: Quantity,
    },
    /// The target region: within `radius` of `center`.
    Within {
        radius: Quantity,
        center: VectorQuantity,
    },
}

#[derive(Debug, Clone, PartialEq)]
pub struct Predicate {
    pub kind: PredicateKind,
    pub span: Span,
}

/// `evidence { demos 10, f_max 12 N }`: what analysis measured.
#[derive(Debug, Clone, PartialEq)]
pub struct Evidence {
    pub entries: Vec<EvidenceEntry>,
    pub span: Span,
}

#[derive(Debug, Clone, PartialEq)]
pub struct EvidenceEntry {
    pub key: Ident,
    pub value: EvidenceValue,
    pub span: Span,
}

#[derive(Debug, Clone, PartialEq)]
pub enum EvidenceValue {
    Scalar(Quantity),
    Vector(VectorQuantity),
}

/// `on failure { … }`: what the robot does after a failure (a supervision
/// limit, a guard that never fires, a stale state, lost contact). Only moves
/// a robot can always make safely: back off at a bounded speed, open or
/// close the gripper, wait, stop. A failure during it is a plain safe stop.
#[derive(Debug, Clone, PartialEq)]
pub struct Recovery {
    pub body: Block<RecoveryItem>,
    pub span: Span,
}

#[derive(Debug, Clone, PartialEq)]
pub enum RecoveryItem {
    Retract(Retract),
    Grip(Grip),
    /// `wait 0.5 s`: hold where the robot is, with no force.
    Wait(Quantity),
    /// `stop`: end the recovery here (the task still ends failed).
    Stop,
    Error,
}

/// `retract 10 mm along -normal at 20 mm/s`, `retract to start at 20 mm/s`.
#[derive(Debug, Clone, PartialEq)]
pub struct Retract {
    pub target: RetractTarget,
    /// The speed of the retreat (`at 20 mm/s`); never above `supervise`.
    pub speed: Quantity,
    pub span: Span,
}

#[derive(Debug, Clone, PartialEq)]
pub enum RetractTarget {
    /// A distance along a direction from where the failure left the tool;
    /// `reversed` is a leading `-` (`-normal`: away from the surface).
    Along {
        distance: Quantity,
        reversed: bool,
        direction: Direction,
    },
    /// A point in the base frame.
    To(VectorQuantity),
    /// A named point: `start`, where the failed subtask began.
    Named(Ident),
}

/// The named points a retract may go to.
pub const RETRACT_POINTS: &[&str] = &["start"];
