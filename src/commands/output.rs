//! How commands print diagnostics: `--format human` (ariadne reports on
//! standard error), `short` (`file:line:col: severity[CODE]: message` on
//! standard output, for editors' problem matchers) or `json` (one object
//! per line on standard output: code, severity, file, line, column, end,
//! message, help, notes, related spans). And `-` for standard input.

use anyhow::{Context, Result};
use phd_compiler::diagnostics::{locate, render_all, render_short, Diagnostic};
use std::io::{IsTerminal, Read, Write};
use std::path::Path;

#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, clap::ValueEnum)]
pub enum Format {
    /// Reports with the source lines, on standard error.
    #[default]
    Human,
    /// `file:line:col: severity[CODE]: message`, one a line, on standard output.
    Short,
    /// One JSON object per diagnostic, one a line, on standard output.
    Json,
}

impl Format {
    /// Whether the command's own messages ("ok", "formatted") are wanted:
    /// only beside human reports, so tools read only diagnostics.
    pub fn chatty(self) -> bool {
        self == Format::Human
    }
}

/// Prints `diagnostics` of `source` (named `name`) in `format`.
pub fn emit(format: Format, diagnostics: &[Diagnostic], name: &str, source: &str) -> Result<()> {
    match format {
        Format::Human => {
            let color = std::io::stderr().is_terminal();
            eprint!("{}", render_all(diagnostics, name, source, color));
        }
        Format::Short => out(&render_short(diagnostics, name, source))?,
        Format::Json => {
            let mut text = String::new();
            for d in diagnostics {
                text += &serde_json::to_string(&locate(d, name, source))?;
                text.push('\n');
            }
            out(&text)?;
        }
    }
    Ok(())
}

/// Writes to standard output; a closed pipe (`| head`) ends quietly.
pub fn out(text: &str) -> Result<()> {
    let mut stdout = std::io::stdout().lock();
    match stdout
        .write_all(text.as_bytes())
        .and_then(|()| stdout.flush())
    {
        Err(e) if e.kind() == std::io::ErrorKind::BrokenPipe => std::process::exit(141),
        other => other.context("writing to standard output"),
    }
}

/// Whether `path` names standard input.
pub fn is_stdin(path: &Path) -> bool {
    path.as_os_str() == "-"
}

/// Reads a script, from standard input for `-`.
pub fn read_source(path: &Path) -> Result<String> {
    if is_stdin(path) {
        let mut text = String::new();
        std::io::stdin()
            .read_to_string(&mut text)
            .context("reading standard input")?;
        Ok(text)
    } else {
        std::fs::read_to_string(path).with_context(|| format!("reading {}", path.display()))
    }
}

/// How a script is named in reports: `<stdin>` for `-`.
pub fn display_name(path: &Path) -> String {
    if is_stdin(path) {
        "<stdin>".to_string()
    } else {
        path.display().to_string()
    }
}
