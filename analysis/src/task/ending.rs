//! How a subtask ends (thesis ch. 5), as its `until` clause: the learned
//! termination condition, with two rules of the assembly on top of a
//! distance (type 2) ending, and the target region that ends a task in free
//! motion.

use nalgebra::{Matrix3, Vector3};
use phd_compiler::syntax::ast::{
    Comparison, Direction, EvidenceEntry, Predicate, PredicateKind, Signal, Until,
};
use phd_compiler::syntax::build::{
    bound, direction, evidence_entry, quantity, vector_quantity, BuildError, Measure, Rounding,
};
use phd_compiler::Span;
use phd_demo::Demonstration;

use super::{SubtaskError, TaskOptions};
use crate::termination::{self, learn_termination_reaching, SubtaskSamples, Termination};

/// The last state's distance bound, as a multiple of the longest
/// demonstrated distance.
const LAST_STATE_BOUND: f64 = 1.5;

/// A departure's force condition counts after this fraction of the least
/// distance from the robot's start at which a demonstration met it.
const ARM_FRACTION: f64 = 0.5;

/// A type 1 state's `limit distance`, as a multiple of the farthest any
/// demonstration travelled in it.
const TRAVEL_BOUND: f64 = 1.5;

/// The `until` clause of a subtask and what it says.
pub(super) struct Ending {
    pub until: Until,
    pub evidence: Vec<EvidenceEntry>,
    /// For the script's comment and `phd analyze`'s summary.
    pub description: String,
    /// The largest force the clause waits for, N.
    pub force_floor_n: f64,
    /// `limit distance`: where the subtask fails if its condition never
    /// came, mm.
    pub limit_mm: Option<f64>,
    /// Per demonstration, the sample where the robot's `until` would first
    /// hold ([`termination::crossings`]).
    pub crossings: Vec<usize>,
}

/// The ending of one subtask: the target region when it ends the task in
/// free motion (`target`), else the learned termination; `last` says it is
/// the task's last subtask. Notes for the script's comment go to `notes`.
pub(super) fn ending(
    subtask_samples: &[SubtaskSamples<'_>],
    parts: &[Demonstration],
    frame: &Matrix3<f64>,
    target: bool,
    last: bool,
    robot_mm_s: &dyn Fn(&Vector3<f64>) -> f64,
    opts: &TaskOptions,
    notes: &mut Vec<String>,
) -> Result<Ending, SubtaskError> {
    let ends = subtask_samples.iter().map(|s| s.range.end).collect();
    if target {
        return target_region(parts, ends).map_err(SubtaskError::from);
    }
    let mut term_opts = opts.termination;
    term_opts.gravity = opts.gravity;
    let t = learn_termination_reaching(subtask_samples, frame, &term_opts, robot_mm_s)?;
    let crossings = match last {
        true => ends,
        false => termination::crossings(subtask_samples, &t, &term_opts),
    };
    let t = match t {
        // The last state ends where the demonstrations ended, against
        // whatever stopped them (ch. 5 gives the task's last state no
        // termination of its own). On a misaligned workpiece the stop is
        // nearer or farther than the demonstrated distance, by more than
        // their spread: the humans adapted the end of the state before, a
        // distance-ended state of the robot does not (an end 170 mm away
        // on a piece turned 5° is 15 mm off along the next edge). So the
        // distance becomes only a bound, half again past the longest
        // demonstration, and the guard below (the push along the motion)
        // ends the subtask at the stop.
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
                distance_mm: LAST_STATE_BOUND * (distance_mm + end_spread_mm / 2.0),
                end_spread_mm,
            }
        }
        other => other,
    };
    let mut force_floor_n = match &t {
        Termination::Condition {
            signal: Signal::Force,
            threshold,
            ..
        } => threshold.abs(),
        _ => 0.0,
    };
    notes.push(why(&t));
    let mut until = termination::until_clause(&t)?;
    // A type 1 condition that never comes means the contact is not where
    // the demonstrations met it (§5.2): a failure, not the state's end.
    let limit_mm = match t {
        Termination::Condition { .. } => {
            let bound_mm = travel_bound_mm(parts);
            notes.push(format!(
                "`limit distance {bound_mm} mm` (half again the farthest demonstration) fails the subtask should the condition never come."
            ));
            Some(bound_mm)
        }
        Termination::Distance { .. } => None,
    };
    if let Termination::Distance {
        direction_world, ..
    } = &t
    {
        // Type 2 ends by distance because nothing detectable marks the end
        // (§5.2). On a misaligned workpiece the next contact can come
        // first: a push along the motion above anything the demonstrations
        // felt here ends the subtask there, rather than the supervisor
        // stopping the task.
        let guard = force_guard_n(parts, direction_world, &opts.gravity);
        until.predicates.push(Predicate {
            kind: PredicateKind::Component {
                signal: Signal::Force,
                direction: Some(Direction::Vector(direction(direction_world.as_slice())?)),
                comparison: Comparison::Gt,
                threshold: quantity(guard, Measure::Force)?,
                after: None,
            },
            span: Span::DETACHED,
        });
        force_floor_n = force_floor_n.max(guard);
    }
    Ok(Ending {
        until,
        evidence: termination::evidence_entries(&t)?,
        description: describe(&t),
        force_floor_n,
        limit_mm,
        crossings,
    })
}

fn describe(t: &Termination) -> String {
    match t {
        Termination::Condition {
            signal,
            detectability,
            threshold,
            ..
        } => {
            let what = match signal {
                Signal::Force if *threshold < 0.0 => "contact loss",
                Signal::Force => "force threshold",
                Signal::Velocity => "velocity threshold",
            };
            format!("ends on a {what} (type 1, detectability {detectability:.2})")
        }
        Termination::Distance { distance_mm, .. } => {
            format!("ends by distance, {distance_mm:.0} mm (type 2)")
        }
    }
}

/// Why the ending was chosen, for the script's comment (§5.2–5.3).
fn why(t: &Termination) -> String {
    match t {
        Termination::Condition {
            signal,
            threshold,
            steady_max,
            transition_min,
            ..
        } => {
            let unit = match signal {
                Signal::Force => "N",
                Signal::Velocity => "mm/s",
            };
            let loss = if *threshold < 0.0 && *signal == Signal::Force {
                " The push eases off as contact is lost, so the condition is that push falling below the level, not a pull."
            } else {
                ""
            };
            format!(
                "Every demonstration crosses the threshold: it lies halfway between the steady state's maximum {steady_max:.2} {unit} and the least transition peak {transition_min:.2} {unit}.{loss}"
            )
        }
        Termination::Distance { .. } => "No force or velocity changes clearly at the end of every demonstration (detectability, or a gap above the sensor's noise, too small): a distance.".into(),
    }
}

/// The travel bound of a guarded move: half again past the farthest any
/// demonstration got from where the state started, on a 1 mm grid
/// rounding up, so no script carries the arm far past anything
/// demonstrated when its condition is never met.
fn travel_bound_mm(parts: &[Demonstration]) -> f64 {
    let farthest = parts
        .iter()
        .filter_map(|p| {
            let start = Vector3::from(p.samples.first()?.position_mm);
            p.samples
                .iter()
                .map(|s| (Vector3::from(s.position_mm) - start).norm())
                .reduce(f64::max)
        })
        .fold(0.0, f64::max);
    (TRAVEL_BOUND * farthest).ceil().max(1.0)
}

/// The guard of a distance termination: a quarter above the largest push
/// along the motion any demonstration made in the subtask, and at least
/// 1 N above it (force noise), chosen on a 0.5 N grid rounding up (the
/// margin only grows).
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

/// The end of a task in free motion: the target region from the spread of
/// the demonstrated end points (type 2, §5.2): a sphere round their mean
/// that holds every one of them (its radius rounded up), at least 1 mm.
fn target_region(parts: &[Demonstration], end_samples: Vec<usize>) -> Result<Ending, BuildError> {
    let ends: Vec<Vector3<f64>> = parts
        .iter()
        .filter_map(|p| p.samples.last().map(|s| Vector3::from(s.position_mm)))
        .collect();
    let centre = ends.iter().sum::<Vector3<f64>>() / ends.len().max(1) as f64;
    let spread = ends.iter().map(|e| (e - centre).norm()).fold(0.0, f64::max);
    let radius = bound(spread.max(1.0), Measure::Length, Rounding::Up)?;
    let description = format!(
        "ends in the target region, {:.0} mm round the mean end (type 2)",
        radius.value
    );
    let until = Until {
        predicates: vec![Predicate {
            kind: PredicateKind::Within {
                radius,
                center: vector_quantity(centre.as_slice(), Measure::Length)?,
            },
            span: Span::DETACHED,
        }],
        span: Span::DETACHED,
    };
    Ok(Ending {
        until,
        evidence: vec![evidence_entry("end_spread", spread, Measure::Length)?],
        description,
        force_floor_n: 0.0,
        limit_mm: None,
        crossings: end_samples,
    })
}

/// Per demonstration, the straight-line distance (as the runtime measures
/// `distance` and `after`) from where the robot would start the state
/// (`from`) to where its `until` first holds (`crossings`).
pub(super) fn travels_to_crossing(
    demos: &[Demonstration],
    from: &[usize],
    crossings: &[usize],
) -> Vec<f64> {
    demos
        .iter()
        .zip(from.iter().zip(crossings))
        .filter_map(|(d, (&a, &b))| {
            let at = |k: usize| d.samples.get(k).map(|s| Vector3::from(s.position_mm));
            Some((at(b)? - at(a)?).norm())
        })
        .collect()
}

/// Free motion that leaves a contact starts pressed on the edge it leaves
/// (the previous `until` fires while the tool still touches it), and a
/// path a millimetre lower than the demonstrations' knocks that edge with
/// the force the landing condition waits for. No demonstration met the
/// condition within `travels` of its start: it counts only after half the
/// least of them (`after`), nearer being the departure, not the landing.
pub(super) fn arm_after_departure(
    until: &mut Until,
    travels: &[f64],
) -> Result<Option<String>, BuildError> {
    let least_mm = travels.iter().copied().fold(f64::INFINITY, f64::min);
    let after_mm = (ARM_FRACTION * least_mm).floor();
    let Some(Predicate {
        kind: PredicateKind::Component { after, .. },
        ..
    }) = until.predicates.first_mut()
    else {
        return Ok(None);
    };
    if !after_mm.is_finite() || after_mm < 1.0 {
        return Ok(None);
    }
    *after = Some(quantity(after_mm, Measure::Length)?);
    Ok(Some(format!(
        "The condition counts `after {after_mm} mm`: no demonstration met it within {least_mm:.0} mm of where the robot leaves the previous contact, and nearer, a force is the tool still pressing on the edge it leaves."
    )))
}

/// The fastest the robot moves along a unit direction on the polyline
/// `points_mm` (from its first point) at `speed_mm_s`: the velocity a
/// condition on this subtask can wait for. Without points, unbounded.
pub(super) fn path_velocity_mm_s(
    points_mm: &[Vector3<f64>],
    speed_mm_s: f64,
    d: &Vector3<f64>,
) -> f64 {
    if points_mm.len() < 2 {
        return f64::INFINITY;
    }
    points_mm
        .windows(2)
        .filter_map(|w| (w[1] - w[0]).try_normalize(1e-9))
        .map(|u| speed_mm_s * u.dot(d))
        .fold(0.0, f64::max)
}
