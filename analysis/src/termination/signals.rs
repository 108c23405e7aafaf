//! The signals a robot can watch to end a subtask (§5.2): the force with the
//! tool's weight removed (friction included) and the velocity, per sample,
//! estimated only from the past. A termination condition is evaluated on
//! the robot as the samples arrive; a centred velocity window would let the
//! stop that *follows* a completion leak into the samples before it and
//! turn an effect into an apparent cause (§5.3).

use nalgebra::Vector3;
use phd_demo::Sample;

use crate::contact::GravityLoad;

/// The monitored signals of one demonstration, sample by sample.
#[derive(Debug, Clone, PartialEq)]
pub struct Signals {
    pub t_s: Vec<f64>,
    pub position_mm: Vec<Vector3<f64>>,
    /// Contact force, gravity of the tool removed, world frame, N.
    pub force_n: Vec<Vector3<f64>>,
    /// Backward-window velocity, mm/s; `None` until the window holds enough
    /// samples to estimate it.
    pub velocity_mm_per_s: Vec<Option<Vector3<f64>>>,
}

/// A velocity window needs at least this many samples: with fewer, the
/// slope of noisy positions is noise (at 0.8 mm and 37 Hz, three samples
/// give about ±20 mm/s).
const MIN_VELOCITY_SAMPLES: usize = 5;

impl Signals {
    /// The signals of `samples`, velocity from a least-squares line through
    /// the samples of the last `velocity_window_s` seconds.
    pub fn of(samples: &[Sample], gravity: &GravityLoad, velocity_window_s: f64) -> Signals {
        let t_s: Vec<f64> = samples.iter().map(|s| s.t_s).collect();
        let position_mm: Vec<Vector3<f64>> = samples
            .iter()
            .map(|s| Vector3::from(s.position_mm))
            .collect();
        let force_n = samples
            .iter()
            .map(|s| gravity.contact_force(s.force_n))
            .collect();
        let velocity_mm_per_s = (0..samples.len())
            .map(|k| {
                let lo = t_s[..k].partition_point(|&t| t < t_s[k] - velocity_window_s - 1e-9);
                line_slope(&t_s[lo..=k], &position_mm[lo..=k])
            })
            .collect();
        Signals {
            t_s,
            position_mm,
            force_n,
            velocity_mm_per_s,
        }
    }

    pub fn len(&self) -> usize {
        self.t_s.len()
    }

    pub fn is_empty(&self) -> bool {
        self.t_s.is_empty()
    }
}

/// Slope of the least-squares line through (t, x).
fn line_slope(t: &[f64], x: &[Vector3<f64>]) -> Option<Vector3<f64>> {
    if t.len() < MIN_VELOCITY_SAMPLES {
        return None;
    }
    let n = t.len() as f64;
    let t_mean = t.iter().sum::<f64>() / n;
    let x_mean = x.iter().sum::<Vector3<f64>>() / n;
    let mut stt = 0.0;
    let mut stx = Vector3::zeros();
    for (ti, xi) in t.iter().zip(x) {
        stt += (ti - t_mean) * (ti - t_mean);
        stx += (ti - t_mean) * (xi - x_mean);
    }
    (stt > 0.0).then(|| stx / stt)
}
