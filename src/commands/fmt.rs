//! `phd fmt`: rewrites scripts in the canonical layout.

use anyhow::{Context, Result};
use phd_compiler::diagnostics::{has_errors, render_all};
use std::io::IsTerminal;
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
}

pub fn run(args: &Args) -> Result<ExitCode> {
    let mut status = ExitCode::SUCCESS;
    let color = std::io::stderr().is_terminal();
    for path in &args.files {
        let source =
            std::fs::read_to_string(path).with_context(|| format!("reading {}", path.display()))?;
        let name = path.display().to_string();
        let parsed = phd_compiler::parse(&source);
        if has_errors(&parsed.diagnostics) {
            eprint!("{}", render_all(&parsed.diagnostics, &name, &source, color));
            eprintln!("{name}: not formatted: it has syntax errors");
            status = ExitCode::from(2);
            continue;
        }
        let formatted = phd_compiler::printer::print(&parsed.file);
        if formatted == source {
            continue;
        }
        if args.check {
            print!("{}", unified_diff(&name, &source, &formatted));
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
