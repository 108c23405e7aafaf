//! The whole task from demonstrations (thesis ch. 2–5 together): segment
//! every demonstration at its contact-state transitions (ch. 4), analyse
//! each subtask as free motion (ch. 2) or contact (ch. 3), learn how it
//! ends (ch. 5), and build the task AST: `supervise` from the demonstrated
//! maxima, then one `guarded` subtask per contact state, with `grip`
//! statements where the demonstrator opened or closed the gripper.
//!
//! Analysis does no IO: the caller reads the demonstrations, hands a
//! progress callback, and prints the returned tree.

mod ending;
mod envelope;
mod error;
mod motion;
mod recovery;
mod subtask;

pub use envelope::{envelope, windowed_speeds, Envelope};
pub use error::{SubtaskError, TaskError};
pub use phd_demo::Placement;
pub use subtask::{SubtaskKind, SubtaskSummary};

use phd_compiler::syntax::ast::Grip;
use phd_compiler::syntax::ast::{File, GripAction, Task, TaskItem, Tool};
use phd_compiler::syntax::build::{block, comment_lines, ident, item, vector_quantity, Measure};
use phd_compiler::Span;
use phd_demo::Demonstration;

use crate::contact::{ContactOptions, GravityLoad};
use crate::free_space::FreeMotionConfig;
use crate::segmentation::{segment, Segmentation, SegmentationError, SegmentationOptions};
use crate::termination::TerminationOptions;

/// Everything the task analysis can be told.
#[derive(Debug, Clone)]
pub struct TaskOptions {
    /// The task's name in the script.
    pub name: String,
    /// `robot NAME`, when the script is for one.
    pub robot: Option<String>,
    /// `tool NAME at [x, y, z] mm`: the tool point in the flange frame.
    pub tool: Option<(String, [f64; 3])>,
    /// The tool's weight on the force sensor (from the demonstrations).
    pub gravity: GravityLoad,
    pub free_motion: FreeMotionConfig,
    pub contact: ContactOptions,
    pub segmentation: SegmentationOptions,
    pub termination: TerminationOptions,
    /// A sentence or two for the script's opening comment.
    pub provenance: String,
    /// Demonstrations that follow another sequence of contact states
    /// (assumption 6) are left out while at least this many agree.
    pub min_demos: usize,
}

/// A demonstration left out because its contact states part from the
/// others' (assumption 6).
#[derive(Debug, Clone, PartialEq)]
pub struct LeftOut {
    pub demo: String,
    /// Subtask (from 0) where it parts, and the states there: the others',
    /// its own.
    pub index: usize,
    pub expected: String,
    pub found: String,
}

impl std::fmt::Display for LeftOut {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "{} parts from the others at subtask {} ({} where they have {})",
            self.demo,
            self.index + 1,
            self.found,
            self.expected
        )
    }
}

/// Where the analysis is, for a progress bar.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Stage {
    /// Segmentation done: this many subtasks.
    Segmented { subtasks: usize },
    /// Subtask `index` (from 0) analysed.
    Subtask { index: usize },
}

/// The task script and what it was built from.
#[derive(Debug, Clone)]
pub struct TaskAnalysis {
    pub file: File,
    /// The demonstrations the script was made from, in order.
    pub used: Vec<String>,
    /// Those left out (assumption 6).
    pub left_out: Vec<LeftOut>,
    pub envelope: Envelope,
    pub subtasks: Vec<SubtaskSummary>,
}

/// Analyses the demonstrations of one task into a script.
pub fn analyze_task(
    demos: &[Demonstration],
    opts: &TaskOptions,
    progress: &mut dyn FnMut(Stage),
) -> Result<TaskAnalysis, TaskError> {
    if demos.is_empty() {
        return Err(TaskError::NoDemonstrations);
    }
    let mut seg_opts = opts.segmentation;
    seg_opts.gravity = opts.gravity;
    let (kept, segmentation, left_out) = agreeing(demos, &seg_opts, opts.min_demos)?;
    let demos = kept.as_slice();
    let count = segmentation.segments.first().map_or(0, Vec::len);
    progress(Stage::Segmented { subtasks: count });
    let mut items = Vec::new();
    if let Some(robot) = &opts.robot {
        items.push(item(TaskItem::Robot(ident(robot))));
    }
    if let Some((name, offset)) = &opts.tool {
        items.push(item(TaskItem::Tool(Tool {
            name: ident(name),
            offset: vector_quantity(offset, Measure::Length)?,
        })));
    }
    let envelope = envelope::envelope(demos, &opts.gravity);
    let mut guarded = Vec::new();
    let mut summaries = Vec::new();
    // The robot is not assumed to hold anything at the start.
    let mut gripping = false;
    // Where the robot would have ended the subtask before, per demonstration.
    let mut starts: Option<Vec<usize>> = None;
    for index in 0..count {
        let closed = grip_state_at(demos, &segmentation, index, true);
        if closed != gripping {
            guarded.push(item(TaskItem::Grip(grip(closed))));
            gripping = closed;
        }
        let built = subtask::build(demos, &segmentation, index, count, starts.as_deref(), opts)
            .map_err(|reason| TaskError::Subtask {
                index,
                name: subtask::name_of(&segmentation, index, count),
                reason,
            })?;
        // A segment without motion (the gripper closing at the start) is
        // only its grip statement.
        starts = built.as_ref().map(|b| b.crossings.clone());
        if let Some(built) = built {
            guarded.push(built.item);
            summaries.push(built.summary);
        }
        progress(Stage::Subtask { index });
    }
    // The gripper as it was when the demonstrations ended.
    let closed = grip_state_at(demos, &segmentation, count.saturating_sub(1), false);
    if count > 0 && closed != gripping {
        guarded.push(item(TaskItem::Grip(grip(closed))));
    }
    let floor_force = summaries
        .iter()
        .map(|s| s.force_floor_n)
        .fold(0.0, f64::max);
    let floor_speed = summaries.iter().map(|s| s.speed_mm_s).fold(0.0, f64::max);
    let mut supervise = envelope::supervise_block(&envelope, floor_force, floor_speed)?;
    let retract_mm = summaries.iter().map(|s| s.retract_mm).fold(0.0, f64::max);
    supervise
        .items
        .extend(envelope::workspace_limit(demos, retract_mm)?);
    items.push(item(TaskItem::Supervise(supervise)));
    items.extend(guarded);
    let file = File {
        leading: comment_lines(&header(opts, demos, &left_out)),
        task: Some(Task {
            name: ident(&opts.name),
            body: block(items),
            span: Span::DETACHED,
        }),
        trailing: Vec::new(),
        span: Span::DETACHED,
    };
    Ok(TaskAnalysis {
        file,
        used: demos.iter().map(|d| d.name.clone()).collect(),
        left_out,
        envelope,
        subtasks: summaries,
    })
}

/// The demonstrations that agree on one sequence of contact states and
/// their segmentation: one that parts from the majority is left out
/// (assumption 6) while at least `min_demos` remain and they outnumber
/// those left out; otherwise the disagreement is the error.
fn agreeing(
    demos: &[Demonstration],
    seg_opts: &SegmentationOptions,
    min_demos: usize,
) -> Result<(Vec<Demonstration>, Segmentation, Vec<LeftOut>), TaskError> {
    let mut kept = demos.to_vec();
    let mut left_out = Vec::new();
    loop {
        match segment(&kept, seg_opts) {
            Ok(s) => return Ok((kept, s, left_out)),
            Err(SegmentationError::Disagree {
                demo,
                index,
                reference_state,
                demo_state,
                ..
            }) if kept.len() > min_demos.max(1) && kept.len() - 1 > left_out.len() + 1 => {
                kept.retain(|d| d.name != demo);
                left_out.push(LeftOut {
                    demo,
                    index,
                    expected: reference_state,
                    found: demo_state,
                });
            }
            Err(e) => return Err(TaskError::Segmentation(e)),
        }
    }
}

/// The script's opening comment: the caller's provenance, then the
/// demonstrations used and any left out.
fn header(opts: &TaskOptions, used: &[Demonstration], left_out: &[LeftOut]) -> String {
    let names: Vec<&str> = used.iter().map(|d| d.name.as_str()).collect();
    let mut text = format!(
        "{}\nDemonstrations used: {}.",
        opts.provenance,
        names.join(", ")
    );
    for l in left_out {
        text.push_str(&format!(
            "\nLeft out (another sequence of contact states, assumption 6): {l}."
        ));
    }
    text
}

fn grip(closed: bool) -> Grip {
    Grip {
        action: if closed {
            GripAction::Close
        } else {
            GripAction::Open
        },
        span: Span::DETACHED,
    }
}

/// Whether most demonstrations hold the gripper closed at the start (or end)
/// of subtask `index`.
fn grip_state_at(
    demos: &[Demonstration],
    segmentation: &Segmentation,
    index: usize,
    at_start: bool,
) -> bool {
    let closed = demos
        .iter()
        .zip(&segmentation.segments)
        .filter(|(d, segs)| {
            segs.get(index).is_some_and(|s| {
                let i = if at_start {
                    s.start
                } else {
                    s.end.saturating_sub(1)
                };
                d.samples.get(i).is_some_and(|x| x.grip_closed)
            })
        })
        .count();
    2 * closed > demos.len()
}
