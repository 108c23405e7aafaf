//! A recording's samples into demonstrations (thesis §4.2: the gripper's
//! closing and opening begin and end the task). Each demonstration keeps
//! a rest window before the closing and after the opening, as the
//! simulated demonstrator's files do; the mean force over the window
//! before is the sensor's bias, over the window after its drift. Without a
//! gripper the whole recording is one demonstration.

use phd_demo::{Demonstration, Placement, Sample};

use crate::error::{RecordCode, RecordError};
use crate::stream::ArmSample;

/// How demonstrations are cut and checked.
#[derive(Debug, Clone)]
pub struct SplitConfig {
    /// Rest kept before the gripper closes and after it opens, s.
    pub rest_window_s: f64,
    /// Subtract the bias measured at rest before each demonstration.
    pub remove_bias: bool,
    /// The force sensor's range: a larger |f| is not a measurement, N.
    pub force_range_n: f64,
    /// |f − bias| above which a sample is in contact, N.
    pub contact_n: f64,
    /// Largest change of the bias between the rest before and after, N.
    pub max_bias_drift_n: f64,
    /// A status later than this many nominal periods is a gap.
    pub max_gap_periods: f64,
    /// The work cell: samples are written in the world frame.
    pub placement: Placement,
}

impl Default for SplitConfig {
    fn default() -> Self {
        SplitConfig {
            rest_window_s: 0.25,
            remove_bias: true,
            force_range_n: 150.0,
            contact_n: 2.0,
            max_bias_drift_n: 1.0,
            max_gap_periods: 5.0,
            placement: Placement::default(),
        }
    }
}

/// One demonstration cut from a recording.
#[derive(Debug, Clone, PartialEq)]
pub struct Recorded {
    /// World frame, bias removed when the config says so.
    pub demonstration: Demonstration,
    /// Mean force at rest before the gripper closed, base frame, N.
    pub bias_n: [f64; 3],
    /// Mean force at rest after it opened, base frame, N.
    pub bias_after_n: [f64; 3],
    /// The arm's clock at the first sample, µs.
    pub start_utime: i64,
    pub in_contact: bool,
}

/// Every demonstration of a recording.
#[derive(Debug, Clone, PartialEq)]
pub struct Recording {
    /// The arm's nominal status rate (median period), Hz.
    pub sample_rate_hz: f64,
    pub demos: Vec<Recorded>,
}

/// `demo_00`, `demo_01`, …
pub fn demo_name(index: usize) -> String {
    format!("demo_{index:02}")
}

/// Cuts and checks the demonstrations of `samples`.
pub fn split(
    samples: &[ArmSample],
    gripper: bool,
    config: &SplitConfig,
) -> Result<Recording, RecordError> {
    if samples.len() < 2 {
        return Err(RecordError::new(
            RecordCode::NothingRecorded,
            format!("{} status messages of the arm", samples.len()),
        ));
    }
    let period_us = median_period_us(samples);
    let rest = ((config.rest_window_s * 1e6 / period_us as f64).round() as usize).max(1);
    let spans = if gripper {
        closed_runs(samples)
    } else {
        vec![(0, samples.len())]
    };
    if spans.is_empty() {
        return Err(RecordError::new(
            RecordCode::NothingRecorded,
            "the gripper never closed (nor a marker message started one): no demonstration",
        ));
    }
    let mut demos = Vec::with_capacity(spans.len());
    for (i, &(close, open)) in spans.iter().enumerate() {
        let lo = if i == 0 { 0 } else { spans[i - 1].1 };
        let hi = spans.get(i + 1).map_or(samples.len(), |s| s.0);
        let window = if gripper {
            (close.saturating_sub(rest).max(lo), (open + rest).min(hi))
        } else {
            (0, samples.len())
        };
        let rests = if gripper {
            (window.0..close, open..window.1)
        } else {
            (0..rest.min(open), open.saturating_sub(rest)..open)
        };
        let cut = Cut {
            name: demo_name(i),
            window,
            rests,
            span: (close, open),
            period_us,
        };
        demos.push(cut.build(samples, config)?);
    }
    check_contact(&demos)?;
    Ok(Recording {
        sample_rate_hz: 1e6 / period_us as f64,
        demos,
    })
}

/// The median time between statuses, µs (at least 1).
fn median_period_us(samples: &[ArmSample]) -> i64 {
    let mut d: Vec<i64> = samples
        .windows(2)
        .map(|w| w[1].utime - w[0].utime)
        .collect();
    d.sort_unstable();
    d[d.len() / 2].max(1)
}

/// Index ranges within a demonstration (the gripper closed, or marked).
fn closed_runs(samples: &[ArmSample]) -> Vec<(usize, usize)> {
    let mut runs = Vec::new();
    let mut start = None;
    for (i, s) in samples.iter().enumerate() {
        match (s.teaching, start) {
            (true, None) => start = Some(i),
            (false, Some(c)) => {
                runs.push((c, i));
                start = None;
            }
            _ => {}
        }
    }
    if let Some(c) = start {
        runs.push((c, samples.len()));
    }
    runs
}

/// One demonstration's index ranges in the recording.
struct Cut {
    name: String,
    window: (usize, usize),
    rests: (std::ops::Range<usize>, std::ops::Range<usize>),
    span: (usize, usize),
    period_us: i64,
}

impl Cut {
    fn t_s(&self, samples: &[ArmSample], i: usize) -> f64 {
        (samples[i].utime - samples[self.window.0].utime) as f64 / 1e6
    }

    fn error(&self, samples: &[ArmSample], i: usize, code: RecordCode, m: String) -> RecordError {
        RecordError::new(code, m).at(Some(&self.name), self.t_s(samples, i))
    }

    fn build(&self, samples: &[ArmSample], config: &SplitConfig) -> Result<Recorded, RecordError> {
        let part = &samples[self.window.0..self.window.1];
        self.check_stream(samples, config)?;
        let bias_n = self.mean_force(samples, self.rests.0.clone(), "before the gripper closed")?;
        let bias_after_n = self.mean_force(samples, self.rests.1.clone(), "after it opened")?;
        let drift = norm(sub(bias_after_n, bias_n));
        if drift > config.max_bias_drift_n {
            return Err(self.error(
                samples,
                self.span.1.min(samples.len() - 1),
                RecordCode::BiasDrift,
                format!(
                    "the force at rest moved {drift:.2} N between before and after (bias {} N, then {} N; at most {} N)",
                    short(bias_n),
                    short(bias_after_n),
                    config.max_bias_drift_n
                ),
            ));
        }
        let removed = if config.remove_bias { bias_n } else { [0.0; 3] };
        let p = &config.placement;
        let samples_out = part
            .iter()
            .map(|s| Sample {
                t_s: (s.utime - part[0].utime) as f64 / 1e6,
                position_mm: resolved(p.to_world(s.position_mm)),
                force_n: resolved(p.rotate_to_world(sub(s.force_n, removed))),
                grip_closed: s.grip_closed,
            })
            .collect();
        let in_contact = samples[self.span.0..self.span.1]
            .iter()
            .any(|s| norm(sub(s.force_n, bias_n)) > config.contact_n);
        Ok(Recorded {
            demonstration: Demonstration {
                name: self.name.clone(),
                samples: samples_out,
            },
            bias_n,
            bias_after_n,
            start_utime: part[0].utime,
            in_contact,
        })
    }

    /// No gap in the stream, no force beyond the sensor's range.
    fn check_stream(&self, samples: &[ArmSample], config: &SplitConfig) -> Result<(), RecordError> {
        let limit_us = (config.max_gap_periods * self.period_us as f64).ceil() as i64;
        for i in self.window.0..self.window.1 {
            let f = norm(samples[i].force_n);
            if f > config.force_range_n {
                return Err(self.error(
                    samples,
                    i,
                    RecordCode::OverRange,
                    format!(
                        "a wrench of {f:.1} N, above the sensor's range of {} N",
                        config.force_range_n
                    ),
                ));
            }
            if i > self.window.0 {
                let gap = samples[i].utime - samples[i - 1].utime;
                if gap > limit_us {
                    return Err(self.error(
                        samples,
                        i - 1,
                        RecordCode::StreamGap,
                        format!(
                        "no status for {:.1} ms (the arm's period is {:.1} ms; at most {} periods)",
                        gap as f64 * 1e-3,
                        self.period_us as f64 * 1e-3,
                        config.max_gap_periods
                    ),
                    ));
                }
            }
        }
        Ok(())
    }

    fn mean_force(
        &self,
        samples: &[ArmSample],
        range: std::ops::Range<usize>,
        when: &str,
    ) -> Result<[f64; 3], RecordError> {
        if range.is_empty() {
            return Err(self.error(
                samples,
                range.start.min(samples.len() - 1),
                RecordCode::NothingRecorded,
                format!("no sample at rest {when} to measure the force bias"),
            ));
        }
        let n = range.len() as f64;
        let mut m = [0.0; 3];
        for s in &samples[range] {
            for k in 0..3 {
                m[k] += s.force_n[k] / n;
            }
        }
        Ok(m)
    }
}

/// Assumption of the thesis's analysis: the demonstrations show one task,
/// so one without contact among ones with it is a bad recording.
fn check_contact(demos: &[Recorded]) -> Result<(), RecordError> {
    if !demos.iter().any(|d| d.in_contact) {
        return Ok(());
    }
    match demos.iter().find(|d| !d.in_contact) {
        None => Ok(()),
        Some(d) => {
            let with: Vec<&str> = demos
                .iter()
                .filter(|d| d.in_contact)
                .map(|d| d.demonstration.name.as_str())
                .collect();
            Err(RecordError::new(
                RecordCode::NoContact,
                format!(
                    "no contact while the gripper was closed; {} have one",
                    with.join(", ")
                ),
            )
            .at(Some(&d.demonstration.name), 0.0))
        }
    }
}

/// The files' resolution, 0.1 µm and 0.1 mN: far below what an arm's
/// encoders or its torque estimate resolve, and short, stable decimals
/// (the last bits of a libm's trigonometry do not reach the file).
pub const RESOLUTION: f64 = 1e-4;
const STEPS_PER_UNIT: f64 = 1e4;

fn resolved(v: [f64; 3]) -> [f64; 3] {
    // Dividing by the whole number of steps gives the nearest f64 to the
    // decimal, so it prints short; `+ 0.0` turns a rounded -0 into 0.
    v.map(|x| (x * STEPS_PER_UNIT).round() / STEPS_PER_UNIT + 0.0)
}

fn sub(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}

fn norm(a: [f64; 3]) -> f64 {
    (a[0] * a[0] + a[1] * a[1] + a[2] * a[2]).sqrt()
}

fn short(v: [f64; 3]) -> String {
    format!("[{:.3}, {:.3}, {:.3}]", v[0], v[1], v[2])
}

/// `x,y,z` as the metadata lines write vectors.
pub fn triple(v: [f64; 3]) -> String {
    format!("{},{},{}", v[0], v[1], v[2])
}
