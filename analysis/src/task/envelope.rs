//! The `supervise` envelope: limits every cycle checks, from what the
//! demonstrations did. A force or speed above anything demonstrated means
//! the task is not going as taught (§5.2: the robot's termination
//! conditions assume the demonstrated range).

use nalgebra::Vector3;
use phd_compiler::syntax::ast::{Block, Comparison, Limit, Signal};
use phd_compiler::syntax::build::{block, commented, quantity, BuildError, Measure};
use phd_demo::Demonstration;

use crate::contact::GravityLoad;

/// Window over which speed is measured: position noise differentiated
/// sample to sample would dominate at 37 Hz.
const SPEED_WINDOW_S: f64 = 0.25;

/// The demonstrated maxima.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Envelope {
    /// Largest contact force magnitude (tool weight removed), N.
    pub force_max_n: f64,
    /// Largest speed over [`SPEED_WINDOW_S`], mm/s.
    pub speed_max_mm_s: f64,
}

/// Speeds of a demonstration over windows of `window_s`, mm/s, one per sample
/// that has a sample `window_s` later.
pub fn windowed_speeds(demo: &Demonstration, window_s: f64) -> Vec<f64> {
    let s = &demo.samples;
    let mut out = Vec::new();
    let mut j = 0;
    for i in 0..s.len() {
        j = j.max(i);
        while j < s.len() && s[j].t_s - s[i].t_s < window_s {
            j += 1;
        }
        if j >= s.len() {
            break;
        }
        let d = Vector3::from(s[j].position_mm) - Vector3::from(s[i].position_mm);
        out.push(d.norm() / (s[j].t_s - s[i].t_s));
    }
    out
}

pub fn envelope(demos: &[Demonstration], gravity: &GravityLoad) -> Envelope {
    let force_max_n = demos
        .iter()
        .flat_map(|d| d.samples.iter())
        .map(|s| gravity.contact_force(s.force_n).norm())
        .fold(0.0, f64::max);
    let speed_max_mm_s = demos
        .iter()
        .flat_map(|d| windowed_speeds(d, SPEED_WINDOW_S))
        .fold(0.0, f64::max);
    Envelope {
        force_max_n,
        speed_max_mm_s,
    }
}

/// `supervise { force < F N  speed < V mm/s }`: the demonstrated maxima with
/// a margin, and never below what the script itself commands or waits for
/// (`floor_force_n`, `floor_speed_mm_s`), which would stop every run. The
/// limits are chosen, not measured: whole newtons and tens of mm/s, rounded
/// up (the margin only grows), so the number policy leaves them as chosen.
pub fn supervise_block(
    env: &Envelope,
    floor_force_n: f64,
    floor_speed_mm_s: f64,
) -> Result<Block<Limit>, BuildError> {
    let force = (env.force_max_n * 1.25)
        .max(floor_force_n * 1.25)
        .max(5.0)
        .ceil();
    let speed = ((env.speed_max_mm_s * 1.25).max(floor_speed_mm_s * 1.5) / 10.0).ceil() * 10.0;
    Ok(block(vec![
        commented(
            Limit::Bound {
                signal: Signal::Force,
                comparison: Comparison::Lt,
                threshold: quantity(force, Measure::Force)?,
            },
            &format!(
                "the largest demonstrated contact force was {:.1} N",
                env.force_max_n
            ),
        ),
        commented(
            Limit::Bound {
                signal: Signal::Velocity,
                comparison: Comparison::Lt,
                threshold: quantity(speed, Measure::Speed)?,
            },
            &format!(
                "the fastest demonstration moved at {:.0} mm/s",
                env.speed_max_mm_s
            ),
        ),
    ]))
}

#[cfg(test)]
mod tests {
    use super::*;
    use phd_demo::Sample;

    fn line(speed: f64, rate_hz: f64, n: usize) -> Demonstration {
        Demonstration {
            name: "d".into(),
            samples: (0..n)
                .map(|i| {
                    let t = i as f64 / rate_hz;
                    Sample {
                        t_s: t,
                        position_mm: [speed * t, 0.0, 0.0],
                        force_n: [0.0, 0.0, 3.0],
                        grip_closed: true,
                    }
                })
                .collect(),
        }
    }

    #[test]
    fn a_constant_speed_line_has_that_speed_and_no_contact_force() {
        let d = line(40.0, 37.0, 100);
        let g = GravityLoad {
            tool_mass_kg: 3.0 / 9.81,
            gravity_m_per_s2: [0.0, 0.0, -9.81],
        };
        let e = envelope(&[d], &g);
        assert!((e.speed_max_mm_s - 40.0).abs() < 1e-9, "{e:?}");
        assert!(e.force_max_n < 1e-9, "{e:?}");
    }
}
