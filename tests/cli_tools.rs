//! The command line as tools use it: `--format short|json` diagnostics,
//! `-` for standard input, `phd diff` as git's external diff driver in a
//! real repository (real `git diff`), `phd fmt --check` as a hook, and no
//! panic when the reader of standard output goes away (`| head`).

use std::io::Write;
use std::path::Path;
use std::process::{Command, Output, Stdio};

fn phd() -> Command {
    let mut c = Command::new(env!("CARGO_BIN_EXE_phd"));
    c.env("LCM_DEFAULT_URL", "memq://");
    c
}

fn corner() -> String {
    std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("examples/tasks/corner.phd"))
        .expect("corner.phd")
}

/// Runs `phd args` with `input` on standard input.
fn with_stdin(args: &[&str], input: &str) -> Output {
    let mut child = phd()
        .args(args)
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("phd runs");
    child
        .stdin
        .take()
        .expect("stdin")
        .write_all(input.as_bytes())
        .expect("write stdin");
    child.wait_with_output().expect("phd ends")
}

/// The line and column of the first occurrence of `needle`, 1-based.
fn line_col(text: &str, needle: &str) -> (usize, usize) {
    let at = text.find(needle).expect("needle in text");
    let before = &text[..at];
    let line = before.matches('\n').count() + 1;
    let col = at - before.rfind('\n').map_or(0, |i| i + 1) + 1;
    (line, col)
}

#[test]
fn short_and_json_point_at_the_value_from_stdin() {
    let edited = corner().replacen("force 8.9 N along normal", "force 30 N along normal", 1);
    let (line, col) = line_col(&edited, "30 N along normal");
    let out = with_stdin(&["check", "-", "--format", "short"], &edited);
    assert_eq!(out.status.code(), Some(1));
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert_eq!(
        stdout.lines().collect::<Vec<_>>(),
        [format!("<stdin>:{line}:{col}: error[E0309]: subtask `along_corner`: the nominal force 30 N is not below the supervise limit 16 N")]
    );
    let out = with_stdin(&["check", "-", "--format", "json"], &edited);
    let stdout = String::from_utf8_lossy(&out.stdout);
    let objects: Vec<serde_json::Value> = stdout
        .lines()
        .map(|l| serde_json::from_str(l).expect("one JSON object a line"))
        .collect();
    assert_eq!(objects.len(), 1, "{stdout}");
    let d = &objects[0];
    assert_eq!(d["code"], "E0309");
    assert_eq!(d["severity"], "error");
    assert_eq!(d["file"], "<stdin>");
    assert_eq!(
        (d["line"].as_u64(), d["column"].as_u64()),
        (Some(line as u64), Some(col as u64))
    );
    assert_eq!(
        d["end"]["column"].as_u64(),
        Some(col as u64 + 4),
        "the span is `30 N`"
    );
    assert!(d["help"].is_string());
    let (limit_line, _) = line_col(&edited, "force < 16 N");
    assert_eq!(d["related"][0]["line"].as_u64(), Some(limit_line as u64));
}

#[test]
fn fmt_reads_stdin_and_check_is_a_hook() {
    let source = corner();
    let out = with_stdin(&["fmt", "-"], &source);
    assert!(out.status.success());
    assert_eq!(
        String::from_utf8_lossy(&out.stdout),
        source,
        "corner.phd is canonical"
    );
    let messy = source.replacen("  robot rv_m1", "      robot    rv_m1", 1);
    let out = with_stdin(&["fmt", "--check", "-"], &messy);
    assert_eq!(
        out.status.code(),
        Some(1),
        "an unformatted file fails the hook"
    );
    let out = with_stdin(&["fmt", "--check", "-"], &source);
    assert_eq!(out.status.code(), Some(0));
}

fn git(dir: &Path, args: &[&str]) -> Output {
    let out = Command::new("git")
        .args([
            "-c",
            "user.name=t",
            "-c",
            "user.email=t@t",
            "-c",
            "commit.gpgsign=false",
        ])
        .args(args)
        .current_dir(dir)
        .env_remove("GIT_DIR")
        .env_remove("GIT_WORK_TREE")
        .output()
        .expect("git runs");
    assert!(
        out.status.success(),
        "git {args:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    out
}

#[test]
fn git_diff_runs_phd_diff_as_its_external_driver() {
    let dir = tempfile::tempdir().expect("temp dir");
    let d = dir.path();
    git(d, &["init", "-q"]);
    std::fs::create_dir(d.join("tasks")).expect("mkdir");
    std::fs::write(d.join("tasks/corner.phd"), corner()).expect("write");
    std::fs::write(d.join(".gitattributes"), "*.phd diff=phd\n").expect("write");
    git(d, &["add", "."]);
    git(d, &["commit", "-qm", "corner"]);
    let edited = corner().replacen("speed 40 mm/s", "speed 300 mm/s", 1);
    std::fs::write(d.join("tasks/corner.phd"), edited).expect("write");
    let driver = format!("{} diff", env!("CARGO_BIN_EXE_phd"));
    let out = git(d, &["-c", &format!("diff.phd.command={driver}"), "diff"]);
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(
        text.contains("--- a/tasks/corner.phd\n+++ b/tasks/corner.phd\n"),
        "{text}"
    );
    assert!(text.contains("speed: 40 mm/s -> 300 mm/s"), "{text}");
    assert!(
        text.contains("[E0310]"),
        "the edit's new diagnostic: {text}"
    );
    assert!(!text.contains("/tmp/"), "no temporary blob path: {text}");
    // An added file: git passes /dev/null as the old side.
    std::fs::write(d.join("tasks/new.phd"), corner()).expect("write");
    git(d, &["add", "-N", "tasks/new.phd"]);
    let out = git(
        d,
        &[
            "-c",
            &format!("diff.phd.command={driver}"),
            "diff",
            "--",
            "tasks/new.phd",
        ],
    );
    assert!(String::from_utf8_lossy(&out.stdout).contains("new file"));
}

#[test]
fn markdown_flags_removed_evidence() {
    let dir = tempfile::tempdir().expect("temp dir");
    let (a, b) = (dir.path().join("a.phd"), dir.path().join("b.phd"));
    std::fs::write(&a, corner()).expect("write");
    std::fs::write(
        &b,
        corner().replacen("      misalignment 1.5 deg,\n", "", 1),
    )
    .expect("write");
    let out = phd()
        .args(["diff", "--format", "markdown"])
        .arg(&a)
        .arg(&b)
        .output()
        .expect("phd diff");
    assert_eq!(out.status.code(), Some(1));
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(text.starts_with("### `phd diff`"), "{text}");
    assert!(text.contains("| `across_floor` | changed | 1 |"), "{text}");
    assert!(
        text.contains("evidence misalignment removed (the analysis measured 1.5 deg)"),
        "{text}"
    );
}

/// `phd explain | head -1`: the reader closes the pipe after one line.
#[test]
fn a_closed_pipe_is_no_panic() {
    for args in [&["explain"][..], &["fmt", "-"][..]] {
        let mut child = phd()
            .args(args)
            .stdin(Stdio::piped())
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .spawn()
            .expect("phd runs");
        let mut input = child.stdin.take().expect("stdin");
        // A long input, so the output outlasts the pipe's buffer.
        let big = corner()
            .repeat(1)
            .replace("task corner {", "task corner {\n");
        let _ = input.write_all(big.as_bytes());
        drop(input);
        drop(child.stdout.take()); // closed before phd writes
        let out = child.wait_with_output().expect("phd ends");
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert!(!stderr.contains("panicked"), "{args:?}: {stderr}");
        assert!(
            matches!(out.status.code(), Some(0) | Some(141)),
            "{args:?}: {:?} {stderr}",
            out.status
        );
    }
}

const SIMPLE: &str = "task t {\n  robot rv_m1\n  tool gripper at [0, 0, 105] mm\n\n  supervise {\n    force < 20 N\n    speed < 100 mm/s\n  }\n\n  guarded approach {\n    move to [300, 0, 250] mm\n    speed 20 mm/s\n    until within 2 mm of [300, 0, 250] mm\n  }\n}\n";

#[test]
fn send_dry_run_uses_the_emulator_and_the_source_hash() {
    let dir = tempfile::tempdir().expect("temp dir");
    let script = dir.path().join("t.phd");
    std::fs::write(&script, SIMPLE).expect("write");
    let urdf = Path::new(env!("CARGO_MANIFEST_DIR")).join("targets/robots/rv_m1.urdf");
    let out = phd()
        .arg("build")
        .arg(&script)
        .arg("--robot")
        .arg(&urdf)
        .args(["--target", "movemaster"])
        .output()
        .expect("phd build");
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let mvm = dir.path().join("t.mvm");
    let send = |extra: &[&str]| {
        phd()
            .arg("send")
            .arg(&mvm)
            .arg("--dry-run")
            .args(extra)
            .output()
            .expect("phd send")
    };
    assert!(
        send(&[]).status.success(),
        "{}",
        String::from_utf8_lossy(&send(&[]).stderr)
    );
    std::fs::write(&script, SIMPLE.replace("20 mm/s", "25 mm/s")).expect("edit");
    let refused = send(&[]);
    assert_eq!(refused.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&refused.stderr).contains("another version"));
    assert!(send(&["--force"]).status.success());
    // A file the controller rejects, with a header that matches.
    let good = std::fs::read_to_string(&mvm).expect("mvm");
    std::fs::write(&mvm, format!("{good}XX 1,2\n")).expect("garbage");
    std::fs::write(&script, SIMPLE).expect("restore");
    let rejected = send(&[]);
    assert_eq!(rejected.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&rejected.stderr).contains("UnknownCommand"));
}
