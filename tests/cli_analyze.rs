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
