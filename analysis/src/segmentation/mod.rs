//! Segmentation of demonstrations into subtasks at contact-state
//! transitions (thesis Chapter 4): the task between the gripper's closing
//! and opening, free motion and contact from the force magnitude after
//! gravity removal with bounces merged (§4.4), each contact run cut by the
//! loop of Fig. 4.2 (v̂ or f̂_c constant, the sticking test 4.1–4.3 at rest),
//! the cuts moved back to where the state really ended (boundary.rs: the
//! first sample of a new contact, touch.rs, or where a part slowed into a
//! distance came to rest, braking.rs), and a
//! secondary segmentation (§4.3) so that every demonstration has the same
//! sequence of subtasks, or an error naming where two of them part.
//!
//! Transitions the data cannot show (§4.2.2: f̂_c or v̂ constant across
//! them in every demonstration) are not cut; the thesis shows they need no
//! cut, since no new information is acquired.

pub mod boundary;
pub mod braking;
pub mod contact_runs;
pub mod primary;
pub mod secondary;
pub mod touch;

use std::fmt;

use nalgebra::Vector3;
use phd_demo::Demonstration;

use crate::contact::configuration::{test_demo, ConfigurationOptions};
use crate::contact::forces::{friction_coefficient_max, preprocess, ContactSample, ForceOptions};
use crate::contact::GravityLoad;

use boundary::RefineParams;
use contact_runs::ContactThresholds;
use primary::LoopThresholds;

/// Thresholds of the segmentation, with the thesis's values (§4.4) where it
/// gives them.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SegmentationOptions {
    /// The tool's weight on the force sensor (from the demonstration's
    /// `tool_mass_kg` and `gravity_m_per_s2` metadata).
    pub gravity: GravityLoad,
    /// Width of the velocity fit, s. Shorter than the contact analysis's
    /// window: a stop of 0.2 s must read as a stop (|v| < 5 mm/s) for the
    /// sticking test; at 37 Hz and 0.8 mm noise 0.5 s gives ~2 mm/s of
    /// speed noise and v̂ good to ~3° at 25 mm/s.
    pub velocity_window_s: f64,
    /// |v| below which the part is at rest, mm/s (§4.4: 5 mm/s).
    pub rest_speed_mm_per_s: f64,
    /// |f| above which the part is in contact, N: the noise level of the
    /// force measurement (§4.2: "when the force magnitude exceeds the level
    /// of noise"); 0.15 N per axis reaches 1 N about once in 10¹⁰ samples.
    pub contact_force_n: f64,
    /// |f| above which a sample next to a contact belongs to it, N.
    pub contact_onset_force_n: f64,
    /// Bounces within this period are one transition (§4.4: 0.3 s).
    pub bounce_s: f64,
    /// Shorter contacts between free motions are grazes, not subtasks, s.
    pub min_contact_s: f64,
    /// Mean β below which f̂_c is constant (eq. 3.8; §4.4: 5°), rad.
    pub mean_angle_threshold_rad: f64,
    /// Position noise σ_n of the line test, mm (§4.4: 1.0 mm).
    pub position_noise_sigma_mm: f64,
    /// μ_max of the sticking test (eq. 4.3); `None` measures it: the
    /// largest over demonstrations of each one's 90th percentile of μ
    /// (eq. 3.7) in contact. The thesis takes "the maximum coefficient
    /// measured"; the percentile keeps single noisy samples out, and a
    /// median would fail the human who stops with the push still at the
    /// edge of the friction cone.
    pub mu_max: Option<f64>,
    /// Below this force f̂_c is noise, N.
    pub min_constraint_force_n: f64,
    /// Subtasks shorter than this inside a contact are merged into their
    /// neighbour, s: the loop's tests need some samples to decide, and a
    /// few samples of settling into a new contact are not a subtask.
    pub min_subtask_s: f64,
    /// How far before the loop's cut the force change may lie, s.
    pub refine_window_s: f64,
    /// A stop before the loop's cut is the transition when the motion turns
    /// by more than this across it, rad.
    pub turn_angle_rad: f64,
    /// An extra subtask shorter than this that some demonstrations show and
    /// the others do not is merged into its neighbour (a part rolling over
    /// an edge between two states), s; a longer one is an error.
    pub max_transitional_s: f64,
    /// Largest angle between the directions of corresponding subtasks of
    /// two demonstrations, rad: beyond it they are different states.
    pub correspondence_angle_rad: f64,
}

impl Default for SegmentationOptions {
    fn default() -> Self {
        SegmentationOptions {
            gravity: GravityLoad::NONE,
            velocity_window_s: 0.5,
            rest_speed_mm_per_s: 5.0,
            contact_force_n: 1.0,
            contact_onset_force_n: 0.5,
            bounce_s: 0.3,
            min_contact_s: 0.15,
            mean_angle_threshold_rad: 5f64.to_radians(),
            position_noise_sigma_mm: 1.0,
            mu_max: None,
            min_constraint_force_n: 1.0,
            min_subtask_s: 0.3,
            refine_window_s: 2.0,
            turn_angle_rad: 30f64.to_radians(),
            max_transitional_s: 1.0,
            correspondence_angle_rad: 30f64.to_radians(),
        }
    }
}

/// One subtask of one demonstration.
#[derive(Debug, Clone, PartialEq)]
pub struct Segment {
    /// First sample (index into the demonstration's samples).
    pub start: usize,
    /// One past the last sample.
    pub end: usize,
    /// In contact with the workpiece (false: free motion, Chapter 2).
    pub contact: bool,
    /// f̄_c: mean constraint-force direction of the moving loaded samples,
    /// world frame (eq. 3.8); `None` in free motion.
    pub force_direction: Option<Vector3<f64>>,
    /// v̄: direction of the least-squares line through the positions,
    /// oriented start → end; `None` when the part barely moves.
    pub motion_direction: Option<Vector3<f64>>,
    /// f̂_c is constant (mean β below the threshold).
    pub force_constant: bool,
    /// The positions lie on a straight line (App. II test).
    pub motion_straight: bool,
}

impl Segment {
    /// A short description for messages.
    pub fn describe(&self) -> String {
        let v = |d: &Vector3<f64>| format!("({:.2}, {:.2}, {:.2})", d.x, d.y, d.z);
        if !self.contact {
            return "free motion".into();
        }
        let mut parts = vec!["contact".to_string()];
        if let (true, Some(f)) = (self.force_constant, &self.force_direction) {
            parts.push(format!("constant f̂_c {}", v(f)));
        }
        if let (true, Some(m)) = (self.motion_straight, &self.motion_direction) {
            parts.push(format!("straight v̂ {}", v(m)));
        }
        if parts.len() == 1 {
            if let Some(f) = &self.force_direction {
                parts.push(format!("mean f̂_c {}", v(f)));
            }
        }
        parts.join(", ")
    }
}

/// Every demonstration cut into corresponding subtasks.
#[derive(Debug, Clone, PartialEq)]
pub struct Segmentation {
    /// Demonstration names, in input order.
    pub demos: Vec<String>,
    /// `segments[d][k]`: subtask k of demonstration d; the same number of
    /// subtasks for every demonstration, in corresponding order.
    pub segments: Vec<Vec<Segment>>,
}

/// Why the demonstrations cannot be segmented into corresponding subtasks.
#[derive(Debug, Clone, PartialEq)]
pub enum SegmentationError {
    NoDemonstrations,
    /// A demonstration without samples in its task span.
    Empty {
        demo: String,
    },
    /// Two demonstrations do not show the same sequence of contact states
    /// (thesis assumption 6): they part at subtask `index` (0-based).
    Disagree {
        reference: String,
        demo: String,
        index: usize,
        reference_state: String,
        demo_state: String,
    },
}

impl fmt::Display for SegmentationError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            SegmentationError::NoDemonstrations => write!(f, "no demonstrations to segment"),
            SegmentationError::Empty { demo } => {
                write!(f, "demonstration {demo} has no samples to segment")
            }
            SegmentationError::Disagree {
                reference,
                demo,
                index,
                reference_state,
                demo_state,
            } => write!(
                f,
                "demonstrations {reference} and {demo} part at contact state {} (subtask {index}): \
                 {reference} has {reference_state}, {demo} has {demo_state}; the thesis needs the \
                 same sequence of contact states in every demonstration (assumption 6)",
                index + 1
            ),
        }
    }
}

impl std::error::Error for SegmentationError {}

/// One demonstration, pre-processed over its task span.
pub(crate) struct Prepared {
    pub name: String,
    /// Index of `samples[0]` in the demonstration.
    pub offset: usize,
    pub samples: Vec<ContactSample>,
    pub contact: Vec<bool>,
}

/// Segments every demonstration into corresponding subtasks.
pub fn segment(
    demos: &[Demonstration],
    opts: &SegmentationOptions,
) -> Result<Segmentation, SegmentationError> {
    if demos.is_empty() {
        return Err(SegmentationError::NoDemonstrations);
    }
    let prepared = demos
        .iter()
        .map(|d| prepare(d, opts))
        .collect::<Result<Vec<_>, _>>()?;
    let mu_max = opts
        .mu_max
        .unwrap_or_else(|| measured_mu_max(&prepared, opts));
    let th = LoopThresholds {
        mean_angle_rad: opts.mean_angle_threshold_rad,
        position_noise_sigma_mm: opts.position_noise_sigma_mm,
        mu_max,
        min_constraint_force_n: opts.min_constraint_force_n,
        lookahead_samples: 10,
    };
    let mut bounds: Vec<Vec<(usize, usize, bool)>> =
        prepared.iter().map(|p| preliminary(p, &th, opts)).collect();
    secondary::correspond(&prepared, &mut bounds, &th, opts)?;
    let segments = prepared
        .iter()
        .zip(&bounds)
        .map(|(p, b)| {
            b.iter()
                .map(|&(s, e, c)| describe(p, s, e, c, opts))
                .collect()
        })
        .collect();
    Ok(Segmentation {
        demos: demos.iter().map(|d| d.name.clone()).collect(),
        segments,
    })
}

fn prepare(
    demo: &Demonstration,
    opts: &SegmentationOptions,
) -> Result<Prepared, SegmentationError> {
    let (a, b) = contact_runs::task_span(&demo.samples);
    if a >= b {
        return Err(SegmentationError::Empty {
            demo: demo.name.clone(),
        });
    }
    let force_opts = ForceOptions {
        velocity_window_s: opts.velocity_window_s,
        min_speed_mm_per_s: opts.rest_speed_mm_per_s,
        min_constraint_force_n: opts.min_constraint_force_n,
    };
    let samples = preprocess(&demo.samples[a..b], &opts.gravity, &force_opts);
    let forces: Vec<Vector3<f64>> = samples.iter().map(|s| s.force_n).collect();
    let times: Vec<f64> = samples.iter().map(|s| s.t_s).collect();
    let contact = contact_runs::contact_mask(
        &forces,
        &times,
        &ContactThresholds {
            contact_force_n: opts.contact_force_n,
            onset_force_n: opts.contact_onset_force_n,
            bounce_s: opts.bounce_s,
            min_contact_s: opts.min_contact_s,
        },
    );
    Ok(Prepared {
        name: demo.name.clone(),
        offset: a,
        samples,
        contact,
    })
}

/// μ_max (eq. 4.3) from the contact samples of every demonstration.
fn measured_mu_max(prepared: &[Prepared], opts: &SegmentationOptions) -> f64 {
    let in_contact: Vec<Vec<ContactSample>> = prepared
        .iter()
        .map(|p| {
            p.samples
                .iter()
                .zip(&p.contact)
                .filter(|(_, &c)| c)
                .map(|(s, _)| *s)
                .collect()
        })
        .collect();
    let views: Vec<&[ContactSample]> = in_contact.iter().map(Vec::as_slice).collect();
    // No moving contact: no stop is tested against a friction cone.
    friction_coefficient_max(&views, 0.9, opts.min_constraint_force_n).unwrap_or(1.0)
}

/// Samples in `seconds` at the demonstration's mean sampling period.
pub(crate) fn samples_in(p: &Prepared, seconds: f64) -> usize {
    let n = p.samples.len();
    if n < 2 {
        return 1;
    }
    let period = (p.samples[n - 1].t_s - p.samples[0].t_s) / (n - 1) as f64;
    if period <= 0.0 {
        return 1;
    }
    ((seconds / period).round() as usize).max(1)
}

/// The shortest time a demonstrator takes to react to a touch, s: for that
/// long the hand presses on into what it met (§5.3; simple reaction times
/// to touch are 0.1–0.2 s).
const REACTION_S: f64 = 0.1;
/// The old state's force trend before a touch that its fit uses, s: short
/// enough for a swinging push (Fig. 3.13, periods of a second) to bend it
/// little.
const TOUCH_TREND_S: f64 = 0.15;

/// The longest a demonstrator takes to slow into a stop at a distance it
/// knows, s.
const MAX_BRAKING_S: f64 = 0.5;

/// The preliminary segmentation (§4.2.1) of one demonstration, as
/// `(start, end, contact)` in task-span indices.
fn preliminary(
    p: &Prepared,
    th: &LoopThresholds,
    opts: &SegmentationOptions,
) -> Vec<(usize, usize, bool)> {
    let min_len = samples_in(p, opts.min_subtask_s);
    let refine = RefineParams {
        window_samples: samples_in(p, opts.refine_window_s),
        half_width: 3,
        min_change_n: 1.0,
        steady_samples: 15,
        stop_speed_mm_per_s: 2.0 * opts.rest_speed_mm_per_s,
        turn_angle_rad: opts.turn_angle_rad,
        min_travel_mm: 3.0 * opts.position_noise_sigma_mm,
        touch: touch::TouchSearch {
            before_samples: samples_in(p, TOUCH_TREND_S),
            reaction_samples: samples_in(p, REACTION_S),
            min_rise_n: 1.0,
        },
        touch_back_samples: 4,
        max_braking_samples: samples_in(p, MAX_BRAKING_S),
    };
    let mut out = Vec::new();
    for (s, e, contact) in contact_runs::runs(&p.contact) {
        if !contact {
            out.push((s, e, false));
            continue;
        }
        let mut cuts = vec![s];
        cuts.extend(primary::preliminary_cuts(&p.samples, s, e, th));
        cuts.push(e);
        for i in 1..cuts.len() - 1 {
            let refined = boundary::refine(
                &p.samples,
                cuts[i - 1],
                cuts[i],
                cuts[i + 1],
                min_len,
                &refine,
            );
            cuts[i] = refined.max(cuts[i - 1] + 1);
        }
        merge_short(&mut cuts, min_len);
        out.extend(cuts.windows(2).map(|w| (w[0], w[1], true)));
    }
    out
}

/// Removes subtasks shorter than `min_len` from the cuts of one contact run:
/// the first into the next, any other into the one before.
fn merge_short(cuts: &mut Vec<usize>, min_len: usize) {
    loop {
        let short = (0..cuts.len() - 1).find(|&i| cuts[i + 1] - cuts[i] < min_len);
        match short {
            Some(i) if cuts.len() > 2 => {
                let remove = if i == 0 { 1 } else { i };
                cuts.remove(remove);
            }
            _ => return,
        }
    }
}

/// The [`Segment`] for `start..end` of a prepared demonstration.
pub(crate) fn describe(
    p: &Prepared,
    start: usize,
    end: usize,
    contact: bool,
    opts: &SegmentationOptions,
) -> Segment {
    let test = test_demo(
        &p.samples[start..end],
        &ConfigurationOptions {
            mean_angle_threshold_rad: opts.mean_angle_threshold_rad,
            position_noise_sigma_mm: opts.position_noise_sigma_mm,
            min_constraint_force_n: opts.min_constraint_force_n,
            contact_fraction: 0.5,
        },
    );
    let travel = match (p.samples.get(start), p.samples.get(end.saturating_sub(1))) {
        (Some(a), Some(b)) => (b.position_mm - a.position_mm).norm(),
        _ => 0.0,
    };
    Segment {
        start: start + p.offset,
        end: end + p.offset,
        contact,
        force_direction: if contact {
            test.mean_force_direction
        } else {
            None
        },
        motion_direction: (travel > 3.0 * opts.position_noise_sigma_mm)
            .then_some(test.line_direction),
        force_constant: contact && test.force_constant,
        motion_straight: test.motion_straight,
    }
}
