//! Type 2 termination conditions (thesis §5.2): nothing new is felt at the
//! end of the subtask, the demonstrator knows where to stop. The target is
//! the distance travelled along the direction of motion of the subtask,
//! averaged over the demonstrations; its spread is the target region.
//! (Measured from each demonstration's own start, the straight trajectories
//! of a two-constraint subtask are "simply laid on top of each other".)

use nalgebra::Vector3;

use super::signals::Signals;

/// The distance target of a subtask.
#[derive(Debug, Clone, PartialEq)]
pub struct DistanceTarget {
    /// Net direction of motion, world frame (unit).
    pub direction_world: Vector3<f64>,
    /// Mean distance travelled along it, mm.
    pub distance_mm: f64,
    /// Largest minus smallest distance, mm: the width of the target region.
    pub end_spread_mm: f64,
    /// Each demonstration's distance, mm.
    pub per_demo_mm: Vec<f64>,
}

/// Position at sample `k` from a least-squares line through the samples
/// within `window_s` on the inner side of it (after it for the start of a
/// subtask, before it for the end): the noise of one sample would be the
/// spread otherwise.
fn smoothed_position(
    s: &Signals,
    range: std::ops::Range<usize>,
    at_end: bool,
    window_s: f64,
) -> Vector3<f64> {
    let k = if at_end { range.end - 1 } else { range.start };
    let t_k = s.t_s[k];
    let idx: Vec<usize> = range
        .filter(|&j| (s.t_s[j] - t_k).abs() <= window_s + 1e-9)
        .collect();
    let n = idx.len() as f64;
    let t_mean = idx.iter().map(|&j| s.t_s[j]).sum::<f64>() / n;
    let x_mean = idx.iter().map(|&j| s.position_mm[j]).sum::<Vector3<f64>>() / n;
    let (mut stt, mut stx) = (0.0, Vector3::zeros());
    for &j in &idx {
        let dt = s.t_s[j] - t_mean;
        stt += dt * dt;
        stx += dt * (s.position_mm[j] - x_mean);
    }
    let slope = if stt > 0.0 {
        stx / stt
    } else {
        Vector3::zeros()
    };
    x_mean + slope * (t_k - t_mean)
}

/// The distance target over the demonstrations' subtasks (`ranges`, all
/// non-empty); `None` when no demonstration moves.
pub fn distance_target(
    demos: &[(&Signals, std::ops::Range<usize>)],
    window_s: f64,
) -> Option<DistanceTarget> {
    let travel: Vec<Vector3<f64>> = demos
        .iter()
        .map(|(s, r)| {
            smoothed_position(s, r.clone(), true, window_s)
                - smoothed_position(s, r.clone(), false, window_s)
        })
        .collect();
    let direction_world = travel
        .iter()
        .filter_map(|d| d.try_normalize(1e-9))
        .sum::<Vector3<f64>>()
        .try_normalize(1e-9)?;
    let per_demo_mm: Vec<f64> = travel.iter().map(|d| d.dot(&direction_world)).collect();
    let n = per_demo_mm.len() as f64;
    let lo = per_demo_mm.iter().copied().fold(f64::INFINITY, f64::min);
    let hi = per_demo_mm
        .iter()
        .copied()
        .fold(f64::NEG_INFINITY, f64::max);
    Some(DistanceTarget {
        direction_world,
        distance_mm: per_demo_mm.iter().sum::<f64>() / n,
        end_spread_mm: hi - lo,
        per_demo_mm,
    })
}
