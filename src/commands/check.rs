//! `phd check`: the checks that need no robot model (names, units,
//! directions, stiffness ranges), with a report per problem.

use anyhow::{Context, Result};
use phd_compiler::diagnostics::{has_errors, render_all, Diagnostic};
use std::io::IsTerminal;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

#[derive(clap::Args)]
pub struct Args {
    /// The scripts to check.
    #[arg(required = true)]
    files: Vec<PathBuf>,
}

/// Parses and checks one script; returns its source and all diagnostics.
pub fn check_file(path: &Path) -> Result<(String, Vec<Diagnostic>)> {
    let source =
        std::fs::read_to_string(path).with_context(|| format!("reading {}", path.display()))?;
    let parsed = phd_compiler::parse(&source);
    let mut diagnostics = parsed.diagnostics;
    diagnostics.extend(phd_compiler::check::check(&parsed.file));
    Ok((source, diagnostics))
}

pub fn run(args: &Args) -> Result<ExitCode> {
    let color = std::io::stderr().is_terminal();
    let mut failed = 0;
    for path in &args.files {
        let (source, diagnostics) = check_file(path)?;
        let name = path.display().to_string();
        eprint!("{}", render_all(&diagnostics, &name, &source, color));
        if has_errors(&diagnostics) {
            failed += 1;
            eprintln!("{name}: {} error(s)", diagnostics.len());
        } else {
            eprintln!("{name}: ok");
        }
    }
    Ok(if failed > 0 {
        ExitCode::from(1)
    } else {
        ExitCode::SUCCESS
    })
}
