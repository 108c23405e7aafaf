//! Decimation of demonstrations recorded faster than the analysis needs.
//! The thesis's analysis worked on 20 Hz (App. III) and 37 Hz (§3.6)
//! recordings, and its tests are tuned to that: the hypothesis tests of
//! the fits (App. II, §3.4.2) grow stricter with every sample, so at 1 kHz
//! the simulated demonstrator's wiggle already fails the contact line test
//! on corner. Above [`MAX_ANALYSIS_RATE_HZ`] a demonstration is thinned to
//! every k-th sample. Plain subsampling, not averaging: the kept samples
//! carry the sensor noise the hypothesis tests model (eq. AII.13–AII.16),
//! where block means would have a smaller, differently distributed noise.
//! Every gripper event (a change of `grip`) and the last sample are kept,
//! so the fit still ends segments exactly there (App. II step 3) and the
//! demonstration keeps its extent.

use crate::{DemoFile, Sample};

/// The fastest rate the analysis is given: the thesis's fastest
/// recording (37 Hz, §3.6), rounded up.
pub const MAX_ANALYSIS_RATE_HZ: f64 = 40.0;

/// What decimation did to one demonstration.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Decimation {
    pub from_hz: f64,
    pub to_hz: f64,
    pub kept: usize,
    pub of: usize,
}

impl std::fmt::Display for Decimation {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "recorded at {:.0} Hz: every {}th of its {} samples kept ({} samples, {:.0} Hz, gripper events kept)",
            self.from_hz,
            (self.from_hz / self.to_hz).round(),
            self.of,
            self.kept,
            self.to_hz
        )
    }
}

/// The mean sample rate of `samples`, Hz (None for fewer than two or no
/// time elapsed).
pub fn mean_rate_hz(samples: &[Sample]) -> Option<f64> {
    let (first, last) = (samples.first()?, samples.last()?);
    let span_s = last.t_s - first.t_s;
    (samples.len() > 1 && span_s > 0.0).then(|| (samples.len() - 1) as f64 / span_s)
}

/// Thins `file` to at most `max_rate_hz` (its mean rate); None when it is
/// not faster.
pub fn decimate(file: &mut DemoFile, max_rate_hz: f64) -> Option<Decimation> {
    let samples = &mut file.demonstration.samples;
    let from_hz = mean_rate_hz(samples)?;
    if !(from_hz > max_rate_hz && max_rate_hz > 0.0) {
        return None;
    }
    let k = (from_hz / max_rate_hz).ceil() as usize;
    let of = samples.len();
    let last = of - 1;
    let mut previous_grip = samples[0].grip_closed;
    let mut kept = 0;
    for i in 0..of {
        let s = samples[i];
        let event = s.grip_closed != previous_grip;
        previous_grip = s.grip_closed;
        if i % k == 0 || event || i == last {
            samples[kept] = s;
            kept += 1;
        }
    }
    samples.truncate(kept);
    samples.shrink_to_fit();
    let to_hz = from_hz / k as f64;
    file.metadata.sample_rate_hz = Some(to_hz);
    Some(Decimation {
        from_hz,
        to_hz,
        kept,
        of,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{Demonstration, Metadata};

    fn file(n: usize, rate_hz: f64, events: &[usize]) -> DemoFile {
        let samples = (0..n)
            .map(|i| Sample {
                t_s: i as f64 / rate_hz,
                position_mm: [i as f64, 0.0, 0.0],
                force_n: [0.0; 3],
                grip_closed: events.iter().filter(|&&e| e <= i).count() % 2 == 1,
            })
            .collect();
        DemoFile {
            demonstration: Demonstration {
                name: "d".into(),
                samples,
            },
            metadata: Metadata::default(),
        }
    }

    #[test]
    fn keeps_every_kth_sample_the_gripper_events_and_the_last() {
        // 100 kHz for 0.1 s: k = 100, so samples 0, 100, …, 9900, the
        // events 4321 and 7777, and the last, 9999.
        let mut f = file(10_000, 100_000.0, &[4321, 7777]);
        let d = decimate(&mut f, 1000.0).expect("decimated");
        let kept: Vec<usize> = f
            .demonstration
            .samples
            .iter()
            .map(|s| s.position_mm[0] as usize)
            .collect();
        let mut want: Vec<usize> = (0..100).map(|i| i * 100).collect();
        want.extend([4321, 7777, 9999]);
        want.sort_unstable();
        assert_eq!(kept, want);
        assert_eq!((d.kept, d.of), (103, 10_000));
        assert!((d.from_hz - 100_000.0).abs() < 1e-6 && (d.to_hz - 1000.0).abs() < 1e-6);
        let grips = f
            .demonstration
            .samples
            .iter()
            .filter(|s| s.grip_closed)
            .count();
        // Closed from 4321 to 7776: kept samples 4321 and 4400..=7700.
        assert_eq!(grips, 1 + 34);
    }

    #[test]
    fn leaves_a_slow_demonstration_alone() {
        let mut f = file(900, 37.0, &[]);
        let before = f.clone();
        assert_eq!(decimate(&mut f, MAX_ANALYSIS_RATE_HZ), None);
        assert_eq!(f, before);
    }
}
