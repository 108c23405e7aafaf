//! `phd report` on artefact folders built from the shipped demonstrations:
//! the page is well-formed XML, has one SVG per expected plot, every drawn
//! point lies in its view box, and the drawing's scale, read back from the
//! tick labels alone, gives the plan's path length (recomputed here from the
//! CSV files), the demonstrations' peak force and the script's thresholds.

use std::path::Path;

#[path = "report/folders.rs"]
mod folders;
#[path = "report/svg_reader.rs"]
mod svg_reader;
use folders::{copy_dir, demos, free_motion_folder, report, EXAMPLES};
use svg_reader::{
    assert_inside_view_boxes, axis_map, length_in_data, parse_plots, shapes, to_data,
};

#[test]
fn obstacles2d_report_draws_the_path_to_scale() {
    let tmp = tempfile::tempdir().expect("tempdir");
    let dir = tmp.path();
    let plan = free_motion_folder(dir, "obstacles2d", 2.5);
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
    // --svg-dir: the same plots as standalone files.
    for p in &plots {
        let file = std::fs::read_to_string(dir.join(format!("svg/{}.svg", p.name))).expect("svg");
        let alone = parse_plots(&file);
        assert_eq!(alone.len(), 1);
        assert_eq!(alone[0].shapes, p.shapes, "{}", p.name);
    }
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
        serde_json::json!({
            "index": i, "seed": i, "success": ok,
            "misalignment": {"translation_mm": [0.0, 0.0, 0.0], "rotation_deg": [0.0, 0.0, r]},
            "translation_norm_mm": 0.0, "rotation_angle_deg": r,
            "outcome": "done", "goal_error_mm": 0.0, "end_mm": [0.0, 0.0, 0.0],
            "peak_force_n": 1.0, "peak_constraint_force_n": 1.0,
            "peak_cycle_constraint_force_n": 1.0, "peak_during": "", "time_s": 1.0,
            "cycles": 1000,
        })
    };
    let sim = serde_json::json!({
        "script": "task.phd", "task": "corner", "world": "corner",
        "placement": {"origin_mm": [0.0, 0.0, 0.0], "yaw_deg": 0.0},
        "trials": 40, "seed": 0, "rate_hz": 1000.0, "success_definition": "",
        "goal_tolerance_mm": 3.0, "f_max_n": null, "f_max_from_evidence": false,
        "misalignment_range": {"from": "world", "translation_mm": [[0.0, 0.0], [0.0, 0.0], [0.0, 0.0]],
                               "rotation_deg": [[0.0, 0.0], [0.0, 0.0], [0.0, 6.0]]},
        "methods": [
            {"method": "task", "summary": null, "trials": (0..40).map(|i| trial(i, i != 39)).collect::<Vec<_>>()},
            {"method": "replay", "summary": null, "trials": (0..40).map(|i| trial(i, 0.15 * (i as f64) < 2.0)).collect::<Vec<_>>()},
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
        "script": "task.phd",
        "demonstrations": (0..10).map(|i| format!("demo_{i:02}")).collect::<Vec<_>>(),
        "envelope": {"force_max_n": 16.0, "speed_max_mm_s": 100.0},
        "subtasks": [{"name": "approach", "kind": "free motion", "termination": "",
                      "speed_mm_s": 50.0,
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
    // The script's force thresholds, read from its text.
    let script = std::fs::read_to_string(dir.join("task.phd")).expect("task");
    let force = regex::Regex::new(r"until force along [^>]*> ([0-9.]+) N").expect("regex");
    let mut wanted: Vec<f64> = force
        .captures_iter(&script)
        .map(|c| c[1].parse().expect("threshold"))
        .collect();
    // The first is the approach's (the first subtask).
    let approach_n = wanted[0];
    wanted.sort_by(f64::total_cmp);
    assert!(
        wanted.len() >= 3,
        "corner.phd ends several subtasks on a force"
    );
    for (i, d) in demos(&dir.join("demos")).iter().enumerate() {
        let p = &plots[2 + i];
        assert_eq!(p.name, format!("forces-demo_{i:02}"));
        // One threshold per `until force … > X N` of the script, at X.
        let thresholds: Vec<_> = p.lines.iter().filter(|l| l.0 == "threshold").collect();
        assert_eq!(thresholds.len(), wanted.len(), "{}", p.name);
        let mut values: Vec<f64> = thresholds
            .iter()
            .map(|l| to_data(p, [l.1[0], l.1[1]])[1])
            .collect();
        values.sort_by(f64::total_cmp);
        for (v, want) in values.iter().zip(&wanted) {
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
            .find(|l| (to_data(p, [l.1[0], l.1[1]])[1] - approach_n).abs() < 0.02)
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
        let m: f64 = d.metadata.tool_mass_kg.expect("mass");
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

#[test]
fn bad_inputs_name_the_file_and_line() {
    let tmp = tempfile::tempdir().expect("tempdir");
    let dir = tmp.path();
    copy_dir(
        &Path::new(EXAMPLES).join("demos/obstacles2d"),
        &dir.join("demos"),
    );
    // A buffer without its unit, on line 3.
    std::fs::write(
        dir.join("task.phd"),
        "task t {\n  guarded a {\n    path [[0, 0, 0], [1, 1, 1]] mm buffer 2.5\n  }\n}\n",
    )
    .expect("task");
    let (run, _) = report(dir);
    assert_eq!(run.status.code(), Some(2));
    let err = String::from_utf8_lossy(&run.stderr);
    let task = dir.join("task.phd").display().to_string();
    assert!(err.contains(&format!("error[E0201]: {task}:3:")), "{err}");
    // A valid script, but sim.json cut short.
    std::fs::write(
        dir.join("task.phd"),
        "task t {\n  guarded a {\n    path [[0, 0, 0], [1, 1, 1]] mm buffer 2.5 mm\n  }\n}\n",
    )
    .expect("task");
    std::fs::write(dir.join("sim.json"), "{\"methods\": [\n").expect("sim.json");
    let (run, out) = report(dir);
    assert_eq!(run.status.code(), Some(2));
    let err = String::from_utf8_lossy(&run.stderr);
    let sim = dir.join("sim.json").display().to_string();
    assert!(err.contains(&sim) && err.contains("line 2"), "{err}");
    assert!(!out.exists());
}

#[test]
fn obstacles3d_views_keep_the_scale_of_the_spatial_path() {
    let tmp = tempfile::tempdir().expect("tempdir");
    let dir = tmp.path();
    let plan = free_motion_folder(dir, "obstacles3d", 0.5);
    assert!(!plan.planar);
    let (run, out) = report(dir);
    assert!(
        run.status.success(),
        "{}",
        String::from_utf8_lossy(&run.stderr)
    );
    let plots = parse_plots(&std::fs::read_to_string(&out).expect("report"));
    assert_eq!(plots.len(), 2 + 15);
    assert_inside_view_boxes(&plots);
    // Each view shows the path's projection on its two axes.
    for (p, (u, v)) in plots[..2].iter().zip([(0, 1), (0, 2)]) {
        assert!(shapes(p, "region").is_empty(), "no planar region in 3D");
        let path = shapes(p, "plan-path");
        let projected: f64 = plan
            .path_mm
            .windows(2)
            .map(|w| ((w[1][u] - w[0][u]).powi(2) + (w[1][v] - w[0][v]).powi(2)).sqrt())
            .sum();
        let drawn = length_in_data(p, &path[0].1);
        assert!(
            (drawn - projected).abs() < 0.01 * projected,
            "{}: drawn {drawn:.1} mm, projected plan {projected:.1} mm",
            p.name
        );
        let (per_px, _) = axis_map(p, "x");
        let band_mm = shapes(p, "buffer")[0].2 * per_px.abs();
        assert!(
            (band_mm - 1.0).abs() < 0.05,
            "{}: band {band_mm} mm",
            p.name
        );
    }
}
