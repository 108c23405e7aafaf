//! `phd fmt`: rewrites scripts in the canonical layout.

use anyhow::{bail, Context, Result};
use phd_compiler::diagnostics::{has_errors, render_all};
use std::io::IsTerminal;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

#[derive(clap::Args)]
pub struct Args {
    /// The scripts to format.
    #[arg(required = true)]
    files: Vec<PathBuf>,
    /// Change nothing; exit 1 and print a diff if a file is not formatted.
    #[arg(long)]
    check: bool,
}

/// Formats every file of the list: a file that cannot be read, has syntax
/// errors, is read-only or cannot be written is reported and skipped, and
/// the exit status says some were (2). A symbolic link is formatted in its
/// target; the rewrite keeps the file's mode.
pub fn run(args: &Args) -> Result<ExitCode> {
    let mut status = ExitCode::SUCCESS;
    let color = std::io::stderr().is_terminal();
    for path in &args.files {
        match format_one(path, args.check, color) {
            Ok(Formatted::Unchanged | Formatted::Written) => {}
            Ok(Formatted::Differs) => {
                if status == ExitCode::SUCCESS {
                    status = ExitCode::from(1);
                }
            }
            Err(e) => {
                eprintln!("{}: not formatted: {e:#}", path.display());
                status = ExitCode::from(2);
            }
        }
    }
    Ok(status)
}

enum Formatted {
    Unchanged,
    Differs,
    Written,
}

fn format_one(path: &Path, check: bool, color: bool) -> Result<Formatted> {
    let source =
        std::fs::read_to_string(path).with_context(|| format!("reading {}", path.display()))?;
    let name = path.display().to_string();
    let parsed = phd_compiler::parse(&source);
    if has_errors(&parsed.diagnostics) {
        eprint!("{}", render_all(&parsed.diagnostics, &name, &source, color));
        bail!("it has syntax errors");
    }
    let formatted = phd_compiler::printer::print(&parsed.file);
    if formatted == source {
        return Ok(Formatted::Unchanged);
    }
    if check {
        print!("{}", unified_diff(&name, &source, &formatted));
        return Ok(Formatted::Differs);
    }
    // The link's target is the file: replace it, not the link.
    let target =
        std::fs::canonicalize(path).with_context(|| format!("resolving {}", path.display()))?;
    let meta = std::fs::metadata(&target)?;
    if meta.permissions().readonly() {
        bail!("it is read-only (skipped)");
    }
    phd::pipeline::files::write_atomically(&target, &formatted)?;
    eprintln!("formatted {name}");
    Ok(Formatted::Written)
}

fn unified_diff(name: &str, old: &str, new: &str) -> String {
    similar::TextDiff::from_lines(old, new)
        .unified_diff()
        .context_radius(3)
        .header(name, &format!("{name} (formatted)"))
        .to_string()
}
