//! A recorded demonstration whose force bias at rest drifts over it by
//! more than a learnt force threshold's margin is refused (D0014) by
//! `phd analyze`, naming it; a drift inside the margin is analysed. The
//! margin is read from the script the unchanged set gives: for each
//! `until force … >= T N`, min(T − steady_max, transition_min − T).

use std::path::Path;
use std::process::{Command, Output};

fn analyze(dir: &Path, out: &Path) -> Output {
    Command::new(env!("CARGO_BIN_EXE_phd"))
        .args([
            "analyze",
            dir.to_str().expect("utf-8"),
            "-o",
            out.to_str().expect("utf-8"),
            "--force",
        ])
        .env("LCM_DEFAULT_URL", "memq://")
        .output()
        .expect("phd runs")
}

/// The number before `unit` in `line` (`>= 3.61 N` → 3.61).
fn number_before(line: &str, unit: &str) -> Option<f64> {
    let head = line.split(unit).next()?;
    head.split_whitespace()
        .last()?
        .trim_end_matches(',')
        .parse()
        .ok()
}

/// The smallest force-threshold margin of a script's text, N.
fn smallest_margin_n(script: &str) -> f64 {
    let mut margins = Vec::new();
    for block in script.split("guarded ").skip(1) {
        let find = |key: &str| {
            block
                .lines()
                .find(|l| l.trim_start().starts_with(key))
                .and_then(|l| number_before(l, " N"))
        };
        let threshold = block
            .lines()
            .find(|l| l.contains("until force") && l.contains(">="))
            .and_then(|l| number_before(l.split(">=").nth(1)?, " N"));
        if let (Some(t), Some(s), Some(m)) = (threshold, find("steady_max"), find("transition_min"))
        {
            margins.push((t - s).min(m - t));
        }
    }
    assert!(!margins.is_empty(), "no force threshold in\n{script}");
    margins.into_iter().fold(f64::INFINITY, f64::min)
}

/// The corner set with demo_03 recorded as drifting by `drift_n` along z.
fn drifting_set(tmp: &Path, drift_n: f64) -> std::path::PathBuf {
    let to = tmp.join(format!("drift_{drift_n}"));
    std::fs::create_dir_all(&to).expect("mkdir");
    let from = Path::new(env!("CARGO_MANIFEST_DIR")).join("examples/demos/corner");
    for e in std::fs::read_dir(from).expect("demos") {
        let p = e.expect("entry").path();
        std::fs::copy(&p, to.join(p.file_name().expect("name"))).expect("copy");
    }
    let csv = to.join("demo_03.csv");
    let text = std::fs::read_to_string(&csv).expect("read");
    let header = format!(
        "# bias_n: 0.1,0,0.2\n# bias_after_n: 0.1,0,{}\n",
        0.2 + drift_n
    );
    std::fs::write(&csv, header + &text).expect("write");
    to
}

#[test]
fn a_bias_drift_past_the_smallest_threshold_margin_is_refused() {
    let tmp = tempfile::tempdir().expect("tempdir");
    let clean = drifting_set(tmp.path(), 0.0);
    let out = analyze(&clean, &tmp.path().join("clean.phd"));
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let margin =
        smallest_margin_n(&std::fs::read_to_string(tmp.path().join("clean.phd")).expect("script"));
    assert!(margin > 0.1, "margin {margin}");

    let inside = drifting_set(tmp.path(), 0.9 * margin);
    let out = analyze(&inside, &tmp.path().join("inside.phd"));
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );

    let past = drifting_set(tmp.path(), 1.1 * margin);
    let out = analyze(&past, &tmp.path().join("past.phd"));
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(err.starts_with("error[D0014]: "), "{err}");
    assert!(
        err.contains("demo_03") && err.contains(&format!("{:.2} N", 1.1 * margin)),
        "{err}"
    );
    assert!(!tmp.path().join("past.phd").exists());
}
