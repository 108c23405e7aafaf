//! `phd lsp` against a real LSP client: PyPI's pytest-lsp runs
//! tests/pytest_lsp/ against this build's binary (open, diagnostics at
//! their ranges, edits, hover, formatting, each code action applied).
//! The venv is made by scripts/setup_lsp_client.sh (scripts/bootstrap runs
//! it); without it the test says so and passes.

use std::path::Path;
use std::process::Command;

#[test]
fn pytest_lsp_drives_the_server() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let python = root.join("target/lsp-client-venv/bin/python");
    if !python.exists() {
        eprintln!(
            "skipped: {} is missing; run scripts/setup_lsp_client.sh",
            python.display()
        );
        return;
    }
    let out = Command::new(&python)
        .args([
            "-m",
            "pytest",
            "-q",
            "-p",
            "no:cacheprovider",
            "tests/pytest_lsp",
        ])
        .current_dir(root)
        .env("PHD_BIN", env!("CARGO_BIN_EXE_phd"))
        .output()
        .expect("python runs");
    let report = format!(
        "{}{}",
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
    eprintln!("{report}");
    assert!(out.status.success(), "pytest-lsp failed:\n{report}");
    assert!(report.contains(" passed"), "{report}");
}
