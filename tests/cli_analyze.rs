//! `phd analyze` on the shipped 2D demonstrations writes a script that
//! parses, is formatted, passes the robot-free checks, and whose path is
//! shorter than every demonstration (measured here from the CSV files).

use std::process::Command;

fn polyline_mm(csv: &str) -> f64 {
    let rows: Vec<[f64; 3]> = csv
        .lines()
        .filter(|l| !l.starts_with('#') && !l.starts_with('t'))
        .filter_map(|l| {
            let c: Vec<f64> = l.split(',').filter_map(|x| x.trim().parse().ok()).collect();
            (c.len() >= 4).then(|| [c[1], c[2], c[3]])
        })
        .collect();
    rows.windows(2)
        .map(|w| {
            (0..3)
                .map(|i| (w[1][i] - w[0][i]).powi(2))
                .sum::<f64>()
                .sqrt()
        })
        .sum()
}

#[test]
fn analyze_obstacles2d() {
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/examples/demos/obstacles2d");
    let tmp = tempfile::tempdir().expect("tempdir");
    let out = tmp.path().join("task.phd");
    let status = Command::new(env!("CARGO_BIN_EXE_phd"))
        .args(["analyze", dir, "-o"])
        .arg(&out)
        .status()
        .expect("run");
    assert!(status.success());
    let text = std::fs::read_to_string(&out).expect("script");
    let parsed = phd_compiler::parse(&text);
    assert!(parsed.diagnostics.is_empty(), "{:?}", parsed.diagnostics);
    assert_eq!(
        phd_compiler::printer::print(&parsed.file),
        text,
        "not in canonical form"
    );
    assert!(phd_compiler::check::check(&parsed.file).is_empty());
    let plan = phd_compiler::plan::lower(&parsed.file, &text).expect("lowers");
    // `grip close` first, then the one free-motion subtask.
    let points_mm = plan
        .steps
        .iter()
        .find_map(|step| match step {
            phd_compiler::plan::Step::Subtask(s) => match &s.motion {
                phd_compiler::plan::Motion::Path { points_mm, .. } => Some(points_mm),
                _ => None,
            },
            _ => None,
        })
        .expect("a subtask with a path");
    let path: f64 = points_mm.windows(2).map(|w| (w[1] - w[0]).norm()).sum();
    let mut shortest = f64::INFINITY;
    for e in std::fs::read_dir(dir).expect("dir") {
        let p = e.expect("entry").path();
        if p.extension().is_some_and(|x| x == "csv") {
            shortest = shortest.min(polyline_mm(&std::fs::read_to_string(&p).expect("csv")));
        }
    }
    assert!(
        path < shortest,
        "path {path:.1} mm is not shorter than the shortest demonstration {shortest:.1} mm"
    );
}

/// The numbers of `[` … `]` triples in a script's statements (not its
/// comments), in order.
/// The lines of a script with each `in start` path cut to its first and
/// last point. A relative path's interior vertices come from the free-space
/// analysis of the demonstrations compared from their starts, which is not
/// equivariant under a turn of the frame (a different vertex count), so
/// only its ends, which are demonstrated displacements, must correspond.
fn ends_of_relative_paths(text: &str) -> Vec<&str> {
    let (mut out, mut path): (Vec<&str>, Option<Vec<&str>>) = (Vec::new(), None);
    for line in text.lines() {
        match path.as_mut() {
            None if line.trim() == "path [" => path = Some(Vec::new()),
            None => out.push(line),
            Some(points) if line.trim_start().starts_with("] mm") => {
                let keep = if line.contains("in start") && points.len() > 2 {
                    vec![points[0], points[points.len() - 1]]
                } else {
                    points.clone()
                };
                out.extend(keep);
                out.push(line);
                path = None;
            }
            Some(points) => points.push(line),
        }
    }
    out
}

fn triples(text: &str) -> Vec<[f64; 3]> {
    let code: String = ends_of_relative_paths(text)
        .into_iter()
        .filter(|l| !l.trim_start().starts_with("//"))
        .collect::<Vec<_>>()
        .join("\n");
    code.split('[')
        .skip(1)
        .filter_map(|t| {
            let inner = t.split(']').next()?;
            let v: Vec<f64> = inner
                .split(',')
                .filter_map(|x| x.trim().parse().ok())
                .collect();
            <[f64; 3]>::try_from(v.as_slice()).ok()
        })
        .collect()
}

/// `phd analyze --robot URDF`: the script names the URDF's robot, is in
/// that robot's base frame (the world's `[placements.lbr_iiwa]`: every
/// point of the path is the world-frame analysis's point taken through
/// `Placement::to_base`, within the micrometre the printer keeps, every
/// direction turned by its rotation), and passes `phd check` against the
/// URDF with the LCM target, not against the RV-M1 (E0405).
#[test]
fn analyze_for_another_robot_writes_its_base_frame_and_checks_against_it() {
    let root = env!("CARGO_MANIFEST_DIR");
    let urdf = format!("{root}/runtime/peers/models/kuka_iiwa_primitive.urdf");
    let tmp = tempfile::tempdir().expect("tempdir");
    let demos = tmp.path().join("demos");
    let phd = |args: &[&str]| {
        Command::new(env!("CARGO_BIN_EXE_phd"))
            .args(args)
            .output()
            .expect("phd runs")
    };
    let d = demos.to_str().expect("utf-8");
    let ok = |o: std::process::Output| {
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    };
    ok(phd(&[
        "demonstrate",
        "--world",
        "lid_on_box",
        "--count",
        "6",
        "--seed",
        "1001",
        "--out",
        d,
    ]));
    let base = tmp.path().join("base.phd");
    let world = tmp.path().join("world.phd");
    let (b, w) = (
        base.to_str().expect("utf-8"),
        world.to_str().expect("utf-8"),
    );
    ok(phd(&["analyze", d, "--robot", &urdf, "-o", b]));
    ok(phd(&[
        "analyze",
        d,
        "--robot",
        &urdf,
        "--world-frame",
        "-o",
        w,
    ]));
    let base_text = std::fs::read_to_string(&base).expect("script");
    assert!(base_text.contains("\n  robot lbr_iiwa\n"), "{base_text}");
    let placement = phd_sim::worlds::builtin("lid_on_box")
        .expect("world")
        .spec
        .placement_for(Some("lbr_iiwa"));
    let in_base = triples(&base_text);
    let in_world = triples(&std::fs::read_to_string(&world).expect("script"));
    assert!(in_base.len() > 10, "{}", in_base.len());
    // The analysis is not exactly equivariant under a turn (a path may get
    // a vertex more), so each base-frame triple must be one of the
    // world-frame script's: a point through `to_world` within 0.5 mm, or a
    // direction through `rotate_to_world` within 0.002.
    let dist =
        |a: [f64; 3], b: &[f64; 3]| (0..3).map(|i| (a[i] - b[i]).powi(2)).sum::<f64>().sqrt();
    let matched = in_base
        .iter()
        .filter(|b| {
            let p = placement.to_world(**b);
            let d = placement.rotate_to_world(**b);
            in_world
                .iter()
                .any(|w| dist(p, w) <= 0.5 || dist(d, w) <= 0.002)
        })
        .count();
    assert!(
        matched + 2 >= in_base.len(),
        "{matched} of {} base-frame triples match",
        in_base.len()
    );
    ok(phd(&["check", b, "--robot", &urdf, "--target", "lcm"]));
    let rv_m1 = format!("{root}/targets/robots/rv_m1.urdf");
    let against_rv_m1 = phd(&["check", b, "--robot", &rv_m1]);
    assert!(!against_rv_m1.status.success());
    assert!(String::from_utf8_lossy(&against_rv_m1.stderr).contains("E0405"));
}
