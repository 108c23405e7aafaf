//! The Ray driver (scripts/ray/phd_ray.py) on a local Ray instance of two
//! workers bound to 127.0.0.1, which the driver starts and stops itself: a
//! small `phd eval` split into three shards, one of which fails after its
//! run and is retried, merges to the plain command's JSON byte for byte.
//! Skips (saying so) when target/ray-venv is absent (scripts/setup_ray.sh
//! makes it; scripts/bootstrap runs that).

use std::path::{Path, PathBuf};
use std::process::Command;

const ROOT: &str = env!("CARGO_MANIFEST_DIR");

fn python() -> Option<PathBuf> {
    let p = Path::new(ROOT).join("target/ray-venv/bin/python");
    p.exists().then_some(p)
}

/// A small run: 3 sets of 4 demonstrations, 2 trials each at 250 Hz.
const EVAL: &[&str] = &[
    "eval",
    "--world",
    "obstacles2d",
    "--sets",
    "3",
    "--count",
    "4",
    "--trials",
    "2",
    "--seed",
    "1300",
    "--rate-hz",
    "250",
];

#[test]
fn ray_shards_with_a_retried_failure_merge_to_the_plain_run() {
    let Some(python) = python() else {
        eprintln!("skipped: no target/ray-venv (scripts/setup_ray.sh makes it)");
        return;
    };
    let tmp = tempfile::tempdir().expect("tempdir");
    let phd = env!("CARGO_BIN_EXE_phd");
    let plain = Command::new(phd)
        .args(EVAL)
        .args(["--json", "-"])
        .env("LCM_DEFAULT_URL", "memq://")
        .output()
        .expect("phd runs");
    assert!(
        plain.status.success(),
        "{}",
        String::from_utf8_lossy(&plain.stderr)
    );
    let merged = tmp.path().join("merged.json");
    let out = Command::new(python)
        .arg(Path::new(ROOT).join("scripts/ray/phd_ray.py"))
        .args([
            "--workers",
            "2",
            "--shards",
            "3",
            "--fail-first-attempt",
            "2",
        ])
        .arg("--phd")
        .arg(phd)
        .arg("--json")
        .arg(&merged)
        .arg("--")
        .args(EVAL)
        .env("LCM_DEFAULT_URL", "memq://")
        .output()
        .expect("the driver runs");
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{stderr}");
    for k in 1..=3 {
        assert!(
            stderr.contains(&format!("shard {k}/3 done")),
            "no progress line for shard {k}: {stderr}"
        );
    }
    assert!(
        stderr.contains("shard 2/3 done after a failed attempt"),
        "shard 2 was not retried: {stderr}"
    );
    let merged = std::fs::read(&merged).expect("the merged report");
    assert!(
        merged == plain.stdout,
        "the driver's report differs from the plain run:\n{}\n---\n{}",
        String::from_utf8_lossy(&merged),
        String::from_utf8_lossy(&plain.stdout)
    );
}
