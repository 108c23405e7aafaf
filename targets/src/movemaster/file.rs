//! The command file: a header comment naming the source script and its
//! hash, the immediate set-up (`NW`, `TL`, one `PD` per position), then the
//! line-numbered program with one comment line per subtask. Lines starting
//! with `;` are comments: the uploader never sends them. The same plan,
//! script and profile always give the same bytes (no time, no paths, no
//! hash-map order).

use super::command::Command;
use super::fnv::fnv1a_64;
use super::lower::{lower, span, Lowered, Op, Origin};
use super::reach::Arm;
use super::trace::Resolver;
use crate::profile::{Profile, StepLowering};
use phd_compiler::plan::Plan;
use phd_compiler::{Code, Diagnostic};
use std::collections::BTreeMap;
use std::fmt::Write;

/// Comment lines start with this.
pub const COMMENT: char = ';';

/// Comment lines to print before a program line, by line number.
type Comments = BTreeMap<u32, Vec<String>>;

/// Where program lines come from in the script, by line number.
type Traces = BTreeMap<u32, Origin>;

/// Assigns line numbers and resolves jumps: (line, command), and comments.
fn number(lowered: &Lowered) -> (Vec<(u32, Command)>, Comments, Traces) {
    let mut marks = BTreeMap::new();
    let mut n = 0u32;
    for op in &lowered.ops {
        match op {
            Op::Mark(label) => {
                marks.insert(*label, n + 1);
            }
            Op::Comment(_) | Op::Trace(_) => {}
            _ => n += 1,
        }
    }
    let mut lines = Vec::new();
    let mut comments = Comments::new();
    let mut traces = Traces::new();
    let mut n = 0u32;
    for op in &lowered.ops {
        let cmd = match op {
            Op::Mark(_) => continue,
            Op::Comment(c) => {
                comments.entry(n + 1).or_default().push(c.clone());
                continue;
            }
            Op::Trace(o) => {
                traces.insert(n + 1, *o);
                continue;
            }
            Op::Cmd(c) => c.clone(),
            Op::Test { on, bit, to, from } => {
                traces.insert(n + 1, *from);
                Command::TestBit {
                    on: *on,
                    bit: *bit,
                    line: marks.get(to).copied().unwrap_or(0),
                }
            }
            Op::Jump(to) => Command::Goto(marks.get(to).copied().unwrap_or(0)),
            Op::JumpNotEqual { value, to } => {
                Command::JumpNotEqual(*value, marks.get(to).copied().unwrap_or(0))
            }
        };
        n += 1;
        lines.push((n, cmd));
    }
    (lines, comments, traces)
}

/// A plan lowered and numbered: what the controller would store.
#[derive(Debug, Clone, PartialEq)]
pub struct Program {
    lowered: Lowered,
    lines: Vec<(u32, Command)>,
    comments: Comments,
    traces: Traces,
}

impl Program {
    /// What the backend warns of in a program it could build.
    pub fn warnings(&self) -> &[Diagnostic] {
        &self.lowered.warnings
    }
}

/// Lowers and numbers a plan, or says what the robot cannot do: every
/// check of the backend, short of writing the file. `script_name` names
/// the script in the subtask comments.
pub fn program(
    plan: &Plan,
    profile: &Profile,
    arm: Option<&Arm>,
    script_name: &str,
) -> Result<Program, Vec<Diagnostic>> {
    let lowered = lower(plan, profile, arm, script_name)?;
    let (lines, comments, traces) = number(&lowered);
    let limit = profile
        .memory
        .program_lines
        .min(profile.memory.max_line_number);
    if lines.len() as u32 > limit {
        // The subtask of the first line past the limit (or the last one).
        let past = traces
            .range(limit + 1..)
            .next()
            .or_else(|| traces.iter().next_back())
            .map(|(_, o)| o.subtask());
        let d = Diagnostic::error(
            Code::TooManyLines,
            format!(
                "the program needs {} lines; the controller stores {limit}",
                lines.len()
            ),
        )
        .with_help(if profile.guarded.lowering == StepLowering::Unrolled {
            "write guarded moves as loops (`guarded.lowering = \"repeat\"`), lengthen `guarded.step_mm` or shorten `guarded.max_travel_mm` in the profile, or split the task"
        } else {
            "split the task into programs the controller can hold, or give paths fewer points"
        });
        return Err(vec![match past {
            Some(s) => d.with_label(
                span(s),
                "the program runs past the controller's memory here",
            ),
            None => d,
        }]);
    }
    Ok(Program {
        lowered,
        lines,
        comments,
        traces,
    })
}

/// Builds the command file for a plan, or says what the robot cannot do.
/// `script_name` is how the header names the script (a file name, not a
/// path, so the bytes do not depend on where it was built).
pub fn command_file(
    plan: &Plan,
    script_name: &str,
    script_text: &str,
    profile: &Profile,
    arm: Option<&Arm>,
) -> Result<String, Vec<Diagnostic>> {
    let program = program(plan, profile, arm, script_name)?;
    Ok(write(&program, plan, script_name, script_text, profile))
}

/// The file's text for a program.
pub(crate) fn write(
    program: &Program,
    plan: &Plan,
    script_name: &str,
    script_text: &str,
    profile: &Profile,
) -> String {
    let Program {
        lowered,
        lines,
        comments,
        ..
    } = program;
    let mut out = String::new();
    let _ = writeln!(
        out,
        "{COMMENT} phd Movemaster command file; regenerate with `phd build`, do not edit"
    );
    let _ = writeln!(
        out,
        "{COMMENT} source: {script_name} (fnv1a-64 {:016x})",
        fnv1a_64(script_text.as_bytes())
    );
    let _ = writeln!(
        out,
        "{COMMENT} task: {}; profile: {}; {} positions; {} program lines; run with `RN 1`",
        plan.task,
        profile.name,
        lowered.positions.len(),
        lines.len()
    );
    let _ = writeln!(out, "{}", Command::New);
    let _ = writeln!(out, "{}", Command::ToolLength(lowered.tool_length_mm));
    for (n, pose) in &lowered.positions {
        let _ = writeln!(out, "{}", Command::PositionDefine(*n, *pose));
    }
    let _ = writeln!(out, "{COMMENT} program");
    for (n, cmd) in lines {
        for c in comments.get(n).into_iter().flatten() {
            let _ = writeln!(out, "{COMMENT} {c}");
        }
        let _ = writeln!(out, "{n} {cmd}");
    }
    out
}

/// The sidecar source map of a program (`trace.rs`): one line per `PD`
/// and per line that tests for a subtask's end, tab-separated: the
/// command as the file has it, `SCRIPT:LINE`, that line's statement.
pub(crate) fn source_map(program: &Program, script_name: &str, script_text: &str) -> String {
    let resolver = Resolver::new(script_text);
    let mut out = String::new();
    let _ = writeln!(
        out,
        "{COMMENT} phd source map: each `PD` and each test for a subtask's end, and the script line it comes from"
    );
    let _ = writeln!(
        out,
        "{COMMENT} source: {script_name} (fnv1a-64 {:016x})",
        fnv1a_64(script_text.as_bytes())
    );
    let positions = program.lowered.positions.iter();
    let links = positions
        .zip(&program.lowered.position_origins)
        .map(|((n, _), o)| resolver.link(format!("PD {n}"), *o));
    let tested = program.lines.iter().filter_map(|(n, cmd)| {
        let o = program.traces.get(n)?;
        Some(resolver.link(format!("{n} {cmd}"), *o))
    });
    for l in links.chain(tested) {
        let _ = writeln!(
            out,
            "{}\t{script_name}:{}\t{}",
            l.command, l.script_line, l.statement
        );
    }
    out
}
