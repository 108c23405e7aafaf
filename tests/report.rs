//! `phd report` on artefact folders built from the shipped demonstrations:
//! the page is well-formed XML, has one SVG per expected plot, every drawn
//! point lies in its view box, and the drawing's scale, read back from the
//! tick labels alone, gives the plan's path length (recomputed here from the
//! CSV files), the demonstrations' peak force and the script's thresholds.

use phd_analysis::free_space::{guarded_subtask, plan_free_motion, FreeMotionConfig};
use phd_compiler::syntax::ast::{Block, File, Ident, Item, Task, TaskItem};
use phd_compiler::Span;
use quick_xml::events::{BytesStart, Event};
use quick_xml::Reader;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::process::Command;

const EXAMPLES: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/examples");

/// What the test reads out of one `<svg class="plot">`.
#[derive(Debug, Default)]
struct Plot {
    name: String,
    view_box: [f64; 4],
    /// (class, points, stroke width) of every polyline and polygon.
    shapes: Vec<(String, Vec<[f64; 2]>, f64)>,
    /// (class, x1, y1, x2, y2) of every classed line outside the ticks.
    lines: Vec<(String, [f64; 4])>,
    /// Tick marks: axis, pixel position, labelled value.
    ticks: Vec<(String, f64, f64)>,
    /// Texts of markers (`k/n` on the success curve).
    texts: Vec<String>,
}

fn attrs(e: &BytesStart) -> BTreeMap<String, String> {
    e.attributes()
        .map(|a| {
            let a = a.expect("attribute");
            (
                String::from_utf8_lossy(a.key.as_ref()).into_owned(),
                a.unescape_value().expect("attribute value").into_owned(),
            )
        })
        .collect()
}

fn points(text: &str) -> Vec<[f64; 2]> {
    text.split_whitespace()
        .map(|xy| {
            let (x, y) = xy.split_once(',').expect("x,y");
            [x.parse().expect("x"), y.parse().expect("y")]
        })
        .collect()
}

fn num(a: &BTreeMap<String, String>, key: &str) -> f64 {
    a.get(key).and_then(|v| v.parse().ok()).unwrap_or(f64::NAN)
}

/// Parses the whole page with a strict XML reader (matching end tags, no
/// unclosed element) and collects the plots.
fn parse_plots(html: &str) -> Vec<Plot> {
    let mut reader = Reader::from_str(html);
    let mut stack: Vec<String> = Vec::new();
    let mut plots = Vec::new();
    let mut plot: Option<Plot> = None;
    // An open tick group: axis, pixel position, label text.
    let mut tick: Option<(String, f64, String)> = None;
    loop {
        let event = reader.read_event().expect("well-formed XML");
        let (e, empty) = match &event {
            Event::Start(e) => (Some(e.clone()), false),
            Event::Empty(e) => (Some(e.clone()), true),
            Event::Text(t) => {
                let text = t.decode().expect("utf-8");
                if let (Some(t), Some("text")) = (tick.as_mut(), stack.last().map(String::as_str)) {
                    t.2.push_str(&text);
                } else if let (Some(p), Some("text")) =
                    (plot.as_mut(), stack.last().map(String::as_str))
                {
                    p.texts.push(text.into_owned());
                }
                (None, false)
            }
            Event::End(e) => {
                let name = String::from_utf8_lossy(e.name().as_ref()).into_owned();
                assert_eq!(stack.pop().as_deref(), Some(name.as_str()));
                if name == "g" {
                    if let (Some((axis, px, text)), Some(p)) = (tick.take(), plot.as_mut()) {
                        p.ticks
                            .push((axis, px, text.trim().parse().expect("tick value")));
                    }
                }
                if name == "svg" {
                    plots.extend(plot.take());
                }
                (None, false)
            }
            Event::Eof => break,
            _ => (None, false),
        };
        let Some(e) = e else { continue };
        let name = String::from_utf8_lossy(e.name().as_ref()).into_owned();
        let a = attrs(&e);
        let class = a.get("class").cloned().unwrap_or_default();
        match name.as_str() {
            "svg" if class == "plot" => {
                let vb: Vec<f64> = a["viewBox"]
                    .split_whitespace()
                    .map(|v| v.parse().expect("viewBox"))
                    .collect();
                plot = Some(Plot {
                    name: a["data-plot"].clone(),
                    view_box: [vb[0], vb[1], vb[2], vb[3]],
                    ..Plot::default()
                });
            }
            "g" if class == "tick" => {
                tick = Some((a["data-axis"].clone(), f64::NAN, String::new()))
            }
            "line" => {
                if let Some(t) = tick.as_mut() {
                    t.1 = if t.0 == "x" {
                        num(&a, "x1")
                    } else {
                        num(&a, "y1")
                    };
                } else if let (Some(p), false) = (plot.as_mut(), class.is_empty()) {
                    let c = ["x1", "y1", "x2", "y2"].map(|k| num(&a, k));
                    p.lines.push((class, c));
                }
            }
            "polyline" | "polygon" => {
                let p = plot.as_mut().expect("shapes only inside plots");
                let width = a
                    .get("stroke-width")
                    .and_then(|w| w.parse().ok())
                    .unwrap_or(1.0);
                p.shapes.push((class, points(&a["points"]), width));
            }
            _ => {}
        }
        if !empty {
            stack.push(name);
        }
    }
    assert!(stack.is_empty(), "unclosed elements: {stack:?}");
    plots
}

/// The affine map from pixels to data of one axis, fitted to its tick
/// labels: (data per pixel, data at pixel 0). Ticks must lie on one line.
fn axis_map(plot: &Plot, axis: &str) -> (f64, f64) {
    let t: Vec<(f64, f64)> = plot
        .ticks
        .iter()
        .filter(|t| t.0 == axis)
        .map(|t| (t.1, t.2))
        .collect();
    assert!(t.len() >= 2, "{}: {axis} needs two ticks", plot.name);
    let (a, b) = (t[0], t[t.len() - 1]);
    let per_px = (b.1 - a.1) / (b.0 - a.0);
    let at0 = a.1 - per_px * a.0;
    for &(px, v) in &t {
        assert!(
            (at0 + per_px * px - v).abs() < 1e-3 * (b.1 - a.1).abs(),
            "{}: tick {v} off its axis",
            plot.name
        );
    }
    (per_px, at0)
}

fn to_data(plot: &Plot, p: [f64; 2]) -> [f64; 2] {
    let (kx, x0) = axis_map(plot, "x");
    let (ky, y0) = axis_map(plot, "y");
    [x0 + kx * p[0], y0 + ky * p[1]]
}

fn length_in_data(plot: &Plot, pts: &[[f64; 2]]) -> f64 {
    let d: Vec<[f64; 2]> = pts.iter().map(|&p| to_data(plot, p)).collect();
    d.windows(2)
        .map(|w| ((w[1][0] - w[0][0]).powi(2) + (w[1][1] - w[0][1]).powi(2)).sqrt())
        .sum()
}

fn assert_inside_view_boxes(plots: &[Plot]) {
    for p in plots {
        let [x, y, w, h] = p.view_box;
        for (class, pts, _) in &p.shapes {
            for q in pts {
                assert!(
                    q[0] >= x && q[0] <= x + w && q[1] >= y && q[1] <= y + h,
                    "{}: a {class} point {q:?} outside the view box",
                    p.name
                );
            }
        }
    }
}

fn shapes<'a>(p: &'a Plot, class: &str) -> Vec<&'a (String, Vec<[f64; 2]>, f64)> {
    p.shapes.iter().filter(|s| s.0 == class).collect()
}

fn copy_dir(from: &Path, to: &Path) {
    std::fs::create_dir_all(to).expect("mkdir");
    for e in std::fs::read_dir(from).expect("read_dir") {
        let e = e.expect("entry");
        std::fs::copy(e.path(), to.join(e.file_name())).expect("copy");
    }
}

fn demos(dir: &Path) -> Vec<phd_demo::DemoFile> {
    let mut paths: Vec<PathBuf> = std::fs::read_dir(dir)
        .expect("read_dir")
        .map(|e| e.expect("entry").path())
        .filter(|p| p.extension().is_some_and(|x| x == "csv"))
        .collect();
    paths.sort();
    paths
        .iter()
        .map(|p| {
            let text = std::fs::read_to_string(p).expect("csv");
            phd_demo::read_csv(&text, &p.display().to_string()).expect("demo")
        })
        .collect()
}

fn report(dir: &Path) -> (std::process::Output, PathBuf) {
    let out = dir.join("report.html");
    let run = Command::new(env!("CARGO_BIN_EXE_phd"))
        .arg("report")
        .arg(dir)
        .arg("--out")
        .arg(&out)
        .output()
        .expect("run phd");
    (run, out)
}

/// An obstacles2d folder whose task.phd holds the free-motion path in the
/// robot base frame (the world's placement: a half turn and a shift), as
/// `phd demo` writes it. Returns the plan's path length, world frame.
fn obstacles2d_folder(dir: &Path) -> phd_analysis::free_space::FreeMotionPlan {
    copy_dir(
        &Path::new(EXAMPLES).join("demos/obstacles2d"),
        &dir.join("demos"),
    );
    let world_text = std::fs::read_to_string(dir.join("demos/world.toml")).expect("world");
    let world = phd_sim::World::from_toml_str(&world_text, "world.toml").expect("world");
    let demos: Vec<_> = demos(&dir.join("demos"))
        .into_iter()
        .map(|d| d.demonstration)
        .collect();
    let plan = plan_free_motion(&demos, &FreeMotionConfig::default()).expect("plan");
    let mut in_base = plan.clone();
    in_base.path_mm = plan
        .path_mm
        .iter()
        .map(|&p| world.spec.placement.to_base(p))
        .collect();
    let d = Span::DETACHED;
    let file = File {
        leading: Vec::new(),
        task: Some(Task {
            name: Ident {
                name: "obstacles".into(),
                span: d,
            },
            body: Block::new(
                vec![Item::new(
                    TaskItem::Guarded(guarded_subtask(&in_base, "course")),
                    d,
                )],
                d,
            ),
            span: d,
        }),
        trailing: Vec::new(),
        span: d,
    };
    std::fs::write(dir.join("task.phd"), phd_compiler::printer::print(&file)).expect("task");
    plan
}

#[test]
fn obstacles2d_report_draws_the_path_to_scale() {
    let tmp = tempfile::tempdir().expect("tempdir");
    let dir = tmp.path();
    let plan = obstacles2d_folder(dir);
    let (run, out) = report(dir);
    assert!(
        run.status.success(),
        "{}",
        String::from_utf8_lossy(&run.stderr)
    );
    let html = std::fs::read_to_string(&out).expect("report");
    let plots = parse_plots(&html);
    let names: Vec<&str> = plots.iter().map(|p| p.name.as_str()).collect();
    let mut expected = vec!["top-view".to_string(), "side-view".to_string()];
    expected.extend((0..10).map(|i| format!("forces-demo_{i:02}")));
    assert_eq!(names, expected, "no sim.json: no success curve");
    assert_inside_view_boxes(&plots);

    let top = &plots[0];
    assert_eq!(shapes(top, "region").len(), 1, "the obstacle-free region");
    assert_eq!(shapes(top, "demo").len(), 10);
    let path = shapes(top, "plan-path");
    assert_eq!(path.len(), 1);
    // The path's length read off the plot through the tick labels.
    let drawn = length_in_data(top, &path[0].1);
    let truth = plan.evidence.path_length_mm;
    assert!(
        (drawn - truth).abs() < 0.01 * truth,
        "drawn {drawn:.1} mm, plan {truth:.1} mm"
    );
    // The plan itself is shorter than every demonstration as recorded.
    for d in demos(&dir.join("demos")) {
        let s = &d.demonstration.samples;
        let raw: f64 = s
            .windows(2)
            .map(|w| {
                (0..2)
                    .map(|k| (w[1].position_mm[k] - w[0].position_mm[k]).powi(2))
                    .sum::<f64>()
                    .sqrt()
            })
            .sum();
        assert!(truth < raw, "{}: {raw:.1} mm", d.demonstration.name);
    }
    // Ends where the plan ends, in world millimetres.
    let start = to_data(top, path[0].1[0]);
    assert!(
        (start[0] - plan.path_mm[0][0]).abs() < 0.5 && (start[1] - plan.path_mm[0][1]).abs() < 0.5,
        "{start:?}"
    );
    // The band is 2b wide on the same scale.
    let band = shapes(top, "buffer");
    let (per_px, _) = axis_map(top, "x");
    let width_mm = band[0].2 * per_px.abs();
    assert!(
        (width_mm - 2.0 * plan.buffer_mm).abs() < 0.02 * plan.buffer_mm,
        "{width_mm}"
    );
    // task.phd's base-frame path, mapped back, lies on the plan's.
    let script = shapes(top, "script-path");
    assert_eq!(script.len(), 1);
    let s0 = to_data(top, script[0].1[0]);
    assert!(
        (s0[0] - start[0]).abs() < 0.5 && (s0[1] - start[1]).abs() < 0.5,
        "{s0:?} vs {start:?}"
    );
    assert!((length_in_data(top, &script[0].1) - truth).abs() < 0.01 * truth);
}

#[test]
fn corner_report_shows_thresholds_and_contact_changes() {
    let tmp = tempfile::tempdir().expect("tempdir");
    let dir = tmp.path();
    copy_dir(
        &Path::new(EXAMPLES).join("demos/corner"),
        &dir.join("demos"),
    );
    std::fs::copy(
        Path::new(EXAMPLES).join("tasks/corner.phd"),
        dir.join("task.phd"),
    )
    .expect("task");
    // A Monte Carlo result as `phd sim --json` writes it: 40 trials at
    // rotation magnitudes 0, 0.15, …, 5.85 deg; the task fails once (the
    // last), the replay beyond 2 deg.
    let trial = |i: usize, ok: bool| {
        let r = 0.15 * i as f64;
        serde_json::json!({"rotation_deg": [0.0, 0.0, r], "misalignment_rotation_deg": r, "success": ok})
    };
    let sim = serde_json::json!({
        "world": "corner",
        "trials": 40,
        "methods": [
            {"method": "task", "summary": {"trials": 40}, "trials": (0..40).map(|i| trial(i, i != 39)).collect::<Vec<_>>()},
            {"method": "replay", "trials": (0..40).map(|i| trial(i, 0.15 * (i as f64) < 2.0)).collect::<Vec<_>>()},
        ],
    });
    std::fs::write(dir.join("sim.json"), sim.to_string()).expect("sim.json");
    // The analysis's segmentation (as `phd demo` writes analysis.json): the
    // approach from sample 10 (not the truth's 0) to the first contact.
    let labels = |i: usize| -> Vec<u64> {
        let text = std::fs::read_to_string(dir.join(format!("demos/demo_{i:02}.truth.json")))
            .expect("truth");
        let truth: serde_json::Value = serde_json::from_str(&text).expect("json");
        truth["labels"]
            .as_array()
            .expect("labels")
            .iter()
            .filter_map(|l| l.as_u64())
            .collect()
    };
    let first_contact: Vec<usize> = (0..10)
        .map(|i| labels(i).iter().position(|&l| l != 0).expect("a contact"))
        .collect();
    let analysis = serde_json::json!({
        "demonstrations": (0..10).map(|i| format!("demo_{i:02}")).collect::<Vec<_>>(),
        "subtasks": [{"name": "approach", "kind": "free motion",
                      "ranges": first_contact.iter().map(|&k| [10, k]).collect::<Vec<_>>()}],
    });
    std::fs::write(dir.join("analysis.json"), analysis.to_string()).expect("analysis.json");
    let (run, out) = report(dir);
    assert!(
        run.status.success(),
        "{}",
        String::from_utf8_lossy(&run.stderr)
    );
    let html = std::fs::read_to_string(&out).expect("report");
    let plots = parse_plots(&html);
    assert_eq!(plots.len(), 2 + 10 + 1);
    assert_inside_view_boxes(&plots);
    for (i, d) in demos(&dir.join("demos")).iter().enumerate() {
        let p = &plots[2 + i];
        assert_eq!(p.name, format!("forces-demo_{i:02}"));
        // Five subtasks of corner.phd end on a force.
        let thresholds: Vec<_> = p.lines.iter().filter(|l| l.0 == "threshold").collect();
        assert_eq!(thresholds.len(), 5, "{}", p.name);
        let mut values: Vec<f64> = thresholds
            .iter()
            .map(|l| to_data(p, [l.1[0], l.1[1]])[1])
            .collect();
        values.sort_by(f64::total_cmp);
        for (v, want) in values.iter().zip([2.4, 5.8, 6.2, 8.1, 8.4]) {
            assert!(
                (v - want).abs() < 0.02,
                "{}: threshold {v} for {want}",
                p.name
            );
        }
        // The approach's threshold spans its analysed samples (and 0.5 s
        // after, where the contact is felt), and one tick marks its start.
        let t = |k: usize| d.demonstration.samples[k].t_s;
        let approach = thresholds
            .iter()
            .find(|l| (to_data(p, [l.1[0], l.1[1]])[1] - 2.4).abs() < 0.02)
            .expect("approach threshold");
        let from = to_data(p, [approach.1[0], approach.1[1]])[0];
        let to = to_data(p, [approach.1[2], approach.1[3]])[0];
        assert!((from - t(10)).abs() < 0.01, "{}: from {from} s", p.name);
        assert!(
            (to - (t(first_contact[i] - 1) + 0.5)).abs() < 0.01,
            "{}: to {to} s",
            p.name
        );
        let starts: Vec<_> = p.lines.iter().filter(|l| l.0 == "segment-start").collect();
        assert_eq!(starts.len(), 1);
        assert!((to_data(p, [starts[0].1[0], 0.0])[0] - t(10)).abs() < 0.01);
        // One tick per contact-state change of the truth sidecar.
        let changes = labels(i).windows(2).filter(|w| w[0] != w[1]).count();
        assert_eq!(
            p.lines.iter().filter(|l| l.0 == "contact-change").count(),
            changes
        );
        // Peak |f + m g| from the CSV, against the plotted peak.
        let m: f64 = d.metadata["tool_mass_kg"].parse().expect("mass");
        let peak = d
            .demonstration
            .samples
            .iter()
            .map(|s| {
                let f = [s.force_n[0], s.force_n[1], s.force_n[2] - m * 9.81];
                (f[0] * f[0] + f[1] * f[1] + f[2] * f[2]).sqrt()
            })
            .fold(0.0, f64::max);
        let magnitude = shapes(p, "force-magnitude");
        let drawn = magnitude[0]
            .1
            .iter()
            .map(|&q| to_data(p, q)[1])
            .fold(0.0, f64::max);
        assert!(
            (drawn - peak).abs() < 0.01 * peak,
            "{}: {drawn} vs {peak}",
            p.name
        );
    }
    let curve = &plots[12];
    assert_eq!(curve.name, "success-vs-misalignment");
    let lines = shapes(curve, "success-curve");
    assert_eq!(lines.len(), 2);
    // Every trial is counted once: the `k/n` labels add up per method.
    let mut totals = Vec::new();
    for (k, n) in curve.texts.iter().filter_map(|t| t.split_once('/')) {
        if let (Ok(k), Ok(n)) = (k.parse::<usize>(), n.parse::<usize>()) {
            totals.push((k, n));
        }
    }
    let half = totals.len() / 2;
    let sum = |v: &[(usize, usize)]| v.iter().fold((0, 0), |a, b| (a.0 + b.0, a.1 + b.1));
    assert_eq!(sum(&totals[..half]), (39, 40), "task");
    assert_eq!(sum(&totals[half..]), (14, 40), "baseline");
    // The baseline starts at 100 % and ends at 0 %.
    let base = &lines[1].1;
    let first = to_data(curve, base[0])[1];
    let last = to_data(curve, base[base.len() - 1])[1];
    assert!(
        (first - 100.0).abs() < 0.5 && last.abs() < 0.5,
        "{first} {last}"
    );
}

#[test]
fn missing_task_names_the_file() {
    let tmp = tempfile::tempdir().expect("tempdir");
    let dir = tmp.path();
    copy_dir(
        &Path::new(EXAMPLES).join("demos/obstacles2d"),
        &dir.join("demos"),
    );
    let (run, out) = report(dir);
    assert_eq!(run.status.code(), Some(2));
    let err = String::from_utf8_lossy(&run.stderr);
    assert!(
        err.contains(&dir.join("task.phd").display().to_string()),
        "{err}"
    );
    assert!(!out.exists());
}
