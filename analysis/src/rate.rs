//! The sample rate the analysis works at. Its thresholds are in seconds
//! and physical units, but some act per sample: the velocity is a
//! difference of neighbouring positions (its noise grows with the rate),
//! the constant-direction tests look ten samples ahead, the F_A bins
//! average at least eight samples (§3.4.5). They were developed on the
//! simulator's 37 Hz and hold from [`RATE_RANGE_HZ`]`.0` to `.1`; a
//! recording faster than that — an iiwa's 200 Hz, a Panda's 1 kHz — is
//! first decimated to the whole fraction of its rate nearest to
//! [`ANALYSIS_RATE_HZ`], averaging each group of samples (a box filter,
//! so the decimation does not alias the sensor's noise into the band).

use phd_demo::{Demonstration, Sample};

/// The rates the thresholds are valid for, Hz.
pub const RATE_RANGE_HZ: (f64, f64) = (25.0, 60.0);
/// The rate the analysis was developed at (the simulator's), Hz.
pub const ANALYSIS_RATE_HZ: f64 = 37.0;

/// The median sample rate of a demonstration, Hz (None below 2 samples).
pub fn median_rate_hz(demo: &Demonstration) -> Option<f64> {
    let mut dt: Vec<f64> = demo
        .samples
        .windows(2)
        .map(|w| w[1].t_s - w[0].t_s)
        .collect();
    if dt.is_empty() {
        return None;
    }
    dt.sort_by(f64::total_cmp);
    Some(1.0 / dt[dt.len() / 2])
}

/// How many samples become one: 1 up to the range's top.
pub fn decimation(rate_hz: f64) -> usize {
    if rate_hz <= RATE_RANGE_HZ.1 {
        return 1;
    }
    ((rate_hz / ANALYSIS_RATE_HZ).round() as usize).max(2)
}

/// The demonstration at the analysis's rate: unchanged within the range,
/// else each group of [`decimation`] samples averaged into one (time,
/// position and force; the gripper as the group's middle sample reads).
pub fn to_analysis_rate(demo: Demonstration) -> Demonstration {
    let k = median_rate_hz(&demo).map_or(1, decimation);
    if k == 1 {
        return demo;
    }
    let samples = demo.samples.chunks(k).map(mean).collect();
    Demonstration {
        name: demo.name,
        samples,
    }
}

fn mean(group: &[Sample]) -> Sample {
    let n = group.len() as f64;
    let avg = |f: &dyn Fn(&Sample) -> f64| group.iter().map(f).sum::<f64>() / n;
    Sample {
        t_s: avg(&|s| s.t_s),
        position_mm: [0, 1, 2].map(|k| avg(&|s| s.position_mm[k])),
        force_n: [0, 1, 2].map(|k| avg(&|s| s.force_n[k])),
        grip_closed: group[group.len() / 2].grip_closed,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn line(rate_hz: f64, n: usize) -> Demonstration {
        let samples = (0..n)
            .map(|i| {
                let t = i as f64 / rate_hz;
                Sample {
                    t_s: t,
                    position_mm: [10.0 * t, 0.0, 0.0],
                    force_n: [0.0, 0.0, 2.0 * t],
                    grip_closed: t >= 0.5,
                }
            })
            .collect();
        Demonstration {
            name: "d".into(),
            samples,
        }
    }

    #[test]
    fn fast_recordings_come_down_near_37_hz_and_lines_stay_lines() {
        assert_eq!(decimation(37.0), 1);
        assert_eq!(decimation(200.0), 5);
        assert_eq!(decimation(1000.0), 27);
        let d = to_analysis_rate(line(200.0, 400));
        assert_eq!(d.samples.len(), 80);
        let rate = median_rate_hz(&d).expect("rate");
        assert!((rate - 40.0).abs() < 1e-6, "{rate}");
        // A linear signal's group mean is its value at the group's mean time.
        for s in &d.samples {
            assert!((s.position_mm[0] - 10.0 * s.t_s).abs() < 1e-9);
            assert!((s.force_n[2] - 2.0 * s.t_s).abs() < 1e-9);
        }
        let first_closed = d.samples.iter().find(|s| s.grip_closed).expect("closes");
        assert!(
            (first_closed.t_s - 0.51).abs() < 1e-9,
            "{}",
            first_closed.t_s
        );
        assert_eq!(to_analysis_rate(line(37.0, 50)), line(37.0, 50));
    }
}
