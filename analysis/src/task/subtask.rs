//! One `guarded` subtask from corresponding segments of every
//! demonstration: free motion (ch. 2: a path with a buffer) or a contact
//! state (ch. 3: a `comply` block and a motion), ended by the termination
//! condition of ch. 5, with the evidence the checker re-derives from.

use nalgebra::{Matrix3, Vector3};
use phd_compiler::syntax::ast::{
    Direction, Evidence, EvidenceEntry, Guarded, Item, Move, MoveTarget, SubtaskItem, SubtaskLimit,
    TaskItem,
};
use phd_compiler::syntax::build::{
    block, commented, direction, evidence_entry, ident, item, quantity, Measure,
};
use phd_compiler::Span;
use phd_demo::Demonstration;

use super::ending::{ending, Ending};
use super::envelope::windowed_speeds;
use super::motion::{plan_with_buffer, surface_path};
use super::recovery::default_recovery;
use super::{SubtaskError, TaskOptions};
use crate::contact::{analyze_contact_state, Configuration, StateSamples};
use crate::free_space::guarded_subtask_in;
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
    /// How far its recovery retracts, mm (0 without one).
    pub retract_mm: f64,
    /// Sample ranges per demonstration.
    pub ranges: Vec<std::ops::Range<usize>>,
}

pub(super) struct Built {
    pub item: Item<TaskItem>,
    pub summary: SubtaskSummary,
    /// Per demonstration, the sample where the robot would end this
    /// subtask: where the next one starts.
    pub crossings: Vec<usize>,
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

/// The demonstrated speed: median over demonstrations of each one's
/// median. A commanded speed is chosen, not measured: on a 5 mm/s grid, at
/// least 5 mm/s.
fn speed_of(parts: &[Demonstration]) -> f64 {
    let per_demo: Vec<f64> = parts
        .iter()
        .map(|d| median(windowed_speeds(d, 0.25)))
        .collect();
    ((median(per_demo) / 5.0).round() * 5.0).max(5.0)
}

/// The body of a subtask before its `speed`, `until` and `evidence`.
struct Body {
    items: Vec<Item<SubtaskItem>>,
    /// A free motion's path from where the robot starts it (empty for a
    /// contact state): how fast it can move along each direction.
    path_mm: Vec<Vector3<f64>>,
    evidence: Vec<EvidenceEntry>,
    name: String,
    kind: SubtaskKind,
    /// The subtask frame (columns x, y, z in the world) the termination is
    /// learned in.
    frame: Matrix3<f64>,
}

/// Adds `entries` whose keys are not there yet.
fn merge(evidence: &mut Vec<EvidenceEntry>, entries: Vec<EvidenceEntry>) {
    for e in entries {
        if !evidence.iter().any(|x| x.key.name == e.key.name) {
            evidence.push(e);
        }
    }
}

/// `starts`: where the robot would have left the subtask before, per
/// demonstration (its `crossings`), when there is one.
pub(super) fn build(
    demos: &[Demonstration],
    segmentation: &Segmentation,
    index: usize,
    count: usize,
    starts: Option<&[usize]>,
    opts: &TaskOptions,
) -> Result<Option<Built>, SubtaskError> {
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
    let mut notes: Vec<String> = Vec::new();
    let Body {
        items: mut body,
        path_mm,
        mut evidence,
        name,
        kind,
        frame,
    } = if is_contact(segmentation, index) {
        contact_body(&parts, index, opts, &mut notes)?
    } else {
        let from = robot_starts(demos, &ranges, starts);
        free_body(&from, segmentation, index, count, opts, &mut notes)?
    };
    body.push(item(SubtaskItem::Speed(quantity(
        speed_mm_s,
        Measure::Speed,
    )?)));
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
        limit_mm,
        crossings,
    } = ending(
        &subtask_samples,
        &parts,
        &frame,
        last && kind == SubtaskKind::Free,
        last,
        &|d| super::ending::path_velocity_mm_s(&path_mm, speed_mm_s, d),
        opts,
        &mut notes,
    )?;
    let mut until = until;
    if kind == SubtaskKind::Free && index > 0 {
        let from: Vec<usize> = (0..demos.len())
            .map(|i| robot_start(starts, i, &ranges[i]))
            .collect();
        let travels = super::ending::travels_to_crossing(demos, &from, &crossings);
        notes.extend(super::ending::arm_after_departure(&mut until, &travels)?);
    }
    body.push(item(SubtaskItem::Until(until)));
    if let Some(d) = limit_mm {
        body.push(item(SubtaskItem::Limit(SubtaskLimit {
            distance: quantity(d, Measure::Length)?,
            span: Span::DETACHED,
        })));
    }
    merge(&mut evidence, until_evidence);
    let pressed = body
        .iter()
        .any(|i| matches!(i.kind, SubtaskItem::Comply(_)));
    let recovery = match pressed {
        true => Some(default_recovery(
            &evidence,
            opts.contact.buffer_mm,
            speed_mm_s,
        )?),
        false => None,
    };
    body.push(item(SubtaskItem::Evidence(Evidence {
        entries: evidence,
        span: Span::DETACHED,
    })));
    let retract_mm = recovery.as_ref().map_or(0.0, |r| r.1);
    body.extend(recovery.map(|r| r.0));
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
            retract_mm,
            ranges,
        },
        crossings,
    }))
}

/// A contact state (ch. 3): its `comply` block when it has a compliance,
/// and always its motion.
fn contact_body(
    parts: &[Demonstration],
    index: usize,
    opts: &TaskOptions,
    notes: &mut Vec<String>,
) -> Result<Body, SubtaskError> {
    let states: Vec<StateSamples<'_>> = parts
        .iter()
        .map(|p| StateSamples {
            demo: &p.name,
            samples: &p.samples,
        })
        .collect();
    let mut contact_opts = opts.contact;
    contact_opts.gravity = opts.gravity;
    let mut analysis = analyze_contact_state(&states, &contact_opts)?;
    let configuration = analysis.configuration;
    let frame = analysis
        .compliance
        .as_ref()
        .map(|c| Matrix3::from_columns(&[c.frame.x, c.frame.y, c.frame.z]))
        .unwrap_or_else(Matrix3::identity);
    let motion = match crate::contact::motion(&analysis) {
        Some(m) => SubtaskItem::Move(m),
        None if configuration == Configuration::Free => {
            notes.push(
                "No constraint force in the demonstrations: along their mean direction.".into(),
            );
            mean_direction_move(parts)?
        }
        None => {
            let (motion, lowered) = one_surface_motion(&analysis, parts, opts, notes)?;
            if let Some(buffer_mm) = lowered {
                // eq. 3.26 depends on b: the compliance for the buffer found.
                contact_opts.buffer_mm = buffer_mm;
                analysis = analyze_contact_state(&states, &contact_opts)?;
            }
            motion
        }
    };
    if analysis
        .two_surfaces
        .as_ref()
        .is_some_and(|v| v.force_band.whole_state && configuration == Configuration::TwoSurfaces)
    {
        notes.push("The demonstrated force directions drift along the state, so no constant direction lies within all of them: F_A is their band over the whole state (§3.4.5).".into());
    }
    let mut items = Vec::new();
    if let Some(comply) = crate::contact::comply_block(&analysis)? {
        items.push(item(SubtaskItem::Comply(comply)));
    }
    items.push(item(motion));
    let mut evidence = vec![evidence_entry(
        "demos",
        parts.len() as f64,
        Measure::Number,
    )?];
    merge(&mut evidence, crate::contact::evidence_entries(&analysis)?);
    Ok(Body {
        items,
        path_mm: Vec::new(),
        evidence,
        name: contact_name(configuration, index),
        kind: SubtaskKind::Contact(configuration),
        frame,
    })
}

/// One surface: the shortest path in X_A with the buffer b, or the widest
/// of b/2, b/4, b/8 that fits (§3.5.2.1), with the lowered buffer when it
/// was lowered. Where the planner finds no path, the robot moves along the
/// demonstrations' mean direction and the script's comment says why.
fn one_surface_motion(
    analysis: &crate::contact::ContactAnalysis,
    parts: &[Demonstration],
    opts: &TaskOptions,
    notes: &mut Vec<String>,
) -> Result<(SubtaskItem, Option<f64>), SubtaskError> {
    let asked_mm = opts.contact.buffer_mm;
    match surface_path(analysis, opts) {
        Ok((path, buffer_mm)) => {
            let lowered = (buffer_mm < asked_mm).then(|| {
                notes.push(format!(
                    "X_A is too narrow for a {asked_mm} mm buffer: lowered to {buffer_mm} mm (§3.5.2.1), the stiffness bounds with it."
                ));
                buffer_mm
            });
            Ok((SubtaskItem::Path(path), lowered))
        }
        // The planner's own failures have a fallback; anything else (a
        // number the builder refuses) is an error of the analysis.
        Err(e @ (SubtaskError::FreeSpace(_) | SubtaskError::NoBufferFits { .. })) => {
            notes.push(format!("No path in X_A: {e}; along the mean direction."));
            Ok((mean_direction_move(parts)?, None))
        }
        Err(e) => Err(e),
    }
}

/// Free motion (ch. 2): the path with the buffer, lowered where the region
/// is narrower (§2.2.5).
fn free_body(
    parts: &[Demonstration],
    segmentation: &Segmentation,
    index: usize,
    count: usize,
    opts: &TaskOptions,
    notes: &mut Vec<String>,
) -> Result<Body, SubtaskError> {
    let mut config = opts.free_motion.clone();
    if opts.free_motion.buffer_mm <= 0.0 {
        config.buffer_mm = 2.5;
    }
    let smallest_mm = config.buffer_mm / 8.0;
    // Free motion after a contact starts where that contact ended, which
    // moves with the workpiece: a path fixed in the base frame would carry
    // the robot into a workpiece misaligned towards it (over the edge it
    // slid up, say). Compared from their starts (as eq. 3.15 compares a
    // contact state's demonstrations from where contact was made), the
    // demonstrations give a path from wherever the robot is.
    let relative = index > 0;
    let shifted;
    let parts = if relative {
        shifted = from_start(parts);
        &shifted[..]
    } else {
        parts
    };
    let plan = plan_with_buffer(parts, config, true)?;
    if plan.buffer_mm <= 0.0 {
        notes.push(format!(
            "The demonstrations run too close together for any buffer (tried down to {smallest_mm} mm): the path keeps none (App. III), so the robot must follow it more accurately than that where they run closest, or the task needs more varied demonstrations."
        ));
    } else if plan.buffer_mm < opts.free_motion.buffer_mm {
        notes.push(format!(
            "The region the demonstrations sweep is too narrow for a {} mm buffer: lowered to {} mm (§2.2.5).",
            opts.free_motion.buffer_mm,
            plan.buffer_mm
        ));
    }
    let mut items = Vec::new();
    let mut evidence = Vec::new();
    let frame = relative.then_some("start");
    if relative {
        notes.push("The path is relative to where the subtask starts (`in start`): the demonstrations compared from where the robot would leave the previous contact, where its `until` first holds in each.".into());
    }
    for it in guarded_subtask_in(&plan, "free", frame)?.body.items {
        match it.kind {
            SubtaskItem::Evidence(e) => evidence.extend(e.entries),
            other => items.push(item(other)),
        }
    }
    Ok(Body {
        items,
        path_mm: std::iter::once(Vector3::zeros())
            .filter(|_| relative)
            .chain(plan.path_mm.iter().map(|p| Vector3::from(*p)))
            .collect(),
        evidence,
        name: name_of(segmentation, index, count),
        kind: SubtaskKind::Free,
        frame: Matrix3::identity(),
    })
}

/// Each demonstration's free motion from where the robot would start it:
/// from the sample where the state before would have ended on the robot
/// (`starts`), which lies before the segment's start when the robot's
/// condition fires before the demonstrator left the contact (a few mm
/// short of a top edge, say) and after it when late. A path compared from
/// the segment starts would begin the robot's motion that far off, and
/// carry it into the edge it had not yet cleared.
fn robot_starts(
    demos: &[Demonstration],
    ranges: &[std::ops::Range<usize>],
    starts: Option<&[usize]>,
) -> Vec<Demonstration> {
    demos
        .iter()
        .zip(ranges)
        .enumerate()
        .map(|(i, (d, r))| {
            let from = robot_start(starts, i, r);
            Demonstration {
                name: d.name.clone(),
                samples: d.samples[from..r.end].to_vec(),
            }
        })
        .collect()
}

/// Where demonstration `i`'s state would begin on the robot: where the
/// previous state's `until` first held (`starts`), else the segment start.
fn robot_start(starts: Option<&[usize]>, i: usize, r: &std::ops::Range<usize>) -> usize {
    starts
        .and_then(|s| s.get(i).copied())
        .filter(|&k| k + 1 < r.end)
        .unwrap_or(r.start)
}

/// Each demonstration moved so that it starts at the origin.
fn from_start(parts: &[Demonstration]) -> Vec<Demonstration> {
    parts
        .iter()
        .map(|p| {
            let o = p.samples.first().map_or([0.0; 3], |s| s.position_mm);
            let mut d = p.clone();
            for s in &mut d.samples {
                for (x, o) in s.position_mm.iter_mut().zip(o) {
                    *x -= o;
                }
            }
            d
        })
        .collect()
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

/// `move along [mean direction]`: the demonstrations' mean net motion.
fn mean_direction_move(parts: &[Demonstration]) -> Result<SubtaskItem, SubtaskError> {
    Ok(SubtaskItem::Move(Move {
        target: MoveTarget::Along(Direction::Vector(direction(mean_motion(parts).as_slice())?)),
        span: Span::DETACHED,
    }))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::contact::GravityLoad;
    use phd_demo::Sample;

    fn options() -> TaskOptions {
        TaskOptions {
            name: "t".into(),
            robot: None,
            tool: None,
            gravity: GravityLoad::NONE,
            free_motion: Default::default(),
            contact: Default::default(),
            segmentation: Default::default(),
            termination: Default::default(),
            provenance: String::new(),
            min_demos: 3,
        }
    }

    /// A demonstration sliding along x at 20 mm/s and feeling no force.
    fn unloaded(name: &str, y_mm: f64) -> Demonstration {
        Demonstration {
            name: name.into(),
            samples: (0..60)
                .map(|i| {
                    let t = i as f64 / 37.0;
                    Sample {
                        t_s: t,
                        position_mm: [20.0 * t, y_mm, 0.0],
                        force_n: [0.0; 3],
                        grip_closed: true,
                    }
                })
                .collect(),
        }
    }

    /// A state the segmentation calls contact but whose demonstrations
    /// feel no constraint force (configuration free) still moves: along
    /// the demonstrations' mean direction, as its comment says.
    #[test]
    fn a_contact_state_read_as_free_still_gets_its_motion() {
        let parts = [unloaded("a", 0.0), unloaded("b", 1.0), unloaded("c", -1.0)];
        let mut notes = Vec::new();
        let body = contact_body(&parts, 1, &options(), &mut notes).expect("analysed");
        assert_eq!(body.kind, SubtaskKind::Contact(Configuration::Free));
        let kinds: Vec<&SubtaskItem> = body.items.iter().map(|i| &i.kind).collect();
        assert!(
            !kinds.iter().any(|k| matches!(k, SubtaskItem::Comply(_))),
            "{kinds:?}"
        );
        let moves: Vec<&Vec<f64>> = kinds
            .iter()
            .filter_map(|k| match k {
                SubtaskItem::Move(Move {
                    target: MoveTarget::Along(Direction::Vector(v)),
                    ..
                }) => Some(&v.components),
                _ => None,
            })
            .collect();
        assert_eq!(moves, [&vec![1.0, 0.0, 0.0]], "{kinds:?}");
        assert!(
            notes.iter().any(|n| n.contains("mean direction")),
            "{notes:?}"
        );
    }
}
