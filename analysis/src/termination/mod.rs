//! Termination conditions of a subtask (thesis Chapter 5, Appendix V): how
//! the robot knows that a subtask is over. Type 1: a sensed change (a force
//! or velocity component crossing a threshold), found by the detectability
//! criterion (eq. 5.1) within a termination region that respects causality
//! (§5.3, eq. AV.1–AV.9). Type 2, when no signal qualifies: a distance
//! along the motion, from the demonstrations' end positions.
//!
//! The lead calls [`learn_termination`] per subtask with every
//! demonstration's samples and that subtask's range, and turns the result
//! into AST nodes with [`until_clause`] and [`evidence_entries`].

pub mod arm_fit;
pub mod causality;
pub mod clause;
pub mod detectability;
pub mod signals;
pub mod target;

use nalgebra::{Matrix3, Vector3};
use phd_compiler::syntax::ast::Signal;
use phd_compiler::syntax::build::BuildError;
use std::fmt;
use std::ops::Range;

use crate::contact::GravityLoad;
pub use causality::{HumanComplianceFit, RegionOptions, StiffnessModel, TerminationRegion};
pub use clause::{evidence_entries, until_clause};
pub use detectability::{Candidate, Detectability, Extremes};
use signals::Signals;

/// One demonstration's view of one subtask.
#[derive(Debug, Clone)]
pub struct SubtaskSamples<'a> {
    pub demo: &'a str,
    /// The whole demonstration.
    pub samples: &'a [phd_demo::Sample],
    /// This subtask within `samples`; samples after `range.end` belong to
    /// the next subtask (the termination region reaches into them).
    pub range: Range<usize>,
}

/// Parameters of the termination analysis.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TerminationOptions {
    /// Weight of the tool on the force sensor, removed from every sample.
    pub gravity: GravityLoad,
    /// Backward window of the velocity estimate, s.
    pub velocity_window_s: f64,
    /// δd_tr (§5.3): the termination region starts this far before the
    /// segment end, mm. The approach over it is what pins v_ref in the
    /// human model: from n samples over δd_tr with position noise σ_n the
    /// speed is known to about σ_n √(12/n) / δd_tr, 30 % at 5 mm (five
    /// samples at 40 mm/s and 37 Hz), 10 % at 10 mm. With 5 mm the model
    /// also explained the first samples of the next subtask on the corner
    /// task, and a distance-ended subtask took the next push for its end.
    pub lead_in_mm: f64,
    /// Below this speed the part is at rest, mm/s (§4.4: 5 mm/s).
    pub rest_speed_mm_per_s: f64,
    /// Noise of the force sensor (σ), N.
    pub force_noise_n: f64,
    /// Noise of the position measurement (σ_n), mm; thesis §4.4: 1.0 mm.
    pub position_noise_mm: f64,
    /// The termination region ends at most this long after the segment end, s.
    pub max_after_end_s: f64,
    /// … and at least this long after it, s (the demonstrator's shortest
    /// response time; 0 lets the human model alone decide).
    pub min_after_end_s: f64,
    /// The direction of motion at the end of the subtask is the net motion
    /// over this last distance, mm.
    pub motion_direction_mm: f64,
    /// The human model of the termination region (see [`causality`]).
    pub stiffness_model: StiffnessModel,
    /// The human arm's stiffness lies in this range, N/mm (the isotropic
    /// model, [`arm_fit`]). Measured hand stiffness is 0.1–1 N/mm relaxed
    /// (Mussa-Ivaldi, Hogan & Bizzi 1985, J. Neurosci. 5(10)) and a few
    /// times that with co-contraction.
    pub arm_stiffness_n_per_mm: [f64; 2],
    /// Add the force along the direction of motion at the end of the
    /// subtask to the frame's axes as a candidate.
    pub motion_candidate: bool,
    /// A type 1 condition needs at least this detectability (eq. 5.1);
    /// below it a distance (type 2) ends the subtask. The thesis takes any
    /// positive value, with sensors whose noise was small beside the
    /// transitions; here a gap of a few percent of the signal's range is
    /// the noise's peaks, which the robot need not reproduce.
    pub min_detectability: f64,
    /// … and a force transition must exceed the steady state by this many
    /// standard deviations of the sensor's noise (`force_noise_n`).
    pub min_gap_sigmas: f64,
}

impl Default for TerminationOptions {
    fn default() -> Self {
        TerminationOptions {
            gravity: GravityLoad::NONE,
            velocity_window_s: 0.25,
            lead_in_mm: 10.0,
            rest_speed_mm_per_s: 5.0,
            force_noise_n: 0.2,
            position_noise_mm: 1.0,
            max_after_end_s: 1.5,
            min_after_end_s: 0.0,
            motion_direction_mm: 20.0,
            stiffness_model: StiffnessModel::Isotropic,
            arm_stiffness_n_per_mm: [0.1, 3.0],
            motion_candidate: true,
            min_detectability: 0.1,
            min_gap_sigmas: 2.0,
        }
    }
}

/// A learned termination condition.
#[derive(Debug, Clone, PartialEq)]
pub enum Termination {
    /// Type 1: the component of `signal` along `direction_world` reaches
    /// `threshold` (N or mm/s), halfway between `steady_max` and
    /// `transition_min` ([`reachable_threshold`]). `rising` is false when
    /// `direction_world` is a frame axis negated (that axis's component
    /// falls below −threshold). `steady_max` and `transition_min` are
    /// along `direction_world`, in the threshold's unit.
    Condition {
        signal: Signal,
        direction_world: Vector3<f64>,
        rising: bool,
        threshold: f64,
        detectability: f64,
        steady_max: f64,
        transition_min: f64,
    },
    /// Type 2: the part has moved `distance_mm` along `direction_world`
    /// from where the subtask started; the demonstrations' distances spread
    /// over `end_spread_mm`.
    Distance {
        direction_world: Vector3<f64>,
        distance_mm: f64,
        end_spread_mm: f64,
    },
}

/// Why no termination could be learned.
#[derive(Debug, Clone, PartialEq)]
pub enum TerminationError {
    NoDemonstrations,
    /// The subtask range of a demonstration is empty or outside its samples.
    BadRange {
        demo: String,
        range: Range<usize>,
        samples: usize,
    },
    /// No candidate is valid and the part does not move, so no distance.
    NoMotion,
    /// A type 1 condition whose threshold (rounded down) and steady-state
    /// maximum (rounded up) meet at the printed resolution: no script of
    /// it keeps the threshold above the steady part.
    NotSeparable {
        signal: Signal,
        threshold: f64,
        steady_max: f64,
    },
    /// A number of the clause the builder refuses (not finite, a zero
    /// direction).
    Number(BuildError),
}

impl From<BuildError> for TerminationError {
    fn from(e: BuildError) -> Self {
        TerminationError::Number(e)
    }
}

impl fmt::Display for TerminationError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            TerminationError::NoDemonstrations => write!(f, "no demonstrations of the subtask"),
            TerminationError::BadRange {
                demo,
                range,
                samples,
            } => write!(
                f,
                "{demo}: subtask samples {}..{} are empty or outside its {samples} samples",
                range.start, range.end
            ),
            TerminationError::NoMotion => write!(
                f,
                "no signal ends the subtask and the part does not move: no distance target"
            ),
            TerminationError::NotSeparable {
                signal,
                threshold,
                steady_max,
            } => write!(
                f,
                "the {} threshold {threshold} and the steady-state maximum {steady_max} meet when printed",
                match signal {
                    Signal::Force => "force",
                    Signal::Velocity => "velocity",
                }
            ),
            TerminationError::Number(e) => e.fmt(f),
        }
    }
}

impl std::error::Error for TerminationError {}

/// Everything the analysis measured, for reports and tests.
#[derive(Debug, Clone, PartialEq)]
pub struct TerminationAnalysis {
    pub termination: Termination,
    /// Every candidate with eq. 5.1 over the demonstrations, best first.
    pub candidates: Vec<(Candidate, Detectability)>,
    /// The termination region of each demonstration (indices into its
    /// samples), in the order given.
    pub regions: Vec<TerminationRegion>,
    /// The direction of motion at the end of the subtask, when it moves.
    pub motion_end: Option<Vector3<f64>>,
}

/// The termination condition of one subtask over its demonstrations.
/// `frame` has the subtask frame's x, y, z (world coordinates) as columns;
/// the identity for free motion.
pub fn learn_termination(
    subtask: &[SubtaskSamples<'_>],
    frame: &Matrix3<f64>,
    opts: &TerminationOptions,
) -> Result<Termination, TerminationError> {
    learn_termination_reaching(subtask, frame, opts, &|_| f64::INFINITY)
}

/// [`learn_termination`] for a robot whose planned motion reaches at most
/// `robot_mm_s(d)` along the unit direction `d`: a velocity condition it
/// cannot reach is passed over for the next candidate.
pub fn learn_termination_reaching(
    subtask: &[SubtaskSamples<'_>],
    frame: &Matrix3<f64>,
    opts: &TerminationOptions,
    robot_mm_s: &dyn Fn(&Vector3<f64>) -> f64,
) -> Result<Termination, TerminationError> {
    analyze_termination_reaching(subtask, frame, opts, robot_mm_s).map(|a| a.termination)
}

/// [`learn_termination`] with the measurements behind it.
pub fn analyze_termination(
    subtask: &[SubtaskSamples<'_>],
    frame: &Matrix3<f64>,
    opts: &TerminationOptions,
) -> Result<TerminationAnalysis, TerminationError> {
    analyze_termination_reaching(subtask, frame, opts, &|_| f64::INFINITY)
}

/// The robot must be able to exceed a velocity threshold by this factor:
/// a compliant arm lags its reference, and the estimate is filtered.
const VELOCITY_REACH: f64 = 1.25;

/// Whether the robot's motion can make candidate `c` reach `threshold`.
fn reaches(c: &Candidate, threshold: f64, robot_mm_s: &dyn Fn(&Vector3<f64>) -> f64) -> bool {
    c.signal != Signal::Velocity
        || threshold <= 0.0
        || robot_mm_s(&c.direction_world) >= VELOCITY_REACH * threshold
}

/// [`analyze_termination`] for a robot bounded as in
/// [`learn_termination_reaching`].
pub fn analyze_termination_reaching(
    subtask: &[SubtaskSamples<'_>],
    frame: &Matrix3<f64>,
    opts: &TerminationOptions,
    robot_mm_s: &dyn Fn(&Vector3<f64>) -> f64,
) -> Result<TerminationAnalysis, TerminationError> {
    if subtask.is_empty() {
        return Err(TerminationError::NoDemonstrations);
    }
    for s in subtask {
        if s.range.is_empty() || s.range.end > s.samples.len() {
            return Err(TerminationError::BadRange {
                demo: s.demo.to_string(),
                range: s.range.clone(),
                samples: s.samples.len(),
            });
        }
    }
    let signals: Vec<Signals> = subtask
        .iter()
        .map(|s| Signals::of(s.samples, &opts.gravity, opts.velocity_window_s))
        .collect();
    let region_opts = RegionOptions {
        lead_in_mm: opts.lead_in_mm,
        force_noise_n: opts.force_noise_n,
        position_noise_mm: opts.position_noise_mm,
        max_after_end_s: opts.max_after_end_s,
        min_after_end_s: opts.min_after_end_s,
        stiffness: opts.stiffness_model,
        arm_stiffness_n_per_mm: opts.arm_stiffness_n_per_mm,
    };
    let regions: Vec<TerminationRegion> = subtask
        .iter()
        .zip(&signals)
        .map(|(s, sig)| {
            // A gripper event is an action of its own (App. II starts a
            // segment at each): the force after the part is let go says
            // nothing of this subtask, so the region stops before it.
            let held = s.samples[s.range.end - 1].grip_closed;
            let stop = s.range.end
                + s.samples[s.range.end..]
                    .iter()
                    .position(|x| x.grip_closed != held)
                    .unwrap_or(s.samples.len() - s.range.end);
            // A rest within δd_tr of the end (a pause) is a change of
            // action (§5.3: constant K and v_ref): the region starts after
            // the last one. At rest as the segmentation has it (§4.4).
            let moving_from = (s.range.start..s.range.end - 1)
                .rev()
                .find(|&k| {
                    sig.velocity_mm_per_s[k].is_some_and(|v| v.norm() < opts.rest_speed_mm_per_s)
                })
                .map_or(s.range.start, |k| k + 1);
            causality::termination_region(
                &sig.position_mm[..stop],
                &sig.force_n[..stop],
                &sig.t_s[..stop],
                moving_from..s.range.end,
                &region_opts,
            )
        })
        .collect();
    let motion_end = motion_at_end(subtask, &signals, opts.motion_direction_mm);
    let mut candidates: Vec<(Candidate, Detectability)> =
        detectability::candidates(frame, motion_end, opts.motion_candidate)
            .into_iter()
            .filter_map(|c| {
                let per_demo: Option<Vec<Extremes>> = subtask
                    .iter()
                    .zip(&signals)
                    .zip(&regions)
                    .map(|((s, sig), r)| {
                        let values: Vec<Option<f64>> =
                            (0..r.end).map(|k| c.value(sig, k)).collect();
                        detectability::extremes(&values, s.range.start..r.start, r.start..r.end)
                    })
                    .collect();
                Some((c, detectability::detectability(&per_demo?)?))
            })
            .collect();
    candidates.sort_by(|a, b| b.1.value.total_cmp(&a.1.value));
    // Only the most detectable candidate the robot can reach is tried: the
    // less detectable after it come closer to their steady state still.
    let termination = match candidates
        .iter()
        .find(|(c, d)| reaches(c, reachable_threshold(d), robot_mm_s))
    {
        Some((c, d)) if crossed(c.signal, d, opts) => Termination::Condition {
            signal: c.signal,
            direction_world: c.direction_world,
            rising: c.rising,
            threshold: reachable_threshold(d),
            detectability: d.value,
            steady_max: d.steady_max,
            transition_min: d.transition_min,
        },
        _ => {
            let demos: Vec<(&Signals, Range<usize>)> = signals
                .iter()
                .zip(subtask)
                .map(|(sig, s)| (sig, s.range.clone()))
                .collect();
            let t = target::distance_target(&demos, opts.velocity_window_s)
                .ok_or(TerminationError::NoMotion)?;
            Termination::Distance {
                direction_world: t.direction_world,
                distance_mm: t.distance_mm,
                end_spread_mm: t.end_spread_mm,
            }
        }
    };
    Ok(TerminationAnalysis {
        termination,
        candidates,
        regions,
        motion_end,
    })
}

/// Where in each demonstration the robot's `until` for `t` would first
/// hold: the sample (an index into its `samples`) from the subtask's start
/// where the condition's signal reaches its threshold, or (type 2) the part
/// is `distance_mm` from where the subtask started, as the runtime measures
/// both. A demonstration that never gets there gives its subtask's end.
/// The robot leaves the state there, not where the segmentation ended it,
/// so what follows is best compared from these points.
pub fn crossings(
    subtask: &[SubtaskSamples<'_>],
    t: &Termination,
    opts: &TerminationOptions,
) -> Vec<usize> {
    subtask
        .iter()
        .map(|s| {
            let sig = Signals::of(s.samples, &opts.gravity, opts.velocity_window_s);
            let start = sig.position_mm[s.range.start];
            let holds = |k: usize| match t {
                Termination::Condition {
                    signal,
                    direction_world,
                    rising,
                    threshold,
                    ..
                } => {
                    let c = Candidate {
                        signal: *signal,
                        direction_world: *direction_world,
                        rising: *rising,
                    };
                    c.value(&sig, k).is_some_and(|v| v >= *threshold)
                }
                Termination::Distance { distance_mm, .. } => {
                    (sig.position_mm[k] - start).norm() >= *distance_mm
                }
            };
            (s.range.start..s.samples.len())
                .find(|&k| holds(k))
                .unwrap_or(s.range.end)
        })
        .collect()
}

/// The threshold of a type 1 condition: halfway between the steady
/// state's maximum and the smallest transition maximum. The thesis takes
/// min C_tr,max itself (§5.2), the peak of each demonstration's transition,
/// noise included; a robot whose signal settles at the transition's level
/// without that peak (a contact lost: the force eases to zero, the sensor's
/// noise reached +0.18 N) never reaches it. Halfway lies strictly between
/// the two on the side the signal moves to, so the robot crosses it as
/// every demonstration did.
pub fn reachable_threshold(d: &Detectability) -> f64 {
    0.5 * (d.steady_max + d.transition_min)
}

/// Whether the demonstrations cross a candidate clearly enough for a type
/// 1 condition (§5.2–5.3): detectable enough, a transition above the
/// signal's noise, and a threshold that stays above the steady state when
/// printed.
fn crossed(signal: Signal, d: &Detectability, opts: &TerminationOptions) -> bool {
    // The velocity estimate's noise depends on its filter; its candidates
    // keep the detectability test alone.
    let sigma = match signal {
        Signal::Force => opts.force_noise_n,
        Signal::Velocity => 0.0,
    };
    d.value >= opts.min_detectability
        && d.transition_min - d.steady_max >= opts.min_gap_sigmas * sigma
        && clause::separable(signal, reachable_threshold(d), d.steady_max)
}

/// The direction of motion at the end of the subtask: per demonstration the
/// net motion over its last `distance_mm`, averaged as unit vectors.
fn motion_at_end(
    subtask: &[SubtaskSamples<'_>],
    signals: &[Signals],
    distance_mm: f64,
) -> Option<Vector3<f64>> {
    subtask
        .iter()
        .zip(signals)
        .filter_map(|(s, sig)| {
            let end = sig.position_mm[s.range.end - 1];
            let from = s
                .range
                .clone()
                .rev()
                .find(|&k| (sig.position_mm[k] - end).norm() >= distance_mm)?;
            (end - sig.position_mm[from]).try_normalize(1e-9)
        })
        .sum::<Vector3<f64>>()
        .try_normalize(1e-9)
}
