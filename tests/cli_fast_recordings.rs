//! `phd analyze` on fast recordings: the 37 Hz corner set of examples/demos
//! resampled (linear interpolation, the same motion and noise) to 1110 Hz
//! and 4 kHz, 28k–110k rows a file, analyses to the script of the 37 Hz
//! set: the same statements, words and units, every number within 2 units
//! or 2 % of the 37 Hz script's, but the free-space path's interior
//! vertices (only its two ends are compared: where the swept region's
//! boundary bends, their count, changes with the sampling).

use phd_demo::{read_csv, write_csv};
use std::path::Path;
use std::process::Command;

fn phd(args: &[&str]) -> (bool, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_phd"))
        .args(args)
        .env("LCM_DEFAULT_URL", "memq://")
        .output()
        .expect("phd");
    (
        out.status.success(),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

/// The set of `from` resampled to `rate_hz` into `to` (CSVs with their
/// metadata, the world; no ground truth, whose labels are per sample).
fn write_resampled(from: &Path, to: &Path, rate_hz: f64) -> usize {
    std::fs::create_dir_all(to).expect("dir");
    std::fs::copy(from.join("world.toml"), to.join("world.toml")).expect("world");
    let mut rows = 0;
    for path in phd::fuzz::files_in(from, "csv").expect("csvs") {
        let name = path
            .file_name()
            .expect("name")
            .to_string_lossy()
            .into_owned();
        let file = read_csv(&std::fs::read_to_string(&path).expect("csv"), &name).expect("read");
        let fast = phd::fuzz::csv::resampled(&file.demonstration, rate_hz);
        rows = rows.max(fast.samples.len());
        let mut meta: Vec<(&str, String)> = file
            .metadata
            .entries
            .iter()
            .map(|(k, v)| (k.as_str(), v.clone()))
            .collect();
        for (k, v) in &mut meta {
            if *k == "sample_rate_hz" {
                *v = rate_hz.to_string();
            }
        }
        std::fs::write(to.join(&name), write_csv(&fast, &meta)).expect("write");
    }
    rows
}

/// A script's words and its numbers, apart, with each multi-line `path
/// [ … ]` cut to its two ends (the free-space path's interior vertices
/// are where the swept region's boundary bends, and their count changes
/// with the sampling).
fn split(script: &str) -> (String, Vec<f64>) {
    let mut kept = Vec::new();
    let mut path: Vec<&str> = Vec::new();
    let mut in_path = false;
    for line in script.lines() {
        let vertex = line.trim_start().starts_with('[');
        if in_path && vertex {
            path.push(line);
            continue;
        }
        if let (Some(first), Some(last)) = (path.first(), path.last()) {
            kept.extend([*first, *last]);
        }
        path.clear();
        kept.push(line);
        in_path = line.trim_end().ends_with("path [");
    }
    let text = kept.join("\n");
    let re = regex::Regex::new(r"-?\d+(\.\d+)?(e-?\d+)?").expect("regex");
    let numbers = re
        .find_iter(&text)
        .map(|m| m.as_str().parse().expect("number"))
        .collect();
    (re.replace_all(&text, "#").into_owned(), numbers)
}

fn analyze(dir: &Path, out: &Path) -> String {
    let (ok, stdout, stderr) = phd(&[
        "analyze",
        dir.to_str().expect("utf-8"),
        "-o",
        out.to_str().expect("utf-8"),
        "--name",
        "corner",
    ]);
    assert!(ok, "{stdout}\n{stderr}");
    // The provenance comment names the folder.
    let script = std::fs::read_to_string(out).expect("script");
    script.replace(dir.to_str().expect("utf-8"), "DIR")
}

#[test]
fn a_fast_recording_analyses_to_the_script_of_the_slow_one() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let set = root.join("examples/demos/corner");
    let tmp = tempfile::tempdir().expect("tempdir");
    let slow = analyze(&set, &tmp.path().join("slow.phd"));
    let (slow_words, slow_numbers) = split(&slow);
    for rate_hz in [1110.0, 4000.0] {
        let dir = tmp.path().join(format!("corner_{rate_hz}"));
        let rows = write_resampled(&set, &dir, rate_hz);
        assert!(rows > 25 * rate_hz as usize, "{rows} rows");
        let fast = analyze(&dir, &tmp.path().join(format!("fast_{rate_hz}.phd")));
        let (fast_words, fast_numbers) = split(&fast);
        assert_eq!(
            fast_words, slow_words,
            "at {rate_hz} Hz:\n{fast}\nvs 37 Hz:\n{slow}"
        );
        let worst = fast_numbers
            .iter()
            .zip(&slow_numbers)
            .map(|(f, s)| (f - s).abs())
            .fold(0.0, f64::max);
        eprintln!("{rate_hz} Hz: {rows} rows a file at most; largest difference {worst}");
        let off: Vec<String> = fast_numbers
            .iter()
            .zip(&slow_numbers)
            .filter(|(f, s)| (*f - *s).abs() > (0.02 * s.abs()).max(2.0))
            .map(|(f, s)| format!("{f} vs {s}"))
            .collect();
        assert!(
            off.is_empty(),
            "at {rate_hz} Hz: {off:?}\n{fast}\nvs\n{slow}"
        );
    }
}
