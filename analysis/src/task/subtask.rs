//! One `guarded` subtask from corresponding segments of every
//! demonstration: free motion (ch. 2: a path with a buffer) or a contact
//! state (ch. 3: a `comply` block and a motion), ended by the termination
//! condition of ch. 5, with the evidence the checker re-derives from.

use nalgebra::{Matrix3, Vector3};
use phd_compiler::syntax::ast::Evidence;
use phd_compiler::syntax::ast::{
    Direction, EvidenceEntry, Guarded, Item, Move, MoveTarget, Predicate, PredicateKind,
    SubtaskItem, TaskItem, Until,
};
use phd_compiler::syntax::build::{
    block, commented, evidence_entry, ident, item, quantity, significant, to_step, vector,
    vector_quantity,
};
use phd_compiler::Span;
use phd_demo::Demonstration;

use super::envelope::windowed_speeds;
use super::TaskOptions;
use crate::contact::{analyze_contact_state, Configuration, StateSamples};
use crate::free_space::{guarded_subtask, plan_free_motion};
use crate::segmentation::Segmentation;
use crate::termination::{self, learn_termination, SubtaskSamples, Termination};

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

fn travel_mm(samples: &[phd_demo::Sample]) -> f64 {
    match (samples.first(), samples.last()) {
        (Some(a), Some(b)) => {
            let d = Vector3::from(b.position_mm) - Vector3::from(a.position_mm);
            let furthest = samples
                .iter()
                .map(|s| (Vector3::from(s.position_mm) - Vector3::from(a.position_mm)).norm())
                .fold(0.0, f64::max);
            d.norm().max(furthest)
        }
        _ => 0.0,
    }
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
        let analysis = analyze_contact_state(&states, &contact_opts).map_err(|e| e.to_string())?;
        let configuration = analysis.configuration;
        let frame = analysis
            .compliance
            .as_ref()
            .map(|c| Matrix3::from_columns(&[c.frame.x, c.frame.y, c.frame.z]))
            .unwrap_or_else(Matrix3::identity);
        if let Some(comply) = crate::contact::comply_block(&analysis) {
            body.push(item(SubtaskItem::Comply(comply)));
            match crate::contact::motion(&analysis) {
                Some(m) => body.push(item(SubtaskItem::Move(m))),
                None => match surface_path(&analysis, opts) {
                    Ok(path) => body.push(item(SubtaskItem::Path(path))),
                    // Why is in the planner's error; the script says what
                    // the robot does instead.
                    Err(_) => {
                        notes.push(format!(
                            "No path in X_A keeps the {} mm buffer: along the mean direction.",
                            opts.contact.buffer_mm
                        ));
                        body.push(item(SubtaskItem::Move(Move {
                            target: MoveTarget::Along(Direction::Vector(vector(
                                &rounded_direction(&mean_motion(&parts)),
                            ))),
                            span: Span::DETACHED,
                        })));
                    }
                },
            }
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
                // Points that round to the same micrometre say nothing twice.
                SubtaskItem::Path(mut path) => {
                    path.points.dedup_by(|a, b| a.components == b.components);
                    body.push(item(SubtaskItem::Path(path)));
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
    let (until, until_evidence, description, force_floor_n) = if last && kind == SubtaskKind::Free {
        target_region(&parts)
    } else {
        let mut term_opts = opts.termination;
        term_opts.gravity = opts.gravity;
        let t =
            learn_termination(&subtask_samples, &frame, &term_opts).map_err(|e| e.to_string())?;
        let t = match t {
            // The last state ends where the demonstrations ended, against
            // whatever stopped them; on a misaligned workpiece that is
            // nearer or farther than the mean distance. The distance becomes
            // a bound past every demonstration, and the guard below (the
            // push along the motion) ends the subtask at the stop.
            Termination::Distance {
                direction_world,
                distance_mm,
                end_spread_mm,
            } if last => {
                notes.push(format!(
                    "The demonstrations ended here after {distance_mm:.0} ± {:.0} mm: the distance is a bound, the stop ends it.",
                    end_spread_mm / 2.0
                ));
                Termination::Distance {
                    direction_world,
                    distance_mm: distance_mm + 2.0 * end_spread_mm.max(5.0),
                    end_spread_mm,
                }
            }
            other => other,
        };
        let floor = match &t {
            Termination::Condition {
                signal: phd_compiler::syntax::ast::Signal::Force,
                threshold,
                ..
            } => *threshold,
            _ => 0.0,
        };
        let mut until = termination::until_clause(&t);
        let mut floor = floor;
        if let Termination::Distance {
            direction_world, ..
        } = &t
        {
            // Type 2 ends by distance because nothing detectable marks the
            // end (§5.2). On a misaligned workpiece the next contact can
            // come first: a push along the motion above anything the
            // demonstrations felt here ends the subtask there, rather than
            // the supervisor stopping the task.
            let guard = force_guard_n(&parts, direction_world, &opts.gravity);
            until.predicates.push(Predicate {
                kind: PredicateKind::Component {
                    signal: phd_compiler::syntax::ast::Signal::Force,
                    direction: Some(Direction::Vector(vector(&rounded_direction(
                        direction_world,
                    )))),
                    comparison: phd_compiler::syntax::ast::Comparison::Gt,
                    threshold: quantity(guard, "N"),
                },
                span: Span::DETACHED,
            });
            floor = floor.max(guard);
        }
        (
            until,
            termination::evidence_entries(&t),
            describe(&t),
            floor,
        )
    };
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

/// One constraint surface: the shortest path inside X_A, the region the
/// demonstrations sweep on the detected surface (eq. 3.15, §3.5.2.1), found
/// by the planar free-space planner with the contact analysis's buffer b, in
/// surface coordinates relative to where contact was made.
fn surface_path(
    analysis: &crate::contact::ContactAnalysis,
    opts: &TaskOptions,
) -> Result<phd_compiler::syntax::ast::Path, String> {
    let view = analysis
        .one_surface
        .as_ref()
        .ok_or("the state is not read as one surface")?;
    let planar: Vec<Demonstration> = view
        .paths
        .iter()
        .map(|p| Demonstration {
            name: p.demo.clone(),
            samples: p
                .points_mm
                .iter()
                .enumerate()
                .map(|(i, xz)| phd_demo::Sample {
                    t_s: i as f64,
                    position_mm: [xz[0], xz[1], 0.0],
                    force_n: [0.0; 3],
                    grip_closed: true,
                })
                .collect(),
        })
        .collect();
    let mut config = opts.free_motion.clone();
    config.buffer_mm = opts.contact.buffer_mm;
    config.dimension = crate::free_space::Dimension::Planar;
    let plan = plan_free_motion(&planar, &config).map_err(|e| e.to_string())?;
    Ok(phd_compiler::syntax::ast::Path {
        points: plan
            .path_mm
            .iter()
            .map(|p| vector(&[to_step(p[0], 0.1), to_step(p[1], 0.1)]))
            .collect(),
        unit: phd_compiler::syntax::build::unit("mm"),
        frame: Some(ident("surface")),
        buffer: quantity(plan.buffer_mm, "mm"),
        span: Span::DETACHED,
    })
}

/// The free-motion plan with the configured buffer, or, where the
/// demonstrations run closer together than it allows, the widest of b/2,
/// b/4, b/8 that fits (§3.5.2.1: the buffer may be lowered where the region
/// is narrower).
fn plan_with_buffer(
    parts: &[Demonstration],
    mut config: crate::free_space::FreeMotionConfig,
) -> Result<crate::free_space::FreeMotionPlan, String> {
    let mut last = None;
    for _ in 0..4 {
        match plan_free_motion(parts, &config) {
            Ok(plan) => return Ok(plan),
            // The 3D method cannot advance when no cross-section keeps the
            // buffer: the same narrowness, found while stepping.
            Err(
                crate::free_space::FreeSpaceError::BufferTooWide { .. }
                | crate::free_space::FreeSpaceError::NoPath { .. },
            ) => {
                last = Some(config.buffer_mm);
                config.buffer_mm /= 2.0;
            }
            Err(e) => return Err(e.to_string()),
        }
    }
    Err(format!(
        "the demonstrations run too close together for any buffer (tried down to {} mm)",
        last.unwrap_or(config.buffer_mm)
    ))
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

fn describe(t: &Termination) -> String {
    match t {
        Termination::Condition {
            signal,
            detectability,
            ..
        } => {
            let what = match signal {
                phd_compiler::syntax::ast::Signal::Force => "force",
                phd_compiler::syntax::ast::Signal::Velocity => "velocity",
            };
            format!("ends on a {what} threshold (type 1, detectability {detectability:.2})")
        }
        Termination::Distance { distance_mm, .. } => {
            format!("ends by distance, {distance_mm:.0} mm (type 2)")
        }
    }
}

/// The guard of a distance termination: a quarter above the largest push
/// along the motion any demonstration made in the subtask, and at least
/// 1 N above it (force noise), rounded up to 0.5 N.
fn force_guard_n(
    parts: &[Demonstration],
    direction: &Vector3<f64>,
    gravity: &crate::contact::GravityLoad,
) -> f64 {
    let steady = parts
        .iter()
        .flat_map(|p| p.samples.iter())
        .map(|s| gravity.contact_force(s.force_n).dot(direction))
        .fold(0.0, f64::max);
    ((steady * 1.25).max(steady + 1.0) * 2.0).ceil() / 2.0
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

fn rounded_direction(v: &Vector3<f64>) -> [f64; 3] {
    [to_step(v.x, 0.01), to_step(v.y, 0.01), to_step(v.z, 0.01)]
}

/// The end of a task in free motion: the target region from the spread of
/// the demonstrated end points (type 2, §5.2).
fn target_region(parts: &[Demonstration]) -> (Until, Vec<EvidenceEntry>, String, f64) {
    let ends: Vec<Vector3<f64>> = parts
        .iter()
        .filter_map(|p| p.samples.last().map(|s| Vector3::from(s.position_mm)))
        .collect();
    let centre = ends.iter().sum::<Vector3<f64>>() / ends.len().max(1) as f64;
    let spread = ends.iter().map(|e| (e - centre).norm()).fold(0.0, f64::max);
    let radius = significant(spread.max(1.0), 2).ceil();
    let until = Until {
        predicates: vec![Predicate {
            kind: PredicateKind::Within {
                radius: quantity(radius, "mm"),
                center: vector_quantity(
                    &[
                        to_step(centre.x, 0.1),
                        to_step(centre.y, 0.1),
                        to_step(centre.z, 0.1),
                    ],
                    "mm",
                ),
            },
            span: Span::DETACHED,
        }],
        span: Span::DETACHED,
    };
    (
        until,
        vec![evidence_entry("end_spread", to_step(spread, 0.1), "mm")],
        format!("ends in the target region, {radius} mm round the mean end (type 2)"),
        0.0,
    )
}
