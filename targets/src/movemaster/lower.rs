//! Lowering a checked plan to Movemaster operations (the per-subtask
//! motion is in `motion.rs`, the tests and compliance in `termination.rs`): absolute moves through
//! defined positions (`PD` + `MS`), guarded moves as steps (`DW`) each
//! followed by a test of a contact input bit (`TB`), compliance as the
//! passive wrist pressed to its nominal force. What the robot cannot do is
//! a diagnostic, never dropped.

use super::command::{Command, Hand, Pose};
use super::reach::Arm;
use crate::profile::Profile;
use nalgebra::Vector3;
use phd_compiler::check::robot::same_robot;
use phd_compiler::plan::{Plan, Source, Step};
use phd_compiler::{Code, Diagnostic, Span};

/// The script span of a plan element, for a diagnostic's label.
pub(super) fn span(source: Source) -> Span {
    Span::new(source.start as usize..source.end as usize)
}

/// A jump target before line numbers are assigned.
pub type Label = usize;

/// One operation of the program being built.
#[derive(Debug, Clone, PartialEq)]
pub enum Op {
    Cmd(Command),
    /// `TB ±bit, label`.
    Test {
        on: bool,
        bit: u8,
        to: Label,
    },
    /// `GT label`.
    Jump(Label),
    /// The next command's line.
    Mark(Label),
    Comment(String),
}

/// The lowered program: positions (immediate `PD`s) and operations.
#[derive(Debug, Clone, PartialEq)]
pub struct Lowered {
    pub tool_length_mm: i32,
    pub positions: Vec<(u32, Pose)>,
    pub ops: Vec<Op>,
}

/// Unrolled steps may run this far past the controller's memory before
/// lowering stops generating them (memory stays bounded by it).
const UNROLL_FACTOR: f64 = 16.0;

pub(super) struct Lowering<'a> {
    pub profile: &'a Profile,
    pub arm: Option<&'a Arm>,
    /// The script's file name, for the comment lines.
    pub script_name: &'a str,
    pub ops: Vec<Op>,
    pub positions: Vec<(u32, Pose)>,
    pub diagnostics: Vec<Diagnostic>,
    pub(super) labels: usize,
    pub(super) hand: Hand,
    pub(super) speed: Option<u8>,
    pub fail: Label,
    pub(super) fail_used: bool,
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
                    _ => "this subtask",
                })
                .with_note("no real client was seen to send it (MOVEMASTER.md §2)")
                .with_help(format!(
                    "after checking it against the manual, add \"{mnemonic}\" to `commands.unverified` in the profile"
                )),
            );
        }
    }

    pub(super) fn pose(&self, p: &Vector3<f64>) -> Pose {
        let c = &self.profile.coordinates;
        [p.x, p.y, p.z, c.tool_pitch_deg, c.tool_roll_deg]
    }

    /// Defines a position for a world point (range- and reach-checked).
    pub(super) fn define(&mut self, p: &Vector3<f64>, source: Source) -> u32 {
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
        if n == self.profile.memory.positions + 1 {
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
    pub(super) fn move_to(&mut self, from: Option<Vector3<f64>>, p: &Vector3<f64>, source: Source) {
        let n = self.define(p, source);
        // Interpolation points: one per 10 mm of a known straight segment.
        let k = from.map_or(1, |f| {
            ((p - f).norm() / 10.0).ceil().clamp(1.0, 99.0) as u32
        });
        self.cmd(Command::MoveStraight(n, k, self.hand));
    }

    /// Relative steps along `delta`, each at most `step_mm`, each followed
    /// by the tests (jumping to `exit`).
    pub fn steps(&mut self, delta: Vector3<f64>, step_mm: f64, tests: &[(bool, u8)], exit: Label) {
        // |delta| without overflow for components near f64::MAX.
        let scale = delta.amax();
        let length_mm = if scale > 0.0 {
            scale * (delta / scale).norm()
        } else {
            0.0
        };
        let n_f = (length_mm / step_mm - 1e-9).ceil().max(1.0);
        let lines_f = n_f * (1 + tests.len()) as f64;
        let limit = self
            .profile
            .memory
            .program_lines
            .min(self.profile.memory.max_line_number);
        if !(self.step_lines as f64 + lines_f <= UNROLL_FACTOR * f64::from(limit)) {
            self.refuse_unrolling(self.step_lines as f64 + lines_f, limit);
            return;
        }
        self.step_lines += lines_f as u64;
        let n = n_f as usize;
        let step = delta / n as f64;
        // Rounding to the controller's 0.1 mm: carry the remainder.
        let mut done = Vector3::zeros();
        for i in 1..=n {
            let target = step * i as f64;
            let d = (target - done).map(|v| (v * 10.0).round() / 10.0);
            done += d;
            self.cmd(Command::Draw([d.x, d.y, d.z]));
            for (on, bit) in tests {
                self.ops.push(Op::Test {
                    on: *on,
                    bit: *bit,
                    to: exit,
                });
            }
        }
    }

    /// One error for the first unrolling past the controller's memory.
    fn refuse_unrolling(&mut self, lines: f64, limit: u32) {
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
            .with_help("bound the move (a smaller `distance`), or lengthen `guarded.step_mm` in the profile"),
        );
    }

    pub(super) fn jump_fail(&mut self, source: Source) {
        self.need("GT", source);
        self.fail_used = true;
        self.ops.push(Op::Jump(self.fail));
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
        diagnostics: Vec::new(),
        labels: 0,
        hand: Hand::Open,
        speed: None,
        fail: 0,
        fail_used: false,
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
            Step::Subtask(s) => l.subtask(s, &mut at),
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
    if l.diagnostics.is_empty() {
        Ok(Lowered {
            tool_length_mm,
            positions: l.positions,
            ops: l.ops,
        })
    } else {
        Err(l.diagnostics)
    }
}
