//! The success-versus-misalignment curve of `sim.json` (the Monte Carlo
//! result of `phd sim`): per method (task, replay baseline), the success
//! rate in bins of the misalignment's rotation magnitude, with the number of
//! trials in each bin.
//!
//! `sim.json` is read loosely: every array of objects that carry a boolean
//! `success` and a rotation magnitude (`misalignment_rotation_deg`, as
//! `phd sim --json` writes it, or a scalar `rotation_deg`) is one method's
//! trials, named by a `method` field of the enclosing object or the nearest
//! enclosing key that is not a generic container name.

use phd_sim::plot::chart::{nice_ticks, Chart, Style};
use serde_json::Value;

/// One method's trials: (rotation magnitude in degrees, success).
#[derive(Debug, Clone, PartialEq)]
pub struct Trials {
    pub method: String,
    pub trials: Vec<(f64, bool)>,
}

/// One bin of the curve.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Bin {
    pub lo: f64,
    pub hi: f64,
    pub trials: usize,
    pub successes: usize,
}

impl Bin {
    pub fn rate(&self) -> Option<f64> {
        (self.trials > 0).then(|| self.successes as f64 / self.trials as f64)
    }
}

const GENERIC: [&str; 5] = ["trials", "records", "results", "runs", "methods"];

/// Which magnitude of the misalignment the curve is drawn against.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Measure {
    /// The rotation angle, degrees (what compliance must absorb, §3.5).
    Rotation,
    /// |translation|, mm: for worlds misaligned by translation only.
    Translation,
}

impl Measure {
    /// The magnitude's key in `phd sim --json`, and a scalar fallback.
    fn keys(self) -> [&'static str; 2] {
        match self {
            Measure::Rotation => ["misalignment_rotation_deg", "rotation_deg"],
            Measure::Translation => ["misalignment_translation_mm", "translation_mm"],
        }
    }

    pub fn axis_label(self) -> &'static str {
        match self {
            Measure::Rotation => "misalignment rotation magnitude (deg)",
            Measure::Translation => "misalignment translation magnitude (mm)",
        }
    }

    /// The bin table's column heading.
    pub fn column(self) -> &'static str {
        match self {
            Measure::Rotation => "rotation (deg)",
            Measure::Translation => "translation (mm)",
        }
    }
}

/// The rotation when any trial was rotated, else the translation.
pub fn measure(value: &Value) -> Measure {
    let rotated = trials(value, Measure::Rotation)
        .iter()
        .any(|t| t.trials.iter().any(|p| p.0 > 0.0));
    if !rotated && !trials(value, Measure::Translation).is_empty() {
        Measure::Translation
    } else {
        Measure::Rotation
    }
}

/// Every trial list in `value`, against `measure`.
pub fn trials(value: &Value, measure: Measure) -> Vec<Trials> {
    let mut out = Vec::new();
    collect(value, measure, &mut Vec::new(), &mut out);
    // The task first, then the others by name, whatever the key order.
    out.sort_by(|a, b| (a.method != "task", &a.method).cmp(&(b.method != "task", &b.method)));
    out
}

fn as_trial(v: &Value, measure: Measure) -> Option<(f64, bool)> {
    let o = v.as_object()?;
    // `rotation_deg` is the per-axis vector in `phd sim --json`; its
    // magnitude is `misalignment_rotation_deg` (likewise translation).
    let [magnitude, fallback] = measure.keys();
    let value = o
        .get(magnitude)
        .and_then(Value::as_f64)
        .or_else(|| o.get(fallback).and_then(Value::as_f64))?;
    Some((value, o.get("success")?.as_bool()?))
}

fn collect(value: &Value, measure: Measure, path: &mut Vec<String>, out: &mut Vec<Trials>) {
    match value {
        Value::Array(items) => {
            let parsed: Vec<(f64, bool)> =
                items.iter().filter_map(|v| as_trial(v, measure)).collect();
            if !parsed.is_empty() && parsed.len() == items.len() {
                let method = path
                    .iter()
                    .rev()
                    .find(|k| !GENERIC.contains(&k.as_str()) && k.parse::<usize>().is_err())
                    .cloned()
                    .unwrap_or_else(|| format!("method {}", out.len() + 1));
                out.push(Trials {
                    method,
                    trials: parsed,
                });
                return;
            }
            for (i, item) in items.iter().enumerate() {
                // A list of methods may name each in a `method`/`name` field.
                let name = item
                    .get("method")
                    .or_else(|| item.get("name"))
                    .and_then(Value::as_str)
                    .map_or_else(|| i.to_string(), str::to_string);
                path.push(name);
                collect(item, measure, path, out);
                path.pop();
            }
        }
        Value::Object(map) => {
            for (k, v) in map {
                path.push(k.clone());
                collect(v, measure, path, out);
                path.pop();
            }
        }
        _ => {}
    }
}

/// Per method, its summary as `phd sim --json` writes it (`methods[]`
/// with `method` and `summary`): trials, successes, rate with its 95 %
/// interval, peak force, time. Missing fields stay empty.
pub fn summaries(value: &Value) -> Vec<[String; 6]> {
    let Some(methods) = value.get("methods").and_then(Value::as_array) else {
        return Vec::new();
    };
    methods
        .iter()
        .filter_map(|m| {
            let name = m.get("method")?.as_str()?.to_string();
            let s = m.get("summary").filter(|s| s.is_object())?;
            let f = |k: &str| s.get(k).and_then(Value::as_f64);
            let ci = s
                .get("success_ci95")
                .and_then(Value::as_array)
                .and_then(|c| Some((c.first()?.as_f64()?, c.get(1)?.as_f64()?)));
            let text = |v: Option<f64>, digits: usize| {
                v.map_or_else(|| "–".to_string(), |v| format!("{v:.digits$}"))
            };
            Some([
                name,
                format!("{}/{}", text(f("successes"), 0), text(f("trials"), 0)),
                text(f("success_rate").map(|r| 100.0 * r), 1),
                ci.map_or_else(
                    || "–".to_string(),
                    |(lo, hi)| format!("{:.1} – {:.1}", 100.0 * lo, 100.0 * hi),
                ),
                text(f("peak_force_max_n"), 2),
                text(f("time_median_s"), 2),
            ])
        })
        .collect()
}

/// Bin edges shared by all methods: round steps from 0 to past the largest
/// rotation, about `target` bins.
pub fn edges(all: &[Trials], target: usize) -> Vec<f64> {
    let max = all
        .iter()
        .flat_map(|t| t.trials.iter().map(|p| p.0))
        .fold(0.0, f64::max);
    if max <= 0.0 {
        return vec![0.0, 1.0];
    }
    let ticks = nice_ticks(0.0, max, target);
    let step = if ticks.len() >= 2 {
        ticks[1] - ticks[0]
    } else {
        max
    };
    let n = (max / step).floor() as usize + 1;
    (0..=n).map(|k| k as f64 * step).collect()
}

/// The bins of one method; a rotation on an edge goes to the upper bin.
pub fn bins(t: &Trials, edges: &[f64]) -> Vec<Bin> {
    let mut out: Vec<Bin> = edges
        .windows(2)
        .map(|w| Bin {
            lo: w[0],
            hi: w[1],
            trials: 0,
            successes: 0,
        })
        .collect();
    for &(r, ok) in &t.trials {
        if let Some(b) = out.iter_mut().find(|b| r >= b.lo && r < b.hi) {
            b.trials += 1;
            b.successes += usize::from(ok);
        }
    }
    out
}

const COLOURS: [&str; 4] = ["#1f5fd0", "#d62728", "#2ca02c", "#9467bd"];

/// The chart: success rate (%) against the bin centres.
pub fn chart(all: &[Trials], edges: &[f64], measure: Measure) -> Chart {
    let mut c = Chart::new(
        "success-vs-misalignment",
        "success rate against misalignment (sim.json)",
        measure.axis_label(),
        "success rate (%)",
    );
    c.height_px = 360.0;
    c.y_include = vec![0.0, 100.0];
    if let (Some(lo), Some(hi)) = (edges.first(), edges.last()) {
        c.x_include = vec![*lo, *hi];
    }
    for (k, t) in all.iter().enumerate() {
        let colour = COLOURS[k % COLOURS.len()];
        let total: usize = t.trials.len();
        let ok = t.trials.iter().filter(|p| p.1).count();
        // Methods side by side inside each bin, so equal rates stay apart.
        let dodge = 0.1 * (k as f64 - (all.len() as f64 - 1.0) / 2.0);
        let points: Vec<([f64; 2], String)> = bins(t, edges)
            .iter()
            .filter_map(|b| {
                let rate = b.rate()?;
                Some((
                    [(b.lo + b.hi) / 2.0 + dodge * (b.hi - b.lo), 100.0 * rate],
                    format!("{}/{}", b.successes, b.trials),
                ))
            })
            .collect();
        c.line(
            points.iter().map(|p| p.0).collect(),
            Style::new(colour).width(1.5).class("success-curve"),
        );
        // The legend on the markers: a single bin draws no line.
        c.markers(
            points,
            Style::new(colour)
                .class("success-bin")
                .label_below(k % 2 == 1)
                .legend(format!("{}: {ok}/{total} succeeded", t.method)),
        );
    }
    c
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn finds_methods_and_bins_them() {
        let v: Value = serde_json::from_str(
            r#"{"world": "corner",
                "task": {"summary": {"trials": 4}, "trials": [
                    {"rotation_deg": 0.5, "success": true},
                    {"rotation_deg": 1.5, "success": true},
                    {"rotation_deg": 2.5, "success": false},
                    {"rotation_deg": 2.0, "success": true}]},
                "baseline": {"trials": [
                    {"rotation_deg": 0.5, "success": true},
                    {"rotation_deg": 2.5, "success": false}]}}"#,
        )
        .expect("json");
        let t = trials(&v, Measure::Rotation);
        let names: Vec<&str> = t.iter().map(|t| t.method.as_str()).collect();
        assert_eq!(names, ["task", "baseline"]);
        let e = edges(&t, 5);
        assert_eq!(e, vec![0.0, 0.5, 1.0, 1.5, 2.0, 2.5, 3.0]);
        let b = bins(&t[0], &e);
        // 0.5 → [0.5, 1), 1.5 → [1.5, 2), 2.0 and 2.5 in their own bins.
        let counts: Vec<usize> = b.iter().map(|b| b.trials).collect();
        assert_eq!(counts, [0, 1, 0, 1, 1, 1]);
        assert_eq!(b[5].rate(), Some(0.0));
        assert_eq!(b[4].rate(), Some(1.0));
    }

    #[test]
    fn reads_the_phd_sim_format() {
        // As src/commands/sim.rs writes it: methods with per-axis rotations.
        let v: Value = serde_json::from_str(
            r#"{"trials": 2, "methods": [
                {"method": "task", "summary": {"trials": 2}, "trials": [
                    {"rotation_deg": [0.1, 0.2, 3.0], "misalignment_rotation_deg": 3.01, "success": true},
                    {"rotation_deg": [0.0, 0.0, 1.0], "misalignment_rotation_deg": 1.0, "success": false}]},
                {"method": "replay", "trials": [
                    {"rotation_deg": [0.0, 0.0, 1.0], "misalignment_rotation_deg": 1.0, "success": false}]}]}"#,
        )
        .expect("json");
        let t = trials(&v, Measure::Rotation);
        assert_eq!(t.len(), 2);
        assert_eq!(t[0].method, "task");
        assert_eq!(t[0].trials, vec![(3.01, true), (1.0, false)]);
        assert_eq!(t[1].method, "replay");
    }

    #[test]
    fn summaries_as_phd_sim_writes_them() {
        let v: Value = serde_json::from_str(
            r#"{"methods": [{"method": "task", "summary": {"trials": 40, "successes": 39,
                "success_rate": 0.975, "success_ci95": [0.871, 0.996],
                "peak_force_max_n": 11.5, "time_median_s": 20.25}, "trials": []},
                {"method": "replay", "summary": null, "trials": []}]}"#,
        )
        .expect("json");
        let s = summaries(&v);
        assert_eq!(s.len(), 1, "a method without a summary is left out");
        assert_eq!(
            s[0],
            ["task", "39/40", "97.5", "87.1 – 99.6", "11.50", "20.25"].map(String::from)
        );
    }

    #[test]
    fn nothing_without_trials() {
        let v: Value = serde_json::from_str(r#"{"task": {"success_rate": 1.0}}"#).expect("json");
        assert!(trials(&v, Measure::Rotation).is_empty());
    }
}
