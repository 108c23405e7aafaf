//! One `guarded` subtask from corresponding segments of every
//! demonstration: free motion (ch. 2: a path with a buffer) or a contact
//! state (ch. 3: a `comply` block and a motion), ended by the termination
//! condition of ch. 5, with the evidence the checker re-derives from.

use nalgebra::{Matrix3, Vector3};
use phd_compiler::syntax::ast::Evidence;
use phd_compiler::syntax::ast::{
    Direction, EvidenceEntry, Guarded, Item, Move, MoveTarget, SubtaskItem, TaskItem,
};
use phd_compiler::syntax::build::{
    block, commented, evidence_entry, ident, item, quantity, to_step, vector,
};
use phd_compiler::Span;
use phd_demo::Demonstration;

use super::ending::{ending, Ending};
use super::envelope::windowed_speeds;
use super::motion::{plan_with_buffer, surface_path};
use super::TaskOptions;
use crate::contact::{analyze_contact_state, Configuration, StateSamples};
use crate::free_space::guarded_subtask;
use crate::segmentation::Segmentation;
use crate::termination::SubtaskSamples;

/// Less travel than this (in every demonstration) is no motion: a pause,
/// or the gripper closing.
const STILL_MM: f64 = 3.0;

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SubtaskKind {
    Free,
    Contact(Configuration),
}

/// What `phd analyze` reports about a subtask.
#[derive(Debug, Clone)]
pub struct SubtaskSummary {
    pub name: String,
    pub kind: SubtaskKind,
    /// The `until` clause as it reads in the script's terms.
    pub termination: String,
    /// Commanded speed, mm/s.
    pub speed_mm_s: f64,
    /// Largest force the subtask commands or waits for, N.
    pub force_floor_n: f64,
    /// Sample ranges per demonstration.
    pub ranges: Vec<std::ops::Range<usize>>,
}

pub(super) struct Built {
    pub item: Item<TaskItem>,
    pub summary: SubtaskSummary,
}

fn is_contact(segmentation: &Segmentation, index: usize) -> bool {
    let n = segmentation.segments.len();
    let contact = segmentation
        .segments
        .iter()
        .filter(|s| s.get(index).is_some_and(|g| g.contact))
        .count();
    2 * contact > n
}

/// A name people can read in the script: the state's kind and number.
pub(super) fn name_of(segmentation: &Segmentation, index: usize, count: usize) -> String {
    if is_contact(segmentation, index) {
        format!("contact_{}", index + 1)
    } else if index == 0 && count == 1 {
        "free_motion".into()
    } else if index == 0 {
        "approach".into()
    } else if index + 1 == count {
        "depart".into()
    } else {
        format!("free_{}", index + 1)
    }
}

fn contact_name(configuration: Configuration, index: usize) -> String {
    let kind = match configuration {
        Configuration::Free => "free",
        Configuration::OneSurface => "on_surface",
        Configuration::TwoSurfaces => "along_edge",
        Configuration::Ambiguous => "on_surface_or_edge",
    };
    format!("{kind}_{}", index + 1)
}

/// How far the part got from where the segment started, mm.
fn travel_mm(samples: &[phd_demo::Sample]) -> f64 {
    let Some(first) = samples.first() else {
        return 0.0;
    };
    let start = Vector3::from(first.position_mm);
    samples
        .iter()
        .map(|s| (Vector3::from(s.position_mm) - start).norm())
        .fold(0.0, f64::max)
}

fn median(mut v: Vec<f64>) -> f64 {
    v.retain(|x| x.is_finite());
    if v.is_empty() {
        return 0.0;
    }
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

/// The demonstrated speed: median over demonstrations of each one's median.
fn speed_of(parts: &[Demonstration]) -> f64 {
    let per_demo: Vec<f64> = parts
        .iter()
        .map(|d| median(windowed_speeds(d, 0.25)))
        .collect();
    to_step(median(per_demo), 5.0).max(5.0)
}

pub(super) fn build(
    demos: &[Demonstration],
    segmentation: &Segmentation,
    index: usize,
    count: usize,
    opts: &TaskOptions,
) -> Result<Option<Built>, String> {
    let ranges: Vec<std::ops::Range<usize>> = segmentation
        .segments
        .iter()
        .map(|s| s[index].start..s[index].end)
        .collect();
    let parts: Vec<Demonstration> = demos
        .iter()
        .zip(&ranges)
        .map(|(d, r)| Demonstration {
            name: d.name.clone(),
            samples: d.samples[r.clone()].to_vec(),
        })
        .collect();
    if parts.iter().all(|p| travel_mm(&p.samples) < STILL_MM) {
        return Ok(None);
    }
    let last = index + 1 == count;
    let speed_mm_s = speed_of(&parts);
    let mut body: Vec<Item<SubtaskItem>> = Vec::new();
    let mut notes: Vec<String> = Vec::new();
    let mut evidence: Vec<EvidenceEntry> = vec![evidence_entry("demos", demos.len() as f64, "")];
    let (name, kind, frame) = if is_contact(segmentation, index) {
        let states: Vec<StateSamples<'_>> = parts
            .iter()
            .map(|p| StateSamples {
                demo: &p.name,
                samples: &p.samples,
            })
            .collect();
        let mut contact_opts = opts.contact;
        contact_opts.gravity = opts.gravity;
        let mut analysis =
            analyze_contact_state(&states, &contact_opts).map_err(|e| e.to_string())?;
        let configuration = analysis.configuration;
        let frame = analysis
            .compliance
            .as_ref()
            .map(|c| Matrix3::from_columns(&[c.frame.x, c.frame.y, c.frame.z]))
            .unwrap_or_else(Matrix3::identity);
        let motion = match crate::contact::motion(&analysis) {
            Some(m) => SubtaskItem::Move(m),
            // One surface: the shortest path in X_A with the buffer b, or
            // the widest of b/2, b/4, b/8 that fits (§3.5.2.1), the
            // compliance re-derived for that b (eq. 3.26 depends on it).
            None => match surface_path(&analysis, opts) {
                Ok((path, buffer_mm)) => {
                    if buffer_mm < contact_opts.buffer_mm {
                        notes.push(format!(
                            "X_A is too narrow for a {} mm buffer: lowered to {buffer_mm} mm (§3.5.2.1), the stiffness bounds with it.",
                            contact_opts.buffer_mm
                        ));
                        contact_opts.buffer_mm = buffer_mm;
                        analysis = analyze_contact_state(&states, &contact_opts)
                            .map_err(|e| e.to_string())?;
                    }
                    SubtaskItem::Path(path)
                }
                // Why is in the planner's error; the script says what the
                // robot does instead.
                Err(e) => {
                    notes.push(format!("No path in X_A: {e}; along the mean direction."));
                    SubtaskItem::Move(Move {
                        target: MoveTarget::Along(Direction::Vector(vector(&rounded_direction(
                            &mean_motion(&parts),
                        )))),
                        span: Span::DETACHED,
                    })
                }
            },
        };
        if let Some(comply) = crate::contact::comply_block(&analysis) {
            body.push(item(SubtaskItem::Comply(comply)));
            body.push(item(motion));
        }
        for e in crate::contact::evidence_entries(&analysis) {
            if !evidence.iter().any(|x| x.key.name == e.key.name) {
                evidence.push(e);
            }
        }
        (
            contact_name(configuration, index),
            SubtaskKind::Contact(configuration),
            frame,
        )
    } else {
        let mut config = opts.free_motion.clone();
        if opts.free_motion.buffer_mm <= 0.0 {
            config.buffer_mm = 2.5;
        }
        let plan = plan_with_buffer(&parts, config)?;
        if plan.buffer_mm < opts.free_motion.buffer_mm {
            notes.push(format!(
                "The region the demonstrations sweep is too narrow for a {} mm buffer: lowered to {} mm (§2.2.5).",
                opts.free_motion.buffer_mm,
                plan.buffer_mm
            ));
        }
        let free = guarded_subtask(&plan, "free");
        for it in free.body.items {
            match it.kind {
                SubtaskItem::Evidence(e) => {
                    evidence.extend(e.entries.into_iter().filter(|x| x.key.name != "demos"))
                }
                other => body.push(item(other)),
            }
        }
        (
            name_of(segmentation, index, count),
            SubtaskKind::Free,
            Matrix3::identity(),
        )
    };
    body.push(item(SubtaskItem::Speed(quantity(speed_mm_s, "mm/s"))));
    let subtask_samples: Vec<SubtaskSamples<'_>> = demos
        .iter()
        .zip(&ranges)
        .map(|(d, r)| SubtaskSamples {
            demo: &d.name,
            samples: &d.samples,
            range: r.clone(),
        })
        .collect();
    let Ending {
        until,
        evidence: until_evidence,
        description,
        force_floor_n,
    } = ending(
        &subtask_samples,
        &parts,
        &frame,
        last && kind == SubtaskKind::Free,
        last,
        opts,
        &mut notes,
    )?;
    body.push(item(SubtaskItem::Until(until)));
    for e in until_evidence {
        if !evidence.iter().any(|x| x.key.name == e.key.name) {
            evidence.push(e);
        }
    }
    body.push(item(SubtaskItem::Evidence(Evidence {
        entries: evidence,
        span: Span::DETACHED,
    })));
    let guarded = Guarded {
        name: ident(&name),
        body: block(body),
    };
    let mut comment = format!(
        "Subtask {}: {}; {}.",
        index + 1,
        kind_text(kind),
        description
    );
    for n in &notes {
        comment.push('\n');
        comment.push_str(n);
    }
    Ok(Some(Built {
        item: commented(TaskItem::Guarded(guarded), &comment),
        summary: SubtaskSummary {
            name,
            kind,
            termination: description,
            speed_mm_s,
            force_floor_n,
            ranges,
        },
    }))
}

fn kind_text(kind: SubtaskKind) -> &'static str {
    match kind {
        SubtaskKind::Free => "free motion",
        SubtaskKind::Contact(Configuration::Free) => "no constraint",
        SubtaskKind::Contact(Configuration::OneSurface) => "one constraint surface",
        SubtaskKind::Contact(Configuration::TwoSurfaces) => "two constraint surfaces",
        SubtaskKind::Contact(Configuration::Ambiguous) => {
            "one or two constraint surfaces (ambiguous, §3.5.2.3)"
        }
    }
}

fn mean_motion(parts: &[Demonstration]) -> Vector3<f64> {
    let sum: Vector3<f64> = parts
        .iter()
        .filter_map(|p| {
            let a = Vector3::from(p.samples.first()?.position_mm);
            let b = Vector3::from(p.samples.last()?.position_mm);
            (b - a).try_normalize(1e-9)
        })
        .sum();
    sum.try_normalize(1e-9).unwrap_or_else(Vector3::x)
}

pub(super) fn rounded_direction(v: &Vector3<f64>) -> [f64; 3] {
    [to_step(v.x, 0.01), to_step(v.y, 0.01), to_step(v.z, 0.01)]
}
