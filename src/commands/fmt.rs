//! `phd fmt`: rewrites scripts in the canonical layout. `-` formats
//! standard input to standard output; `--check` changes nothing and exits
//! 1 when a file is not formatted (a pre-commit hook, see the README).

use super::output::{display_name, emit, is_stdin, out, read_source, Format};
use anyhow::Result;
use phd_compiler::diagnostics::has_errors;
use std::path::PathBuf;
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

pub fn run(args: &Args) -> Result<ExitCode> {
    let mut status = ExitCode::SUCCESS;
    for path in &args.files {
        let source = read_source(path)?;
        let name = display_name(path);
        let parsed = phd_compiler::parse(&source);
        if has_errors(&parsed.diagnostics) {
            emit(args.format, &parsed.diagnostics, &name, &source)?;
            if args.format.chatty() {
                eprintln!("{name}: not formatted: it has syntax errors");
            }
            status = ExitCode::from(2);
            continue;
        }
        let formatted = phd_compiler::printer::print(&parsed.file);
        if is_stdin(path) && !args.check {
            out(&formatted)?;
            continue;
        }
        if formatted == source {
            continue;
        }
        if args.check {
            out(&unified_diff(&name, &source, &formatted))?;
            if status == ExitCode::SUCCESS {
                status = ExitCode::from(1);
            }
        } else {
            phd::pipeline::files::write_atomically(path, &formatted)?;
            eprintln!("formatted {name}");
        }
    }
    Ok(status)
}

fn unified_diff(name: &str, old: &str, new: &str) -> String {
    similar::TextDiff::from_lines(old, new)
        .unified_diff()
        .context_radius(3)
        .header(name, &format!("{name} (formatted)"))
        .to_string()
}
