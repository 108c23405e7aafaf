//! What a folder of demonstrations must be before it is analysed, each a
//! coded error naming the demonstration: at least two (A0001), of one
//! world (A0002), at comparable rates (A0003), each moving (A0004).

use super::coded::{fail, Coded};
use super::folder::Demo;
use anyhow::Result;
use phd_compiler::diagnostics::Code;
use phd_compiler::plan::{Comparison, Plan, Step, Termination};
use phd_demo::Demonstration;
use std::path::Path;

/// A demonstration slower than the set's median rate by more than this is
/// refused. The averaging brings every fast recording to 25–60 Hz, so a
/// set of 20 Hz files beside averaged 1 kHz ones (37 Hz) differs by 1.9;
/// three times slower is a recording the thresholds were not made for.
pub const MAX_RATE_RATIO: f64 = 3.0;

/// A tool that stays within this of its start (on every axis) does not
/// move: the smallest buffer the analysis writes is 2.5 mm.
pub const STATIC_MM: f64 = 1.0;

/// Every check, in the order above.
pub fn check(dir: &Path, demos: &[Demo]) -> Result<()> {
    at_least_two(dir, demos)?;
    one_world(dir, demos)?;
    comparable_rates(dir, demos)?;
    let still: Vec<&Demo> = demos
        .iter()
        .filter(|d| !moves(&d.file.demonstration))
        .collect();
    match still.first() {
        Some(first) => static_error(dir, &first.file.demonstration, still.len(), demos.len()),
        None => Ok(()),
    }
}

/// The placed demonstrations (base frame): every position within ±100 m,
/// where the free-motion analysis's polygon operations hold and far beyond
/// any arm (A0009: a placement of 1e308 mm is finite, not meaningful).
pub fn within_range(dir: &Path, demos: &[Demonstration], placement: &str) -> Result<()> {
    const RANGE_MM: f64 = 100_000.0;
    for d in demos {
        if let Some(s) = d
            .samples
            .iter()
            .find(|s| !s.position_mm.iter().all(|v| v.abs() <= RANGE_MM))
        {
            return fail(
                Code::AnalysisNumber,
                dir.display(),
                format!(
                    "{} at {:.3} s is at {:?} mm in the script's frame ({placement}): beyond ±100 m, no script can hold it; check the placement",
                    d.name, s.t_s, s.position_mm
                ),
            );
        }
    }
    Ok(())
}

fn at_least_two(dir: &Path, demos: &[Demo]) -> Result<()> {
    if demos.len() >= 2 {
        return Ok(());
    }
    let only = demos
        .first()
        .map_or("none".into(), |d| d.name().to_string());
    fail(
        Code::AnalysisTooFew,
        dir.display(),
        format!(
            "{} demonstration ({only}): the analysis compares at least 2 (the free-motion region lies between them, thesis §2.2); record more",
            demos.len()
        ),
    )
}

fn one_world(dir: &Path, demos: &[Demo]) -> Result<()> {
    let mut seen: Vec<(&str, &str)> = Vec::new();
    for d in demos {
        if let Some(w) = d.file.metadata.world.as_deref() {
            if !seen.iter().any(|(s, _)| *s == w) {
                seen.push((w, d.name()));
            }
        }
    }
    if seen.len() < 2 {
        return Ok(());
    }
    let listed: Vec<String> = seen
        .iter()
        .map(|(w, first)| {
            let n = demos
                .iter()
                .filter(|d| d.file.metadata.world.as_deref() == Some(w))
                .count();
            format!("{n} of `{w}` (first {first})")
        })
        .collect();
    fail(
        Code::AnalysisMixedWorlds,
        dir.display(),
        format!(
            "demonstrations of different worlds in one folder: {}; analyse each task's folder on its own",
            listed.join(", ")
        ),
    )
}

/// The median sample rate of a demonstration, Hz (None: under 2 samples).
pub fn rate_hz(d: &Demonstration) -> Option<f64> {
    let mut dt: Vec<f64> = d.samples.windows(2).map(|w| w[1].t_s - w[0].t_s).collect();
    if dt.is_empty() {
        return None;
    }
    dt.sort_by(f64::total_cmp);
    Some(1.0 / dt[dt.len() / 2])
}

fn comparable_rates(dir: &Path, demos: &[Demo]) -> Result<()> {
    let rates: Vec<(&str, f64)> = demos
        .iter()
        .filter_map(|d| Some((d.name(), rate_hz(&d.file.demonstration)?)))
        .collect();
    let mut sorted: Vec<f64> = rates.iter().map(|r| r.1).collect();
    sorted.sort_by(f64::total_cmp);
    let Some(&median) = sorted.get(sorted.len() / 2) else {
        return Ok(());
    };
    match rates.iter().find(|(_, r)| r * MAX_RATE_RATIO < median) {
        Some((name, r)) => fail(
            Code::AnalysisRate,
            dir.display(),
            format!(
                "{name} is recorded at {r:.3} Hz, the set at a median {median:.1} Hz: more than {MAX_RATE_RATIO}× slower, its velocities and transitions would be misread; record it again at the set's rate"
            ),
        ),
        None => Ok(()),
    }
}

/// Whether the tool moves at least [`STATIC_MM`] on some axis.
fn moves(d: &Demonstration) -> bool {
    extent_mm(d) >= STATIC_MM
}

fn extent_mm(d: &Demonstration) -> f64 {
    (0..3)
        .map(|k| {
            let (lo, hi) = d.samples.iter().fold((f64::MAX, f64::MIN), |(lo, hi), s| {
                (lo.min(s.position_mm[k]), hi.max(s.position_mm[k]))
            });
            hi - lo
        })
        .fold(0.0, f64::max)
}

fn static_error(dir: &Path, d: &Demonstration, still: usize, of: usize) -> Result<()> {
    let (start, end) = match (d.samples.first(), d.samples.last()) {
        (Some(a), Some(b)) => (a.t_s, b.t_s),
        _ => (0.0, 0.0),
    };
    let others = match still {
        1 => String::new(),
        n if n == of => format!(" (and every other of the {of})"),
        n => format!(" (and {} more of the {of})", n - 1),
    };
    Err(Coded::new(
        Code::AnalysisStatic,
        dir.display(),
        format!(
            "{}{others} from {start:.3} s to {end:.3} s: the tool moves {:.3} mm (under {STATIC_MM} mm): no motion to learn from",
            d.name,
            extent_mm(d)
        ),
    )
    .into())
}

/// A force threshold's margin, N: how far the learned threshold is from
/// the steady-state maximum before it and from the smallest transition
/// value (thesis §5.2, the detectability's numerator halves). A sensor
/// bias that moves by more over a demonstration could fire the threshold
/// in the steady state or never reach it.
fn threshold_margins_n(plan: &Plan) -> Vec<(String, f64)> {
    let mut margins = Vec::new();
    let subtasks = plan.steps.iter().filter_map(|step| match step {
        Step::Subtask(s) => Some(s),
        Step::Grip { .. } => None,
    });
    for s in subtasks {
        let (Some(steady), Some(transition)) = (
            s.evidence.get("steady_max"),
            s.evidence.get("transition_min"),
        ) else {
            continue;
        };
        for t in &s.until {
            // A rising threshold: the steady state below it, the transition above.
            if let Termination::Force {
                threshold_n,
                comparison: Comparison::Above | Comparison::AtLeast,
                ..
            } = t
            {
                let margin = (threshold_n - steady).min(transition - threshold_n);
                margins.push((s.name.clone(), margin));
            }
        }
    }
    margins
}

/// D0014: a recorded demonstration whose force bias at rest moved, between
/// the rests before and after it, by more than the smallest margin of a
/// force threshold learnt from the set.
pub fn bias_within_margins(dir: &Path, demos: &[Demo], plan: &Plan) -> Result<()> {
    let margins = threshold_margins_n(plan);
    let Some((subtask, margin)) = margins.iter().min_by(|a, b| a.1.total_cmp(&b.1)) else {
        return Ok(());
    };
    for d in demos {
        let Some(drift) = d.file.metadata.bias_drift_n() else {
            continue;
        };
        if drift > *margin {
            let end_s = d.file.demonstration.samples.last().map_or(0.0, |s| s.t_s);
            return fail(
                Code::RecordBiasDrift,
                dir.display(),
                format!(
                    "{} (ends at {end_s:.2} s): the force bias at rest moved {drift:.2} N over the demonstration, more than the {margin:.2} N between subtask `{subtask}`'s threshold and its steady state or transition: re-record it, or record with a sensor that holds its bias",
                    d.name()
                ),
            );
        }
    }
    Ok(())
}
