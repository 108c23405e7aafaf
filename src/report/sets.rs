//! The page of a `phd eval --json` report: how success spreads over fresh
//! demonstration sets. Each set's task success rate, sets sorted from the
//! worst up, beside its replay baseline, with the 95 % line a set must
//! reach; then the pooled figures and every set that did not analyse or
//! check, with why.

use std::fmt::Write as _;

use phd_eval::sets::{SetOutcome, SetsReport};
use phd_sim::plot::chart::{escape, Chart, Style};

/// One method's per-set success rates, %, sorted ascending, and the sets'
/// indices in that order.
pub fn sorted_rates(report: &SetsReport, replay: bool) -> Vec<(usize, f64)> {
    let mut rates: Vec<(usize, f64)> = report
        .sets
        .iter()
        .filter_map(|s| match &s.outcome {
            SetOutcome::Evaluated {
                task, replay: r, ..
            } => {
                let summary = if replay { r.as_ref()? } else { task };
                (summary.trials > 0).then(|| {
                    (
                        s.index,
                        100.0 * summary.successes as f64 / summary.trials as f64,
                    )
                })
            }
            _ => None,
        })
        .collect();
    rates.sort_by(|a, b| a.1.total_cmp(&b.1).then(a.0.cmp(&b.0)));
    rates
}

/// The chart: per method, success rate against the set's rank (worst
/// first), so the sets below 95 % are the left end at a glance.
pub fn chart(report: &SetsReport) -> Chart {
    let mut c = Chart::new(
        "success-over-sets",
        "success per demonstration set, worst first",
        "set, in order of its success rate",
        "success rate (%)",
    );
    c.height_px = 360.0;
    c.y_include = vec![0.0, 100.0];
    let n = report.sets.len().max(1) as f64;
    c.x_include = vec![0.0, n + 1.0];
    c.hline(
        [0.0, n + 1.0],
        95.0,
        "95 %",
        Style::new("#888").dashed("4 3"),
    );
    for (replay, colour, method) in [(false, "#1f5fd0", "task"), (true, "#d62728", "replay")] {
        let rates = sorted_rates(report, replay);
        if rates.is_empty() {
            continue;
        }
        let below = rates.iter().filter(|r| r.1 < 95.0).count();
        let points: Vec<([f64; 2], String)> = rates
            .iter()
            .enumerate()
            .map(|(k, (index, rate))| ([k as f64 + 1.0, *rate], format!("{index}")))
            .collect();
        c.line(
            points.iter().map(|p| p.0).collect(),
            Style::new(colour).width(1.5).class("sets-curve"),
        );
        c.markers(
            points,
            Style::new(colour).class("set").legend(format!(
                "{method}: {} sets, {below} below 95 %",
                rates.len()
            )),
        );
    }
    c
}

fn pooled(p: &Option<phd_eval::sets::Pooled>) -> String {
    p.as_ref().map_or("–".into(), |p| {
        format!(
            "{}/{} ({:.1} %, 95 % CI {:.1}–{:.1} %)",
            p.successes,
            p.trials,
            100.0 * p.successes as f64 / p.trials.max(1) as f64,
            100.0 * p.success_ci95[0],
            100.0 * p.success_ci95[1]
        )
    })
}

/// The page; `source` names the JSON file it was read from.
pub fn page(report: &SetsReport, source: &str) -> String {
    let r = &report.run;
    let t = &report.totals;
    let mut out = String::new();
    let _ = writeln!(
        out,
        r#"<!DOCTYPE html>
<html lang="en">
<head><meta charset="utf-8"/><title>phd eval: {world}</title><style>body{{font-family:sans-serif;margin:1.5em;max-width:1000px;color:#222}}td,th{{padding:2px 8px;text-align:left}}</style></head>
<body>
<h1>{world}: {sets} fresh demonstration sets</h1>
<p>From {src}: sets of {demos} demonstrations from seed {seed}, {trials} trials of each script and of its replay baseline.</p>
<table>
<tr><th>sets that analyse and check</th><td>{evaluated}/{total}</td></tr>
<tr><th>sets at ≥ 95 %</th><td>{ok}/{evaluated}</td></tr>
<tr><th>task, pooled</th><td>{task}</td></tr>
<tr><th>replay, pooled</th><td>{replay}</td></tr>
<tr><th>worst set</th><td>{worst}</td></tr>
</table>"#,
        world = escape(&r.world),
        sets = report.sets.len(),
        src = escape(source),
        demos = r.demonstrations,
        seed = r.seed,
        trials = r.trials,
        evaluated = t.evaluated,
        total = report.sets.len(),
        ok = t.sets_at_least_95_percent,
        task = pooled(&t.task),
        replay = pooled(&t.replay),
        worst = t.worst_set.map_or("–".into(), |w| format!(
            "set {w} at {:.0} %",
            100.0 * t.worst_rate.unwrap_or(0.0)
        )),
    );
    out.push_str(&chart(report).svg());
    out.push_str(
        "<p>Each marker is one set (labelled by its index; seed = first seed + index).</p>\n",
    );
    failures(&mut out, report);
    out.push_str("</body>\n</html>\n");
    out
}

fn failures(out: &mut String, report: &SetsReport) {
    let failed: Vec<(usize, String)> = report
        .sets
        .iter()
        .filter_map(|s| match &s.outcome {
            SetOutcome::NotAnalysed { why } => Some((s.index, why.clone())),
            SetOutcome::NotChecked { diagnostics } => Some((s.index, diagnostics.join("; "))),
            SetOutcome::Evaluated { .. } | SetOutcome::Checked => None,
        })
        .collect();
    if failed.is_empty() {
        return;
    }
    out.push_str("<h2>Sets that did not analyse or check</h2>\n<table>\n");
    for (index, why) in failed {
        let _ = writeln!(out, "<tr><td>{index}</td><td>{}</td></tr>", escape(&why));
    }
    out.push_str("</table>\n");
}

#[cfg(test)]
mod tests {
    use super::*;
    use phd_eval::sets::{SetResult, SetsRun};
    use phd_eval::statistics::Summary;

    fn summary(successes: usize, trials: usize) -> Summary {
        Summary {
            trials,
            successes,
            success_ci95: [0.0, 1.0],
            peak_force_median_n: 1.0,
            peak_force_max_n: 1.0,
            peak_constraint_force_median_n: 1.0,
            peak_constraint_force_max_n: 1.0,
            time_median_s: 1.0,
        }
    }

    fn report() -> SetsReport {
        let set = |index: usize, outcome| SetResult {
            index,
            seed: 1000 + index as u64,
            trial_seed: 0,
            outcome,
        };
        let evaluated = |task: usize, replay: usize| SetOutcome::Evaluated {
            task: summary(task, 10),
            replay: Some(summary(replay, 10)),
            no_replay: None,
        };
        SetsReport::new(
            SetsRun {
                world: "lid_on_box".into(),
                demonstrations: 10,
                trials: 10,
                seed: 1000,
                sets: 4,
                world_range: false,
            },
            None,
            vec![
                set(0, evaluated(10, 2)),
                set(1, evaluated(3, 0)),
                set(
                    2,
                    SetOutcome::NotAnalysed {
                        why: "a <hole>".into(),
                    },
                ),
                set(3, evaluated(7, 9)),
            ],
        )
    }

    #[test]
    fn sets_sorted_worst_first_with_their_indices() {
        let r = report();
        assert_eq!(
            sorted_rates(&r, false),
            vec![(1, 30.0), (3, 70.0), (0, 100.0)]
        );
        assert_eq!(sorted_rates(&r, true), vec![(1, 0.0), (0, 20.0), (3, 90.0)]);
    }

    #[test]
    fn page_draws_one_marker_per_evaluated_set_and_lists_the_failed() {
        let page = page(&report(), "eval.json");
        // Three sets per method, each drawn once.
        assert_eq!(page.matches("class=\"set\"").count(), 6, "{page}");
        assert!(page.contains("task: 3 sets, 2 below 95 %"));
        assert!(page.contains("a &lt;hole&gt;"));
        assert!(page.contains("3/4"));
    }
}
