//! What ends a subtask on a robot that senses no force: contact input bits
//! (for force predicates, and for a velocity predicate that can only mean
//! the pressed contact was lost), distance travelled, a target region that
//! the motion ends in, and time (`TI`). And the passive compliance: a
//! `comply` block lowers only if the wrist's stiffness lies in its bounds,
//! and its nominal force is reached by pressing into the contact.

use super::lower::{span, BitTest, Lowering, Op, Origin};
use crate::profile::ContactInput;
use nalgebra::Vector3;
use phd_compiler::diagnostics::Severity;
use phd_compiler::plan::{Comparison, Motion, Subtask, Termination};
use phd_compiler::{Code, Diagnostic};

/// A contact input and a plan direction match within this angle (the
/// angle within which a velocity predicate means contact loss, the
/// compiler's `CONTACT_LOSS_MAX_ANGLE_DEG`, is the same by choice).
const MATCH_DEG: f64 = 10.0;

/// The tests that end one subtask.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Tests {
    /// The subtask ends when input `bit` is on (or off).
    pub bits: Vec<BitTest>,
    pub distance_mm: Option<f64>,
    /// The `until` predicate that bounds the steps (a distance), else the
    /// subtask (its bound is the profile's travel).
    pub bound: Option<Origin>,
    pub time_s: Option<f64>,
    /// Moved on after the subtask's event: a lost press, along its direction.
    pub follow_through_mm: Option<Vector3<f64>>,
}

impl Tests {
    pub fn ends_by_distance(&self) -> bool {
        self.distance_mm.is_some()
    }
}

/// The contact the wrist is pressed into during a `comply` block.
struct Press {
    direction: Vector3<f64>,
    force_n: f64,
    input: ContactInput,
}

fn axis_name(i: usize) -> &'static str {
    ["x", "y", "z"][i]
}

/// Checks the stiffness bounds and presses to the nominal force.
fn comply(l: &mut Lowering<'_>, s: &Subtask) -> Result<Option<Press>, ()> {
    let Some(c) = &s.compliance else {
        return Ok(None);
    };
    let mut ok = true;
    for i in 0..3 {
        let axis = c.rotation.matrix().column(i).into_owned();
        let k = l.profile.wrist_stiffness_along(&axis);
        let range = c.stiffness[i];
        if !range.contains(k) {
            ok = false;
            let bound = match (range.min_n_per_mm, range.max_n_per_mm) {
                (Some(lo), Some(hi)) => format!("{lo}..{hi} N/mm"),
                (Some(lo), None) => format!(">= {lo} N/mm"),
                (None, Some(hi)) => format!("<= {hi} N/mm"),
                (None, None) => "any".into(),
            };
            l.diagnostics.push(
                Diagnostic::error(
                    Code::StiffnessOutsideBounds,
                    format!("the passive wrist is {k:.2} N/mm along the frame's {}, outside {bound}", axis_name(i)),
                )
                .with_label(span(s.source), "this subtask's comply block")
                .with_note(format!("profile `{}`: wrist stiffness {:?} N/mm along world x, y, z", l.profile.name, l.profile.wrist.stiffness_n_per_mm))
                .with_help("fit a wrist whose stiffness lies in the bounds, or re-derive the bounds from more demonstrations"),
            );
        }
    }
    if !ok {
        return Err(());
    }
    let Some(f) = c.nominal_force_n.filter(|f| f.norm() > 1e-9) else {
        return Ok(None);
    };
    let n = f.normalize();
    let Some(input) = l
        .profile
        .contact_input_along(&n, MATCH_DEG.to_radians())
        .cloned()
    else {
        l.diagnostics.push(no_input(s, &n, "the nominal force"));
        return Err(());
    };
    if input.trip_force_n > f.norm() {
        l.diagnostics.push(
            Diagnostic::error(
                Code::ContactThreshold,
                format!("input bit {} trips at {} N, above the nominal force {:.1} N, so the contact cannot be confirmed", input.bit, input.trip_force_n, f.norm()),
            )
            .with_label(span(s.source), "this subtask's nominal force")
            .with_help("press harder than the switch trips, or fit a more sensitive switch along it"),
        );
        return Err(());
    }
    // Press: back off along −n until the bit is off (it may be on at any
    // force), step along n until it trips (force ≈ trip, to one step), then
    // on by (f − trip) / k so that the wrist holds f (f = K Δx, eq. 3.22).
    let off = l.label();
    let pressed = l.label();
    let travel = l.profile.guarded.max_travel_mm;
    let step = l.profile.guarded.step_mm;
    l.need("TB", s.source);
    l.need("GT", s.source);
    l.ops.push(Op::Comment(format!(
        "press {:.1} N along [{:.2}, {:.2}, {:.2}]",
        f.norm(),
        n.x,
        n.y,
        n.z
    )));
    let from = Origin::Press { subtask: s.source };
    let test = |on| BitTest {
        on,
        bit: input.bit,
        from,
    };
    l.ops.push(Op::Test {
        on: false,
        bit: input.bit,
        to: off,
        from,
    });
    l.steps(-n * (travel / 4.0), step, &[test(false)], off, from);
    l.jump_fail(s.source);
    l.ops.push(Op::Mark(off));
    l.steps(n * travel, step, &[test(true)], pressed, from);
    l.jump_fail(s.source);
    l.ops.push(Op::Mark(pressed));
    let k = l.profile.wrist_stiffness_along(&n);
    let extra = (f.norm() - input.trip_force_n) / k;
    if extra >= 0.05 {
        l.steps(n * extra, step, &[], pressed, from);
    }
    Ok(Some(Press {
        direction: n,
        force_n: f.norm(),
        input,
    }))
}

fn no_input(s: &Subtask, d: &Vector3<f64>, what: &str) -> Diagnostic {
    Diagnostic::error(
        Code::TargetCannotSense,
        format!("no contact input along [{:.2}, {:.2}, {:.2}] for {what}", d.x, d.y, d.z),
    )
    .with_label(span(s.source), "this subtask")
    .with_note("the controller senses no force: a contact switch on an input bit stands for it")
    .with_help(format!("wire a contact switch along it and map it under `[[contact_inputs]]` (within {MATCH_DEG}°)"))
}

/// A termination the robot cannot test, and what can end the subtask instead.
fn unsupported(s: &Subtask, message: impl Into<String>, help: &str) -> Diagnostic {
    Diagnostic::error(Code::TargetCannotSense, message)
        .with_label(span(s.source), "this subtask's `until`")
        .with_help(help.to_string())
}

/// `after` on a contact input: the controller tests the bit on every step
/// from the move's start, so the subtask may end on the departure's knock.
fn tested_from_start(s: &Subtask, after_mm: f64) -> Diagnostic {
    let mut d = Diagnostic::error(
        Code::TargetCannotSense,
        format!("the contact input is tested from the move's start, not only after {after_mm} mm"),
    )
    .with_label(span(s.source), "this subtask's `until`")
    .with_note("the command file tests the bit on every step of the move")
    .with_help(
        "split the path into a subtask that ends by distance and one that waits for the contact",
    );
    d.severity = Severity::Warning;
    d
}

const END_OTHERWISE: &str =
    "end it by a distance, a target region it moves into, or a force along a contact input";

/// Presses for the compliance and turns the `until` into tests; `None`
/// when a diagnostic was recorded.
pub(super) fn tests_for(l: &mut Lowering<'_>, s: &Subtask) -> Option<Tests> {
    let press = comply(l, s).ok()?;
    // Errors only: a warning (`after` tested from the start) still lowers.
    let errors = |l: &Lowering<'_>| {
        l.diagnostics
            .iter()
            .filter(|d| d.severity == Severity::Error)
            .count()
    };
    let before = errors(l);
    let mut tests = Tests::default();
    let last_point = match &s.motion {
        Motion::To { point_mm, .. } => Some(*point_mm),
        Motion::Path { points_mm, .. } => points_mm.last().copied(),
        _ => None,
    };
    for (index, t) in s.until.iter().enumerate() {
        let from = Origin::Until {
            subtask: s.source,
            index,
        };
        match t {
            Termination::Force {
                direction: Some(d),
                comparison,
                threshold_n,
                after_mm,
            } => {
                if let Some(a) = after_mm {
                    l.diagnostics.push(tested_from_start(s, *a));
                }
                let candidates = l.profile.contact_inputs_along(d, MATCH_DEG.to_radians());
                if candidates.is_empty() {
                    l.diagnostics.push(no_input(s, d, "this force predicate"));
                    continue;
                }
                let above = matches!(comparison, Comparison::Above | Comparison::AtLeast);
                let steady = s.evidence.get("steady_max").copied().unwrap_or(0.0);
                // The switch must fire no later than the predicate (trip <=
                // threshold) and not in the steady state before it (trip >
                // steady maximum, §5.2); of those, the one farthest from the
                // steady state.
                let fits = |c: &&&ContactInput| {
                    c.trip_force_n <= *threshold_n && (!above || c.trip_force_n > steady)
                };
                let best = candidates
                    .iter()
                    .filter(fits)
                    .max_by(|a, b| a.trip_force_n.total_cmp(&b.trip_force_n))
                    .map(|c| (*c).clone());
                let Some(input) = best else {
                    let trips: Vec<String> = candidates
                        .iter()
                        .map(|c| format!("bit {} at {} N", c.bit, c.trip_force_n))
                        .collect();
                    l.diagnostics.push(
                        Diagnostic::error(
                            Code::ContactThreshold,
                            format!("no contact input trips above the steady-state {steady} N and at most {threshold_n} N ({})", trips.join(", ")),
                        )
                        .with_label(span(s.source), "this subtask's `until`")
                        .with_help("fit a switch that trips in that range and map it under `[[contact_inputs]]`, or re-derive the threshold"),
                    );
                    continue;
                };
                tests.bits.push(BitTest {
                    on: above,
                    bit: input.bit,
                    from,
                });
            }
            Termination::Force {
                direction: None, ..
            } => {
                l.diagnostics.push(unsupported(
                    s,
                    "a force magnitude cannot be tested with directional contact inputs",
                    "give the force predicate a direction (`force along [..]`)",
                ));
            }
            // A velocity lowers only as the loss of the pressed contact
            // (the compiler's rule): the press's input goes off, then a
            // follow-through.
            Termination::Velocity { .. } => match press.as_ref().filter(|_| s.is_contact_loss(t)) {
                Some(p) if p.input.trip_force_n < p.force_n => {
                    tests.bits.push(BitTest {
                        on: false,
                        bit: p.input.bit,
                        from,
                    });
                    tests.follow_through_mm =
                        Some(p.direction * l.profile.guarded.follow_through_mm);
                }
                Some(p) => l.diagnostics.push(unsupported(
                    s,
                    format!(
                        "input bit {} would not be on while pressing {:.1} N",
                        p.input.bit, p.force_n
                    ),
                    "press harder than the switch trips, or fit a more sensitive switch along it",
                )),
                None => l.diagnostics.push(unsupported(
                    s,
                    "a velocity predicate lowers only as a rising velocity along the direction the wrist presses into a contact",
                    END_OTHERWISE,
                )),
            },
            Termination::Distance {
                comparison: Comparison::Above | Comparison::AtLeast,
                threshold_mm,
            } => {
                tests.distance_mm = Some(*threshold_mm);
                tests.bound = Some(from);
            }
            Termination::Distance { .. } => {
                l.diagnostics.push(unsupported(
                    s,
                    "`distance <` cannot end a subtask: it holds from the start",
                    "write `distance >=` for how far the subtask moves",
                ));
            }
            Termination::Time {
                comparison: Comparison::Above | Comparison::AtLeast,
                threshold_s,
            } if matches!(s.motion, Motion::Hold) => {
                tests.time_s = Some(*threshold_s);
            }
            Termination::Time { .. } => {
                l.diagnostics.push(unsupported(
                    s,
                    "time ends only a subtask that holds still (`TI`)",
                    END_OTHERWISE,
                ));
            }
            Termination::Within {
                center_mm,
                radius_mm,
            } => {
                let ends_inside = last_point.is_some_and(|p| (p - center_mm).norm() <= *radius_mm)
                    && matches!(
                        s.motion,
                        Motion::To {
                            frame: phd_compiler::plan::PointFrame::World,
                            ..
                        } | Motion::Path {
                            frame: phd_compiler::plan::PointFrame::World,
                            ..
                        }
                    );
                if !ends_inside {
                    l.diagnostics.push(unsupported(
                        s,
                        "a target region lowers only when the motion ends inside it",
                        "move to a world point inside the region",
                    ));
                }
            }
        }
    }
    if matches!(s.motion, Motion::Hold) && tests.time_s.is_none() {
        l.diagnostics.push(unsupported(
            s,
            "holding still ends only by time on this robot",
            "end it with `until time >= ..`",
        ));
    }
    if errors(l) == before
        && matches!(s.motion, Motion::Along { .. })
        && tests.bits.is_empty()
        && tests.distance_mm.is_none()
    {
        l.diagnostics.push(unsupported(
            s,
            "`move along` needs a distance or a contact to end",
            "add `distance >= ..` or a force along a contact input to its `until`",
        ));
    }
    if errors(l) > before {
        return None;
    }
    Some(tests)
}
