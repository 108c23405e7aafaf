//! The page: a summary (demonstrations, subtasks with their termination
//! types, path length against the demonstrations), then the plots. Written
//! as well-formed XML (polyglot HTML5) so that any XML parser reads it.

use super::success;
use super::{forces, polyline_mm, views, Artefacts, FreeMotion};
use phd_compiler::plan::{Motion, PointFrame, Subtask, Termination};
use phd_sim::plot::chart::{escape, Chart};
use std::fmt::Write;

const STYLE: &str = "body{font-family:sans-serif;margin:1.5em;max-width:1000px;color:#222}\
table{border-collapse:collapse;margin:0.6em 0 1.2em}\
td,th{border:1px solid #bbb;padding:2px 8px;text-align:left;font-size:13px}\
th{background:#eee}td.n{text-align:right}svg{display:block;margin:0.5em 0}\
p.note{color:#a33}";

fn vector(v: &impl std::ops::Index<usize, Output = f64>) -> String {
    format!("[{:.2}, {:.2}, {:.2}]", v[0], v[1], v[2])
}

/// A termination as written, and its type (thesis §5.2: type 1 ends on a
/// sensed event, type 2 on position).
fn termination(t: &Termination) -> (String, &'static str) {
    let (text, kind) = termination_text(t);
    match t {
        Termination::Force {
            after_mm: Some(a), ..
        }
        | Termination::Velocity {
            after_mm: Some(a), ..
        } => (format!("{text} after {a} mm"), kind),
        _ => (text, kind),
    }
}

fn termination_text(t: &Termination) -> (String, &'static str) {
    let sym = forces::comparison_symbol;
    match t {
        Termination::Force {
            direction: Some(d),
            comparison,
            threshold_n,
            ..
        } => (
            format!(
                "force along {} {} {threshold_n} N",
                vector(d),
                sym(*comparison)
            ),
            "type 1 (force)",
        ),
        Termination::Force {
            direction: None,
            comparison,
            threshold_n,
            ..
        } => (
            format!("|force| {} {threshold_n} N", sym(*comparison)),
            "type 1 (force)",
        ),
        Termination::Velocity {
            direction,
            comparison,
            threshold_mm_s,
            ..
        } => (
            match direction {
                Some(d) => format!(
                    "velocity along {} {} {threshold_mm_s} mm/s",
                    vector(d),
                    sym(*comparison)
                ),
                None => format!("speed {} {threshold_mm_s} mm/s", sym(*comparison)),
            },
            "type 1 (velocity)",
        ),
        Termination::Distance {
            comparison,
            threshold_mm,
        } => (
            format!("distance {} {threshold_mm} mm", sym(*comparison)),
            "type 2 (distance)",
        ),
        Termination::Time {
            comparison,
            threshold_s,
        } => (format!("time {} {threshold_s} s", sym(*comparison)), "time"),
        Termination::Within {
            center_mm,
            radius_mm,
        } => (
            format!("within {radius_mm} mm of {} mm", vector(center_mm)),
            "type 2 (target region)",
        ),
    }
}

fn motion(s: &Subtask) -> String {
    match &s.motion {
        Motion::Hold => "hold".into(),
        Motion::Path {
            frame,
            points_mm,
            buffer_mm,
        } => {
            let length = polyline_mm(
                &points_mm
                    .iter()
                    .map(|p| [p.x, p.y, p.z])
                    .collect::<Vec<_>>(),
            );
            let frame = match frame {
                PointFrame::World => "",
                PointFrame::Constraint => " in the constraint frame",
            };
            format!(
                "path{frame}: {} points, {length:.1} mm, buffer {buffer_mm} mm",
                points_mm.len()
            )
        }
        Motion::Along { direction } => format!("along {}", vector(direction)),
        Motion::To { point_mm, .. } => format!("to {} mm", vector(point_mm)),
    }
}

fn row(out: &mut String, cells: &[String]) {
    out.push_str("<tr>");
    for c in cells {
        let numeric = c.parse::<f64>().is_ok();
        let _ = write!(
            out,
            "<td{}>{}</td>",
            if numeric { r#" class="n""# } else { "" },
            escape(c)
        );
    }
    out.push_str("</tr>\n");
}

fn header(out: &mut String, id: &str, cells: &[&str]) {
    let _ = write!(out, r#"<table id="{id}"><tr>"#);
    for c in cells {
        let _ = write!(out, "<th>{}</th>", escape(c));
    }
    out.push_str("</tr>\n");
}

fn demos_table(out: &mut String, a: &Artefacts) {
    header(
        out,
        "demonstrations",
        &[
            "demonstration",
            "samples",
            "duration (s)",
            "length (mm)",
            "peak |f| (N)",
            "misalignment (truth)",
        ],
    );
    for d in &a.demos {
        let s = &d.file.demonstration.samples;
        let g = d.gravity;
        let peak = s
            .iter()
            .map(|s| g.contact_force(s.force_n).norm())
            .fold(0.0, f64::max);
        let length = polyline_mm(&s.iter().map(|s| s.position_mm).collect::<Vec<_>>());
        let duration = s.last().map_or(0.0, |l| l.t_s) - s.first().map_or(0.0, |f| f.t_s);
        let m = d.truth.as_ref().map_or_else(
            || "–".to_string(),
            |t| {
                let [x, y, z] = t.misalignment.translation_mm;
                let [a, b, c] = t.misalignment.rotation_deg;
                format!("[{x:.1}, {y:.1}, {z:.1}] mm, [{a:.2}, {b:.2}, {c:.2}] deg")
            },
        );
        row(
            out,
            &[
                d.name().to_string(),
                s.len().to_string(),
                format!("{duration:.2}"),
                format!("{length:.1}"),
                format!("{peak:.2}"),
                m,
            ],
        );
    }
    out.push_str("</table>\n");
}

fn subtasks_table(out: &mut String, a: &Artefacts) {
    header(
        out,
        "subtasks",
        &["#", "subtask", "motion", "until", "termination type"],
    );
    for (k, s) in a.subtasks().iter().enumerate() {
        let ends: Vec<(String, &str)> = s.until.iter().map(termination).collect();
        let (until, kinds) = if ends.is_empty() {
            ("end of motion".to_string(), "end of motion".to_string())
        } else {
            (
                ends.iter()
                    .map(|e| e.0.clone())
                    .collect::<Vec<_>>()
                    .join(" or "),
                ends.iter().map(|e| e.1).collect::<Vec<_>>().join(", "),
            )
        };
        row(
            out,
            &[(k + 1).to_string(), s.name.clone(), motion(s), until, kinds],
        );
    }
    out.push_str("</table>\n");
}

fn path_table(out: &mut String, a: &Artefacts, fm: &FreeMotion) {
    let Some(plan) = &fm.plan else {
        return;
    };
    let e = &plan.evidence;
    header(out, "path", &["quantity", "value"]);
    let mut rows = vec![
        (
            "planned path (recomputed), mm",
            format!("{:.1}", e.path_length_mm),
        ),
        (
            "shortest demonstration (fit), mm",
            format!("{:.1}", e.shortest_demo_mm),
        ),
        (
            "mean demonstration (fit), mm",
            format!("{:.1}", e.mean_demo_mm),
        ),
        (
            "path / shortest demonstration",
            format!("{:.3}", e.path_length_mm / e.shortest_demo_mm),
        ),
        (
            "path / mean demonstration",
            format!("{:.3}", e.path_length_mm / e.mean_demo_mm),
        ),
        (
            "least clearance to the region boundary, mm",
            format!("{:.2}", e.min_clearance_mm),
        ),
        ("buffer, mm", format!("{}", plan.buffer_mm)),
        ("loops removed (eq. 2.2)", e.loops_removed.to_string()),
        (
            "analysis",
            if plan.planar {
                "planar (§2.2)"
            } else {
                "spatial (App. III)"
            }
            .to_string(),
        ),
    ];
    if let Some(Motion::Path { points_mm, .. }) = a.subtasks().iter().map(|s| &s.motion).find(|m| {
        matches!(
            m,
            Motion::Path {
                frame: PointFrame::World,
                ..
            }
        )
    }) {
        let p: Vec<[f64; 3]> = points_mm.iter().map(|p| [p.x, p.y, p.z]).collect();
        rows.insert(
            1,
            ("path in task.phd, mm", format!("{:.1}", polyline_mm(&p))),
        );
    }
    for (k, v) in rows {
        row(out, &[k.to_string(), v]);
    }
    out.push_str("</table>\n");
}

fn success_section(out: &mut String, a: &Artefacts, plots: &mut Plots) {
    out.push_str("<h2>Success against misalignment</h2>\n");
    let Some((file, value)) = &a.sim else {
        out.push_str(
            "<p>No sim.json in the folder: run <code>phd sim</code> to add the curve.</p>\n",
        );
        return;
    };
    let summaries = success::summaries(value);
    if !summaries.is_empty() {
        header(
            out,
            "methods",
            &[
                "method",
                "successes",
                "success rate (%)",
                "95 % interval (%)",
                "peak force, max (N)",
                "time, median (s)",
            ],
        );
        for s in &summaries {
            row(out, s);
        }
        out.push_str("</table>\n");
    }
    let measure = success::measure(value);
    let all = success::trials(value, measure);
    if all.is_empty() {
        let _ = writeln!(out, r#"<p class="note">{}: no trials.</p>"#, escape(file));
        return;
    }
    let edges = success::edges(&all, 6);
    plots.add(out, &success::chart(&all, &edges, measure));
    header(
        out,
        "success-bins",
        &[
            measure.column(),
            "method",
            "trials",
            "successes",
            "rate (%)",
        ],
    );
    for t in &all {
        for b in success::bins(t, &edges) {
            row(
                out,
                &[
                    format!("{} – {}", b.lo, b.hi),
                    t.method.clone(),
                    b.trials.to_string(),
                    b.successes.to_string(),
                    b.rate().map_or("–".into(), |r| format!("{:.1}", 100.0 * r)),
                ],
            );
        }
    }
    out.push_str("</table>\n");
}

/// Every plot of the page, by name, as standalone SVG documents.
#[derive(Debug, Default)]
pub struct Plots(pub Vec<(String, String)>);

impl Plots {
    /// Draws `chart` into the page and keeps its SVG.
    fn add(&mut self, page: &mut String, chart: &Chart) {
        let svg = chart.svg();
        page.push_str(&svg);
        self.0.push((chart.name.clone(), svg));
    }
}

/// The HTML page, and its plots.
pub fn page(a: &Artefacts, fm: &FreeMotion) -> (String, Plots) {
    let mut out = String::new();
    let mut plots = Plots::default();
    let _ = writeln!(
        out,
        r#"<!DOCTYPE html>
<html lang="en">
<head><meta charset="utf-8"/><title>phd report: {}</title><style>{STYLE}</style></head>
<body>
<h1>Task {} from {}</h1>
<p>{} demonstrations, {} subtasks in {}{}.</p>"#,
        escape(&a.plan.task),
        escape(&a.plan.task),
        escape(&a.dir),
        a.demos.len(),
        a.subtasks().len(),
        escape(&a.task_file),
        a.sim.as_ref().map_or(String::new(), |(f, _)| format!(
            ", Monte Carlo result {}",
            escape(f)
        ))
    );
    out.push_str("<h2>Summary</h2>\n");
    demos_table(&mut out, a);
    subtasks_table(&mut out, a);
    path_table(&mut out, a, fm);
    out.push_str("<h2>Demonstrations, obstacle-free region and path</h2>\n");
    if let Some(e) = &fm.error {
        let _ = writeln!(out, r#"<p class="note">{}</p>"#, escape(e));
    }
    let _ = writeln!(
        out,
        "<p>World frame. The region and path are recomputed from the free-motion samples of each demonstration, taken from {}; the dashed orange line is the path of the script, mapped from the robot base frame.</p>",
        fm.samples_from
    );
    plots.add(&mut out, &views::view(a, fm, 0, 1));
    plots.add(&mut out, &views::view(a, fm, 0, 2));
    out.push_str("<h2>Force profiles</h2>\n<p>Contact force with the tool weight removed, in the robot base frame (the script's). Dashed: the termination thresholds of the subtasks, over the samples of each subtask (as analysis.json segments them, else the truth's contact state); dotted numbers: where the analysis starts each subtask; grey: contact-state changes of the ground truth.</p>\n");
    for i in 0..a.demos.len() {
        plots.add(&mut out, &forces::profile(a, i));
    }
    success_section(&mut out, a, &mut plots);
    out.push_str("</body>\n</html>\n");
    (out, plots)
}
