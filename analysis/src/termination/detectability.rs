//! Type 1 termination conditions (thesis §5.2): the candidate signals C(t)
//! (a component of the force or the velocity along a frame axis, either
//! sign), their maxima in the steady part and in the termination region of
//! every demonstration, and the detectability criterion of eq. 5.1.

use nalgebra::{Matrix3, Vector3};
use phd_compiler::syntax::ast::Signal;
use std::ops::Range;

use super::signals::Signals;

/// One potential termination condition: C(t) = (signal · direction)(t); it
/// ends the subtask when it rises above a threshold. The falling sense of a
/// frame axis is the rising sense of its negation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Candidate {
    pub signal: Signal,
    /// Unit direction, world frame.
    pub direction_world: Vector3<f64>,
    /// `direction_world` is the frame axis itself (C rises), not its
    /// negation (the axis component falls).
    pub rising: bool,
}

/// Velocity axes closer than this to the direction of motion are not
/// candidates (cos 30°).
const ALONG_MOTION_COS: f64 = 0.866;

/// The candidates for a subtask frame (columns: its x, y, z in the world):
/// force and velocity along each axis, both senses, and force along the
/// direction of motion at the end of the subtask when `add_motion`. As
/// §5.2 lists them, velocity counts only across the motion (a new contact
/// shows as motion out of the plane or off the line, or as force along the
/// motion); the speed along it changes with the human's pace.
pub fn candidates(
    frame: &Matrix3<f64>,
    motion_end: Option<Vector3<f64>>,
    add_motion: bool,
) -> Vec<Candidate> {
    let motion = motion_end.and_then(|m| m.try_normalize(1e-9));
    let mut axes: Vec<Vector3<f64>> = (0..3)
        .filter_map(|i| frame.column(i).into_owned().try_normalize(1e-9))
        .collect();
    if let Some(m) = motion.filter(|_| add_motion) {
        // Along a frame axis already (two constraints: x is the motion).
        if axes.iter().all(|a| a.dot(&m).abs() < 0.999) {
            axes.push(m);
        }
    }
    let across = |a: &Vector3<f64>| motion.is_none_or(|m| a.dot(&m).abs() < ALONG_MOTION_COS);
    let mut out = Vec::new();
    for signal in [Signal::Force, Signal::Velocity] {
        for a in axes.iter().filter(|a| signal == Signal::Force || across(a)) {
            for rising in [true, false] {
                out.push(Candidate {
                    signal,
                    direction_world: if rising { *a } else { -*a },
                    rising,
                });
            }
        }
    }
    out
}

impl Candidate {
    /// C at sample `k`; `None` where the velocity is not yet estimated.
    pub fn value(&self, s: &Signals, k: usize) -> Option<f64> {
        match self.signal {
            Signal::Force => Some(s.force_n[k].dot(&self.direction_world)),
            Signal::Velocity => s.velocity_mm_per_s[k].map(|v| v.dot(&self.direction_world)),
        }
    }
}

/// C_st,max, C_tr,max and C_range of one demonstration (§5.2, Fig. 5.2).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Extremes {
    /// Largest value in the steady part (the subtask before its
    /// termination region).
    pub steady_max: f64,
    /// Largest value within the termination region.
    pub transition_max: f64,
    /// max − min over the steady part and the region together.
    pub range: f64,
}

/// The extremes of the values `c` (one per sample, `None` where the signal
/// is undefined), steady part `steady`, termination region `transition`.
/// `None` when either part has no defined value.
pub fn extremes(
    c: &[Option<f64>],
    steady: Range<usize>,
    transition: Range<usize>,
) -> Option<Extremes> {
    let max_of = |r: Range<usize>| {
        c.get(r)
            .into_iter()
            .flatten()
            .flatten()
            .copied()
            .reduce(f64::max)
    };
    let steady_max = max_of(steady.clone())?;
    let transition_max = max_of(transition.clone())?;
    let both = c
        .get(steady.start.min(transition.start)..steady.end.max(transition.end))
        .into_iter()
        .flatten()
        .flatten()
        .copied();
    let (lo, hi) = both.fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| {
        (lo.min(v), hi.max(v))
    });
    Some(Extremes {
        steady_max,
        transition_max,
        range: hi - lo,
    })
}

/// What eq. 5.1 gives for one candidate over all demonstrations.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Detectability {
    /// `(min C_tr,max − max C_st,max) / max C_range` (eq. 5.1).
    pub value: f64,
    /// max over demonstrations of C_st,max.
    pub steady_max: f64,
    /// min over demonstrations of C_tr,max: the threshold.
    pub transition_min: f64,
}

/// eq. 5.1 over the demonstrations' extremes; `None` without any, or when
/// the signal never varies (C_range = 0 everywhere).
pub fn detectability(per_demo: &[Extremes]) -> Option<Detectability> {
    let steady_max = per_demo.iter().map(|e| e.steady_max).reduce(f64::max)?;
    let transition_min = per_demo.iter().map(|e| e.transition_max).reduce(f64::min)?;
    let range_max = per_demo.iter().map(|e| e.range).reduce(f64::max)?;
    (range_max > 0.0).then(|| Detectability {
        value: (transition_min - steady_max) / range_max,
        steady_max,
        transition_min,
    })
}
