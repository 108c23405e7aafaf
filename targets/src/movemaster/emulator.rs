//! The controller emulator's loader: reads a command file as the
//! controller would receive it and rejects, with the file's line number,
//! every line the controller would answer with an error (unknown command,
//! malformed or out-of-range arguments, too many positions or lines, a
//! jump or move to something undefined, an unreachable position).
//! [`super::execute`] runs what it accepts.

use super::command::{parse_command, Command, SyntaxError, MNEMONICS, TOOL_LENGTH_MM};
use super::file::COMMENT;
use super::reach::Arm;
use crate::profile::Profile;
use std::collections::{BTreeMap, BTreeSet};

/// Which rule a line breaks.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Rule {
    UnknownCommand,
    BadArguments,
    OutOfRange,
    LineNumber,
    TooManyLines,
    TooManyPositions,
    ImmediateOnly,
    UndefinedPosition,
    UndefinedLine,
    Unreachable,
    /// An `NX` without its `RC`, or an `RC` never closed.
    UnmatchedLoop,
}

/// A line the controller would reject.
#[derive(Debug, Clone, PartialEq)]
pub struct Rejection {
    /// 1-based line of the command file.
    pub line: usize,
    pub rule: Rule,
    pub message: String,
}

impl std::fmt::Display for Rejection {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "line {}: {:?}: {}", self.line, self.rule, self.message)
    }
}

/// An accepted command file: immediate commands in order, and the stored
/// program by line number, each with its file line.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Loaded {
    pub immediate: Vec<(usize, Command)>,
    pub program: BTreeMap<u32, (usize, Command)>,
}

/// Splits `"12 MS 1, 3, O"` into its line number and command text.
pub fn split_number(text: &str) -> (Option<&str>, &str) {
    let t = text.trim();
    match t.split_once(' ') {
        Some((n, rest)) if n.chars().all(|c| c.is_ascii_digit()) => (Some(n), rest),
        _ if t.chars().all(|c| c.is_ascii_digit()) && !t.is_empty() => (Some(t), ""),
        _ => (None, t),
    }
}

struct Checker<'a> {
    profile: &'a Profile,
    rejections: Vec<Rejection>,
    line: usize,
}

impl Checker<'_> {
    fn reject(&mut self, rule: Rule, message: String) {
        self.rejections.push(Rejection {
            line: self.line,
            rule,
            message,
        });
    }

    fn range<T: PartialOrd + std::fmt::Display + Copy>(&mut self, what: &str, v: T, lo: T, hi: T) {
        if v < lo || v > hi {
            self.reject(
                Rule::OutOfRange,
                format!("{what} {v} is outside {lo}..{hi}"),
            );
        }
    }

    fn position(&mut self, n: u32) {
        let max = self.profile.memory.positions;
        if n == 0 || n > max {
            self.reject(
                Rule::TooManyPositions,
                format!("position {n} is beyond the controller's 1..{max}"),
            );
        }
    }

    fn pose(&mut self, pose: &[f64; 5]) {
        let k = &self.profile.coordinates;
        let axes = [
            ("x (mm)", k.x_mm),
            ("y (mm)", k.y_mm),
            ("z (mm)", k.z_mm),
            ("pitch (deg)", k.pitch_deg),
            ("roll (deg)", k.roll_deg),
        ];
        for (v, (name, r)) in pose.iter().zip(axes) {
            self.range(name, *v, r[0], r[1]);
        }
    }

    /// Ranges the controller checks on one command.
    fn ranges(&mut self, c: &Command) {
        let p = self.profile;
        let max_line = p.memory.max_line_number;
        match c {
            Command::Speed(n) => self.range("speed level", *n, 0, 9),
            Command::ToolLength(mm) => {
                let (lo, hi) = TOOL_LENGTH_MM.into_inner();
                self.range("tool length (mm)", *mm, lo, hi)
            }
            Command::GripForce(s, r, t) => {
                self.range("grip start force", *s, 0, 15);
                self.range("grip retained force", *r, 0, 15);
                self.range("grip start time", *t, 0, 99);
            }
            Command::PositionDefine(n, pose) => {
                self.position(*n);
                self.pose(pose);
            }
            Command::MovePose(pose) => self.pose(pose),
            Command::PositionClear(n) | Command::Move(n, _) | Command::Here(n) => self.position(*n),
            Command::MoveStraight(n, k, _) => {
                self.position(*n);
                self.range("interpolation points", *k, 1, 99);
            }
            Command::Draw(d) => {
                let m = p.coordinates.max_step_mm;
                for v in d {
                    self.range("relative move (mm)", *v, -m, m);
                }
            }
            Command::TestBit { bit, line, .. } => {
                self.range("input bit", *bit, 1, 16);
                self.range("jump line", *line, 1, max_line);
            }
            Command::Goto(line) | Command::Run(line) => self.range("line", *line, 1, max_line),
            Command::Timer(n) => self.range("timer (0.1 s)", *n, 0, 32767),
            // U: counts, counters 1..99 and values as recalled.
            Command::Repeat(n) => self.range("repeat count", *n, 1, 32767),
            Command::SetCounter(c, v) => {
                self.range("counter", *c, 1, 99);
                self.range("counter value", *v, -32767, 32767);
            }
            Command::DecrementCounter(c) | Command::CompareCounter(c) => {
                self.range("counter", *c, 1, 99)
            }
            Command::JumpNotEqual(v, line) => {
                self.range("compared value", *v, -32767, 32767);
                self.range("jump line", *line, 1, max_line);
            }
            _ => {}
        }
    }
}

/// Loads a command file (comment lines start with `;`). `arm` checks that
/// every defined position is reachable.
pub fn load(text: &str, profile: &Profile, arm: Option<&Arm>) -> Result<Loaded, Vec<Rejection>> {
    let mut ck = Checker {
        profile,
        rejections: Vec::new(),
        line: 0,
    };
    let mut loaded = Loaded::default();
    let mut defined = BTreeSet::new();
    let mut used = Vec::new();
    for (i, raw) in text.lines().enumerate() {
        ck.line = i + 1;
        let raw = raw.trim();
        if raw.is_empty() || raw.starts_with(COMMENT) {
            continue;
        }
        let (number, body) = split_number(raw);
        let command = match parse_command(body) {
            Ok(c) => c,
            Err(SyntaxError::UnknownCommand(m)) => {
                ck.reject(Rule::UnknownCommand, format!("unknown command `{m}`"));
                continue;
            }
            Err(SyntaxError::BadArguments(m)) => {
                ck.reject(Rule::BadArguments, m);
                continue;
            }
        };
        ck.ranges(&command);
        if let Command::PositionDefine(n, pose) = &command {
            defined.insert(*n);
            if let Some(arm) = arm {
                if let Err(why) = arm.joints_for(pose, None) {
                    ck.reject(
                        Rule::Unreachable,
                        format!("position {n} is unreachable: {why}"),
                    );
                }
            }
        }
        if let Command::Here(n) = &command {
            defined.insert(*n);
        }
        if let Command::Move(n, _) | Command::MoveStraight(n, ..) = &command {
            used.push((ck.line, *n));
        }
        match number {
            None => loaded.immediate.push((ck.line, command)),
            Some(n) => {
                let immediate_only = MNEMONICS
                    .iter()
                    .any(|(m, _, imm)| *imm && *m == command.mnemonic());
                let max = profile.memory.max_line_number;
                match n.parse::<u32>() {
                    _ if immediate_only => ck.reject(
                        Rule::ImmediateOnly,
                        format!(
                            "`{}` runs only immediately, never as a program line",
                            command.mnemonic()
                        ),
                    ),
                    Ok(n) if (1..=max).contains(&n) => {
                        loaded.program.insert(n, (ck.line, command));
                    }
                    _ => ck.reject(
                        Rule::LineNumber,
                        format!("line number {n} is outside 1..{max}"),
                    ),
                }
            }
        }
    }
    if loaded.program.len() as u32 > profile.memory.program_lines {
        // The first line that does not fit.
        ck.line = loaded
            .program
            .values()
            .nth(profile.memory.program_lines as usize)
            .map_or(0, |(line, _)| *line);
        ck.reject(
            Rule::TooManyLines,
            format!(
                "more than the controller's {} program lines",
                profile.memory.program_lines
            ),
        );
    }
    for (line, n) in used {
        if !defined.contains(&n) {
            ck.line = line;
            ck.reject(
                Rule::UndefinedPosition,
                format!("position {n} is never defined"),
            );
        }
    }
    unmatched_loops(&loaded, &mut ck);
    for (n, (line, c)) in &loaded.program {
        if let Some(to) = c.jump_target() {
            if !loaded.program.contains_key(&to) {
                ck.line = *line;
                ck.reject(
                    Rule::UndefinedLine,
                    format!("line {n} jumps to line {to}, which the program does not have"),
                );
            }
        }
    }
    if ck.rejections.is_empty() {
        Ok(loaded)
    } else {
        ck.rejections.sort_by_key(|r| r.line);
        Err(ck.rejections)
    }
}

/// Every `RC` closed by a later `NX` and every `NX` closing one, in line
/// order (loops may nest).
fn unmatched_loops(loaded: &Loaded, ck: &mut Checker<'_>) {
    let mut open = Vec::new();
    for (n, (line, c)) in &loaded.program {
        match c {
            Command::Repeat(_) => open.push((*n, *line)),
            Command::Next if open.pop().is_none() => {
                ck.line = *line;
                ck.reject(
                    Rule::UnmatchedLoop,
                    format!("line {n}: `NX` without an `RC`"),
                );
            }
            _ => {}
        }
    }
    for (n, line) in open {
        ck.line = line;
        ck.reject(
            Rule::UnmatchedLoop,
            format!("line {n}: `RC` without an `NX`"),
        );
    }
}
