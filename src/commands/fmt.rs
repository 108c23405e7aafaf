//! `phd fmt`: rewrites scripts in the canonical layout. `-` formats
//! standard input to standard output; `--check` changes nothing and exits
//! 1 when a file is not formatted (a pre-commit hook, see the README).

use super::output::{display_name, emit, is_stdin, out, read_source, Format};
use anyhow::{bail, Context, Result};
use phd_compiler::diagnostics::has_errors;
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
    /// How to print syntax errors.
    #[arg(long, value_enum, default_value_t)]
    format: Format,
}

/// Formats every file of the list: a file that cannot be read, has syntax
/// errors, is read-only or cannot be written is reported and skipped, and
/// the exit status says some were (2). A symbolic link is formatted in its
/// target; the rewrite keeps the file's mode, owner and hard links.
pub fn run(args: &Args) -> Result<ExitCode> {
    let mut status = ExitCode::SUCCESS;
    for path in &args.files {
        match format_one(path, args) {
            Ok(Formatted::Unchanged | Formatted::Written) => {}
            Ok(Formatted::Differs) => {
                if status == ExitCode::SUCCESS {
                    status = ExitCode::from(1);
                }
            }
            Err(e) => {
                if args.format.chatty() {
                    eprintln!("{}: not formatted: {e:#}", display_name(path));
                }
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

fn format_one(path: &Path, args: &Args) -> Result<Formatted> {
    let source = read_source(path)?;
    let name = display_name(path);
    let parsed = phd_compiler::parse(&source);
    if has_errors(&parsed.diagnostics) {
        emit(args.format, &parsed.diagnostics, &name, &source)?;
        bail!("it has syntax errors");
    }
    let formatted = phd_compiler::printer::print(&parsed.file);
    if is_stdin(path) && !args.check {
        out(&formatted)?;
        return Ok(Formatted::Unchanged);
    }
    if formatted == source {
        return Ok(Formatted::Unchanged);
    }
    if args.check {
        out(&unified_diff(&name, &source, &formatted))?;
        return Ok(Formatted::Differs);
    }
    // The link's target is the file: replace it, not the link.
    let target =
        std::fs::canonicalize(path).with_context(|| format!("resolving {}", path.display()))?;
    let meta = std::fs::metadata(&target)?;
    if meta.permissions().readonly() {
        bail!("it is read-only (skipped)");
    }
    phd::pipeline::files::rewrite(&target, &formatted)?;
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
