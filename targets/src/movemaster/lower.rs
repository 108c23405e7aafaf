//! Lowering a checked plan to Movemaster operations (the per-subtask
//! motion is in `motion.rs`, the tests and compliance in `termination.rs`): absolute moves through
//! defined positions (`PD` + `MS`), guarded moves as steps (`DW`) each
//! followed by a test of a contact input bit (`TB`), compliance as the
//! passive wrist pressed to its nominal force. What the robot cannot do is
//! a diagnostic, never dropped.

use super::command::{Command, Hand, Pose, TOOL_LENGTH_MM};
use super::reach::Arm;
use super::recovery::{returns_to_start, Pending};
use crate::profile::{Profile, StepLowering};
use nalgebra::Vector3;
use phd_compiler::check::robot::same_robot;
use phd_compiler::diagnostics::has_errors;
use phd_compiler::plan::{Plan, Recovery, Source, Step};
use phd_compiler::{Code, Diagnostic, Span};

/// The script span of a plan element, for a diagnostic's label.
pub(super) fn span(source: Source) -> Span {
    Span::new(source.start as usize..source.end as usize)
}

/// A jump target before line numbers are assigned.
pub type Label = usize;

/// Where a program line or a position comes from in the script: the
/// source map (`trace.rs`) resolves it to a script line.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Origin {
    /// The `index`-th point of a subtask's `path` or `move to`.
    Point { subtask: Source, index: usize },
    /// The `index`-th predicate of a subtask's `until`.
    Until { subtask: Source, index: usize },
    /// The nominal force of a subtask's `comply` block.
    Press { subtask: Source },
    /// The subtask as a whole (a bound from the profile, not the script).
    Subtask { subtask: Source },
    /// A statement with its own span (a recovery action).
    Statement { source: Source },
}

impl Origin {
    pub fn subtask(&self) -> Source {
        match *self {
            Origin::Point { subtask, .. }
            | Origin::Until { subtask, .. }
            | Origin::Press { subtask }
            | Origin::Subtask { subtask } => subtask,
            Origin::Statement { source } => source,
        }
    }
}

/// A test after each step of a guarded move: `TB ±bit`, and what in the
/// script it stands for.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BitTest {
    pub on: bool,
    pub bit: u8,
    pub from: Origin,
}

/// One operation of the program being built.
#[derive(Debug, Clone, PartialEq)]
pub enum Op {
    Cmd(Command),
    /// `TB ±bit, label`.
    Test {
        on: bool,
        bit: u8,
        to: Label,
        from: Origin,
    },
    /// `GT label`.
    Jump(Label),
    /// `NE value, label`.
    JumpNotEqual {
        value: i32,
        to: Label,
    },
    /// The next command's line.
    Mark(Label),
    /// The next command comes from here in the script.
    Trace(Origin),
    Comment(String),
}

/// The lowered program: positions (immediate `PD`s) and operations.
#[derive(Debug, Clone, PartialEq)]
pub struct Lowered {
    pub tool_length_mm: i32,
    pub positions: Vec<(u32, Pose)>,
    /// Where each position's point is in the script, in `positions` order.
    pub position_origins: Vec<Origin>,
    pub ops: Vec<Op>,
    /// The backend's warnings (E0501 for `after` on a contact input).
    pub warnings: Vec<Diagnostic>,
}

/// Unrolled steps may run this far past the controller's memory before
/// lowering stops generating them (memory stays bounded by it).
const UNROLL_FACTOR: f64 = 16.0;

/// The commands of the compact forms of a guarded move.
const LOOP_COMMANDS: [&str; 6] = ["RC", "NX", "SC", "DC", "CP", "NE"];

/// The counter a `counter` loop counts down (loops never nest).
const COUNTER: u8 = 1;

/// Program lines of one loop around a step with `tests` tests.
fn loop_lines(form: StepLowering, tests: usize) -> f64 {
    let around = match form {
        // RC, NX.
        StepLowering::Repeat | StepLowering::Unrolled => 2,
        // SC; DC, CP, NE.
        StepLowering::Counter => 4,
    };
    (around + 1 + tests) as f64
}

/// The points a guarded move steps through, whatever form writes them:
/// `repeats` equal steps (the step rounded to the controller's 0.1 mm),
/// then a tail that lands on `delta` to the 0.1 mm (one step when the
/// rounding drift is within a step, else steps carrying the remainder).
#[derive(Debug, Clone, PartialEq)]
pub(super) struct StepPlan {
    pub step: Vector3<f64>,
    pub repeats: u64,
    pub tail: Vec<Vector3<f64>>,
}

fn tenth(v: Vector3<f64>) -> Vector3<f64> {
    v.map(|x| (x * 10.0).round() / 10.0)
}

impl StepPlan {
    pub(super) fn new(delta: Vector3<f64>, n: u64, step_mm: f64) -> StepPlan {
        let step = tenth(delta / n as f64);
        let rest = delta - step * (n - 1) as f64;
        let m = ((rest.amax() / step_mm) - 1e-9).ceil().max(1.0) as u64;
        let mut tail = Vec::new();
        let mut done = Vector3::zeros();
        for i in 1..=m {
            let d = tenth(rest * (i as f64 / m as f64) - done);
            done += d;
            tail.push(d);
        }
        let mut plan = StepPlan {
            step,
            repeats: n - 1,
            tail,
        };
        if plan.tail == [step] {
            plan.repeats += 1;
            plan.tail.clear();
        }
        plan
    }
}

pub(super) struct Lowering<'a> {
    pub profile: &'a Profile,
    pub arm: Option<&'a Arm>,
    /// The script's file name, for the comment lines.
    pub script_name: &'a str,
    pub ops: Vec<Op>,
    pub positions: Vec<(u32, Pose)>,
    pub position_origins: Vec<Origin>,
    pub diagnostics: Vec<Diagnostic>,
    pub(super) labels: usize,
    pub(super) hand: Hand,
    pub(super) speed: Option<u8>,
    pub fail: Label,
    pub(super) fail_used: bool,
    /// The current subtask's recovery (its own, else the task's).
    pub(super) recovery: Option<Recovery>,
    /// Recovery blocks failures jump to, written after the program.
    pub(super) pending: Vec<Pending>,
    /// The position `HE` stores each subtask's start in, when a recovery
    /// goes back there.
    pub(super) start_position: Option<u32>,
    /// Program lines the steps unrolled so far: checked before each
    /// unrolling, so `until distance >= 1e308 mm` is refused instead of
    /// generated (a program a little too long is counted exactly by
    /// `file::program`).
    pub(super) step_lines: u64,
}

impl<'a> Lowering<'a> {
    pub fn label(&mut self) -> Label {
        self.labels += 1;
        self.labels
    }

    pub fn cmd(&mut self, c: Command) {
        self.ops.push(Op::Cmd(c));
    }

    /// Records that an unverified command is needed here.
    pub fn need(&mut self, mnemonic: &str, source: Source) {
        let at = span(source);
        if !self.profile.allows(mnemonic)
            && !self.diagnostics.iter().any(|d| {
                d.code == Code::UnverifiedCommand
                    && d.primary_span().same_location(at)
                    && d.message.contains(mnemonic)
            })
        {
            self.diagnostics.push(
                Diagnostic::error(
                    Code::UnverifiedCommand,
                    format!("this subtask needs `{mnemonic}`, which the profile does not enable"),
                )
                .with_label(at, match mnemonic {
                    "TB" => "a guarded move tests a contact input after each step",
                    "GT" => "a guarded move that runs out jumps to the failure end",
                    "TI" => "holding still lowers to a timer",
                    "RC" | "NX" => "a guarded move repeats its step in an `RC` loop",
                    "SC" | "DC" | "CP" | "NE" => "a guarded move counts its steps down on a counter",
                    _ => "this subtask",
                })
                .with_note("no real client was seen to send it (MOVEMASTER.md §2)")
                .with_help(format!(
                    "after checking it against the manual, add \"{mnemonic}\" to `commands.unverified` in the profile{}",
                    if LOOP_COMMANDS.contains(&mnemonic) { ", or set `guarded.lowering = \"unrolled\"`" } else { "" }
                )),
            );
        }
    }

    pub(super) fn pose(&self, p: &Vector3<f64>) -> Pose {
        let c = &self.profile.coordinates;
        [p.x, p.y, p.z, c.tool_pitch_deg, c.tool_roll_deg]
    }

    /// Defines a position for a world point (range- and reach-checked).
    pub(super) fn define(&mut self, p: &Vector3<f64>, origin: Origin) -> u32 {
        let source = origin.subtask();
        let pose = self.pose(p);
        let c = &self.profile.coordinates;
        let ranges = [("x", c.x_mm), ("y", c.y_mm), ("z", c.z_mm)];
        let before = self.diagnostics.len();
        for (i, (axis, r)) in ranges.iter().enumerate() {
            if pose[i] < r[0] || pose[i] > r[1] {
                self.diagnostics.push(
                    Diagnostic::error(
                        Code::PositionOutOfRange,
                        format!(
                            "{axis} = {:.1} mm is outside the controller's range {:.0}..{:.0} mm",
                            pose[i], r[0], r[1]
                        ),
                    )
                    .with_label(span(source), "this point")
                    .with_help(format!(
                        "keep the point within the profile's `coordinates` ranges (profile `{}`), or move the work",
                        self.profile.name
                    )),
                );
            }
        }
        // Out of the controller's range is the first error; reach after.
        if let Some(arm) = self.arm.filter(|_| self.diagnostics.len() == before) {
            if let Err(why) = arm.joints_for(&pose, None) {
                self.diagnostics.push(
                    Diagnostic::error(
                        Code::Unreachable,
                        format!("[{:.1}, {:.1}, {:.1}] mm is unreachable with the tool pointing down: {why}", p.x, p.y, p.z),
                    )
                    .with_label(span(source), "this point")
                    .with_note("the controller holds the tool pointing down (the profile's `tool_pitch_deg`)")
                    .with_help("move the point inside the arm's workspace with the tool pointing down, or check the tool length and the URDF"),
                );
            }
        }
        let n = self.positions.len() as u32 + 1;
        let reserved = u32::from(self.start_position.is_some());
        if n == self.profile.memory.positions + 1 - reserved {
            self.diagnostics.push(
                Diagnostic::error(
                    Code::TooManyPositions,
                    format!(
                        "the program needs more than the controller's {} positions",
                        self.profile.memory.positions
                    ),
                )
                .with_label(span(source), "position 1 past the limit")
                .with_help("give paths fewer points, or split the task into several programs"),
            );
        }
        self.positions.push((n, pose));
        self.position_origins.push(origin);
        n
    }

    pub(super) fn set_speed(&mut self, speed_mm_s: Option<f64>) {
        let level = speed_mm_s.map_or(self.speed.unwrap_or(0), |v| self.profile.speed_level(v));
        if self.speed != Some(level) {
            self.cmd(Command::Speed(level));
            self.speed = Some(level);
        }
    }

    /// A straight absolute move to a world point.
    pub(super) fn move_to(&mut self, from: Option<Vector3<f64>>, p: &Vector3<f64>, origin: Origin) {
        let n = self.define(p, origin);
        // Interpolation points: one per 10 mm of a known straight segment.
        let k = from.map_or(1, |f| {
            ((p - f).norm() / 10.0).ceil().clamp(1.0, 99.0) as u32
        });
        self.cmd(Command::MoveStraight(n, k, self.hand));
    }

    /// Relative steps along `delta`, each at most `step_mm`, each followed
    /// by the tests (jumping to `exit`), written as the profile's
    /// `guarded.lowering` says; `bound` is what in the script ends them.
    pub fn steps(
        &mut self,
        delta: Vector3<f64>,
        step_mm: f64,
        tests: &[BitTest],
        exit: Label,
        bound: Origin,
    ) {
        // |delta| without overflow for components near f64::MAX.
        let scale = delta.amax();
        let length_mm = if scale > 0.0 {
            scale * (delta / scale).norm()
        } else {
            0.0
        };
        let n_f = (length_mm / step_mm - 1e-9).ceil().max(1.0);
        let per_step = (1 + tests.len()) as f64;
        let form = self.step_form(n_f, tests.len());
        let lines_f = match form {
            StepLowering::Unrolled => n_f * per_step,
            _ => {
                (n_f / f64::from(self.profile.guarded.max_repeat)).ceil()
                    * loop_lines(form, tests.len())
                    + per_step
            }
        };
        let limit = self
            .profile
            .memory
            .program_lines
            .min(self.profile.memory.max_line_number);
        if !(self.step_lines as f64 + lines_f <= UNROLL_FACTOR * f64::from(limit)) {
            self.refuse_unrolling(self.step_lines as f64 + lines_f, limit, bound);
            return;
        }
        self.step_lines += lines_f as u64;
        let plan = StepPlan::new(delta, n_f as u64, step_mm);
        match form {
            StepLowering::Unrolled => {
                for _ in 0..plan.repeats {
                    self.step(plan.step, tests, exit);
                }
            }
            _ => self.step_loop(form, &plan, tests, exit, bound),
        }
        for d in &plan.tail {
            self.step(*d, tests, exit);
        }
    }

    /// The profile's form, unless unrolling `n` steps takes fewer lines.
    fn step_form(&self, n: f64, tests: usize) -> StepLowering {
        let form = self.profile.guarded.lowering;
        if form == StepLowering::Unrolled || n * (1 + tests) as f64 <= loop_lines(form, tests) {
            StepLowering::Unrolled
        } else {
            form
        }
    }

    /// One `DW` and its tests.
    fn step(&mut self, d: Vector3<f64>, tests: &[BitTest], exit: Label) {
        self.cmd(Command::Draw([d.x, d.y, d.z]));
        for t in tests {
            self.ops.push(Op::Test {
                on: t.on,
                bit: t.bit,
                to: exit,
                from: t.from,
            });
        }
    }

    /// `plan.repeats` steps as loops of at most `max_repeat` each: `RC n`
    /// … `NX`, or counter 1 counted down (`SC` … `DC`, `CP`, `NE 0`).
    fn step_loop(
        &mut self,
        form: StepLowering,
        plan: &StepPlan,
        tests: &[BitTest],
        exit: Label,
        bound: Origin,
    ) {
        let max = u64::from(self.profile.guarded.max_repeat);
        let needs: &[&str] = match form {
            StepLowering::Counter => &["SC", "DC", "CP", "NE"],
            _ => &["RC", "NX"],
        };
        for m in needs {
            self.need(m, bound.subtask());
        }
        let mut left = plan.repeats;
        while left > 0 {
            let count = left.min(max);
            left -= count;
            if count == 1 {
                self.step(plan.step, tests, exit);
                continue;
            }
            // `count` <= max_repeat <= 32767 (validated).
            let count = count as u32;
            if form == StepLowering::Counter {
                let body = self.label();
                self.cmd(Command::SetCounter(COUNTER, count as i32));
                self.ops.push(Op::Mark(body));
                self.step(plan.step, tests, exit);
                self.cmd(Command::DecrementCounter(COUNTER));
                self.cmd(Command::CompareCounter(COUNTER));
                self.ops.push(Op::Trace(bound));
                self.ops.push(Op::JumpNotEqual { value: 0, to: body });
            } else {
                self.cmd(Command::Repeat(count));
                self.step(plan.step, tests, exit);
                self.ops.push(Op::Trace(bound));
                self.cmd(Command::Next);
            }
        }
    }

    /// One error for the first unrolling past the controller's memory.
    fn refuse_unrolling(&mut self, lines: f64, limit: u32, bound: Origin) {
        if self
            .diagnostics
            .iter()
            .any(|d| d.code == Code::TooManyLines)
        {
            return;
        }
        self.diagnostics.push(
            Diagnostic::error(
                Code::TooManyLines,
                format!("the program needs at least {lines:.3e} lines; the controller stores {limit}"),
            )
            .with_label(span(bound.subtask()), "this subtask's steps")
            .with_help("bound the move (a smaller `distance`), or lengthen `guarded.step_mm` in the profile"),
        );
    }

    pub(super) fn jump_fail(&mut self, source: Source) {
        self.need("GT", source);
        let to = self.failure_label();
        self.ops
            .push(Op::Trace(Origin::Subtask { subtask: source }));
        self.ops.push(Op::Jump(to));
    }
}

/// Lowers a plan. `arm` (the robot model with the tool) checks reach.
pub fn lower(
    plan: &Plan,
    profile: &Profile,
    arm: Option<&Arm>,
    script_name: &str,
) -> Result<Lowered, Vec<Diagnostic>> {
    let mut l = Lowering {
        profile,
        arm,
        script_name,
        ops: Vec::new(),
        positions: Vec::new(),
        position_origins: Vec::new(),
        diagnostics: Vec::new(),
        labels: 0,
        hand: Hand::Open,
        speed: None,
        fail: 0,
        fail_used: false,
        recovery: None,
        pending: Vec::new(),
        start_position: returns_to_start(plan).then_some(profile.memory.positions),
        step_lines: 0,
    };
    l.fail = l.label();
    let first = plan.steps.first().map(|s| match s {
        Step::Subtask(t) => t.source,
        Step::Grip { source, .. } => *source,
    });
    // The plan keeps no span for `robot` and `tool`: point at the first step.
    let at_first = |d: Diagnostic| match first {
        Some(s) => d.with_label(span(s), "the task starts here"),
        None => d,
    };
    if plan
        .robot
        .as_deref()
        .is_some_and(|r| !same_robot(r, &profile.robot))
    {
        l.diagnostics.push(at_first(
            Diagnostic::error(
                Code::RobotMismatch,
                format!(
                    "the script is for `{}`; profile `{}` is for robot `{}`",
                    plan.robot.as_deref().unwrap_or(""),
                    profile.name,
                    profile.robot
                ),
            )
            .with_help(format!(
                "write `robot {}` or choose another target",
                profile.robot
            )),
        ));
    }
    let t = plan.tool_offset_mm;
    let tool_length_mm = t.z.round() as i32;
    if t.x.abs() > 1e-9 || t.y.abs() > 1e-9 || (t.z - t.z.round()).abs() > 1e-9 {
        l.diagnostics.push(at_first(
            Diagnostic::error(
                Code::ToolOffset,
                format!(
                    "the tool offset [{}, {}, {}] mm is not a whole length along the tool axis",
                    t.x, t.y, t.z
                ),
            )
            .with_help("`TL` takes whole millimetres along the flange z axis: use [0, 0, L] mm"),
        ));
    } else if !TOOL_LENGTH_MM.contains(&tool_length_mm) {
        l.diagnostics.push(at_first(
            Diagnostic::error(
                Code::ToolOffset,
                format!(
                    "the tool length {tool_length_mm} mm is outside the controller's `TL` range"
                ),
            )
            .with_help(format!(
                "`TL` takes {} to {} mm along the flange z axis",
                TOOL_LENGTH_MM.start(),
                TOOL_LENGTH_MM.end()
            )),
        ));
    }
    let g = &profile.grip;
    l.cmd(Command::GripForce(
        g.start_force,
        g.retained_force,
        g.start_time,
    ));
    let mut at = None;
    for step in &plan.steps {
        match step {
            Step::Subtask(s) => {
                l.recovery = plan.recovery_for(s).cloned();
                l.subtask(s, &mut at)
            }
            Step::Grip { close, source } => {
                let what = if *close { "close" } else { "open" };
                l.ops.push(Op::Comment(format!(
                    "grip {what} ({script_name}:{})",
                    source.line
                )));
                l.hand = if *close { Hand::Closed } else { Hand::Open };
                l.cmd(if *close {
                    Command::GripClose
                } else {
                    Command::GripOpen
                });
            }
        }
    }
    let end_source = first.unwrap_or(Source {
        line: 1,
        start: 0,
        end: 0,
    });
    l.need("ED", end_source);
    l.ops
        .push(Op::Comment("end: the task ran to its end".into()));
    l.cmd(Command::End);
    if l.fail_used {
        l.ops.push(Op::Comment(
            "failure: a guarded move ran out before its event".into(),
        ));
        l.ops.push(Op::Mark(l.fail));
        l.cmd(Command::End);
    }
    l.recovery_blocks(script_name);
    if has_errors(&l.diagnostics) {
        Err(l.diagnostics)
    } else {
        Ok(Lowered {
            tool_length_mm,
            positions: l.positions,
            position_origins: l.position_origins,
            ops: l.ops,
            warnings: l.diagnostics,
        })
    }
}
