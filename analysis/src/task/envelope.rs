//! The `supervise` envelope: limits every cycle checks, from what the
//! demonstrations did. A force or speed above anything demonstrated means
//! the task is not going as taught (§5.2: the robot's termination
//! conditions assume the demonstrated range).

use nalgebra::Vector3;
use phd_compiler::syntax::ast::{Block, Comparison, Item, Limit, Signal};
use phd_compiler::syntax::build::{block, commented, quantity, vector, BuildError, Measure};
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

/// What the workspace adds to the demonstrations' bounding box on every
/// side besides the longest recovery retract, mm: a guarded move stops
/// within a cycle of its threshold and the retract leaves from wherever
/// the failure left the tool, a few millimetres past the demonstrated
/// contact; 20 mm covers that and the sensors' noise (±2 mm in the shipped
/// worlds) with room, while still stopping an approach that found no
/// workpiece 20 mm below where any demonstration went.
pub const WORKSPACE_SLACK_MM: f64 = 20.0;

/// `workspace [..] to [..] mm`: the box of every demonstrated position
/// (the script's frame) grown by the longest recovery retract plus
/// [`WORKSPACE_SLACK_MM`], rounded outwards to 10 mm; the runtime stops a
/// command that leaves it, so the arm's envelope is the task's.
pub fn workspace_limit(
    demos: &[Demonstration],
    retract_mm: f64,
) -> Result<Option<Item<Limit>>, BuildError> {
    let mut lo = [f64::INFINITY; 3];
    let mut hi = [f64::NEG_INFINITY; 3];
    for s in demos.iter().flat_map(|d| d.samples.iter()) {
        for k in 0..3 {
            lo[k] = lo[k].min(s.position_mm[k]);
            hi[k] = hi[k].max(s.position_mm[k]);
        }
    }
    if !(0..3).all(|k| lo[k] <= hi[k]) {
        return Ok(None);
    }
    let margin = retract_mm.max(0.0) + WORKSPACE_SLACK_MM;
    let min: Vec<f64> = lo
        .iter()
        .map(|v| ((v - margin) / 10.0).floor() * 10.0)
        .collect();
    let max: Vec<f64> = hi
        .iter()
        .map(|v| ((v + margin) / 10.0).ceil() * 10.0)
        .collect();
    let retract = match retract_mm > 0.0 {
        true => format!("the longest recovery retract {retract_mm:.0} mm + "),
        false => "no recovery retracts; ".into(),
    };
    let why = format!(
        "the demonstrations' bounding box [{:.0}, {:.0}, {:.0}] to [{:.0}, {:.0}, {:.0}] mm plus {margin:.0} mm\n\
         ({retract}{WORKSPACE_SLACK_MM:.0} mm for stopping past a threshold and noise),\n\
         rounded outwards to 10 mm: the runtime stops any command outside it",
        lo[0], lo[1], lo[2], hi[0], hi[1], hi[2]
    );
    Ok(Some(commented(
        Limit::Workspace {
            min: vector(&min, Measure::Length)?,
            max: vector(&max, Measure::Length)?,
            unit: phd_compiler::syntax::build::unit(Measure::Length),
        },
        &why,
    )))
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

#[cfg(test)]
mod workspace_tests {
    use super::*;
    use phd_demo::Sample;

    fn at(points: &[[f64; 3]]) -> Demonstration {
        Demonstration {
            name: "d".into(),
            samples: points
                .iter()
                .enumerate()
                .map(|(i, &p)| Sample {
                    t_s: i as f64,
                    position_mm: p,
                    force_n: [0.0; 3],
                    grip_closed: true,
                })
                .collect(),
        }
    }

    /// The box by hand: [1, -7, 3] to [104, 2, 55] mm grown by 12 + 20 mm,
    /// rounded outwards to 10 mm.
    #[test]
    fn the_box_is_the_demonstrations_grown_by_the_margin_and_rounded_out() {
        let demos = [
            at(&[[1.0, 2.0, 3.0], [104.0, -7.0, 55.0]]),
            at(&[[50.0, 0.0, 20.0]]),
        ];
        let limit = workspace_limit(&demos, 12.0)
            .expect("builds")
            .expect("a box");
        let Limit::Workspace { min, max, .. } = limit.kind else {
            panic!("not a workspace");
        };
        assert_eq!(min.components, [-40.0, -40.0, -30.0]);
        assert_eq!(max.components, [140.0, 40.0, 90.0]);
    }
}
