//! A world named on the command line: a built-in world's name or a world
//! file (TOML). Its errors carry their code: W0001 what the TOML parser
//! rejects (with its line and column), W0002 a value out of range, W0003
//! no such world, F0006 a file that cannot be read.

use super::coded::{unreadable, Coded};
use anyhow::Result;
use phd_compiler::diagnostics::Code;
use phd_sim::WorldError;
use std::path::Path;

/// The world `name_or_file` names, and its TOML text (copied beside
/// demonstrations as `world.toml`).
pub fn resolve(name_or_file: &str) -> Result<(phd_sim::World, String)> {
    phd_sim::worlds::resolve(name_or_file, |p| {
        Path::new(p).is_file().then(|| std::fs::read_to_string(p))
    })
    .map_err(|e| coded(e).into())
}

/// The world file at `path`.
pub fn read(path: &Path) -> Result<phd_sim::World> {
    let text = std::fs::read_to_string(path).map_err(|e| unreadable(path, &e))?;
    phd_sim::World::from_toml_str(&text, &path.display().to_string()).map_err(|e| coded(e).into())
}

/// The world error with its code, where it was found.
pub fn coded(e: WorldError) -> Coded {
    let code = match &e {
        WorldError::Syntax { .. } => Code::WorldSyntax,
        WorldError::Invalid { .. } => Code::WorldValue,
        WorldError::Unreadable { .. } => Code::FileUnreadable,
        WorldError::UnknownBuiltin { .. } => Code::WorldUnknown,
    };
    Coded::new(code, "", e.to_string())
}

/// The world of `text` with the demonstrators' route variability set to
/// `variability`, and the text that says so (copied beside the
/// demonstrations, so `world.toml` reproduces them): the top-level
/// `variability` key replaced, or added before the first table.
pub fn with_variability(text: &str, variability: f64) -> Result<(phd_sim::World, String)> {
    let mut out = String::with_capacity(text.len() + 32);
    let mut top_level = true;
    let mut written = false;
    let key = format!("variability = {variability:?}\n");
    for line in text.lines() {
        let trimmed = line.trim_start();
        if top_level && trimmed.starts_with('[') {
            top_level = false;
            if !written {
                out.push_str(&key);
                written = true;
            }
        }
        if top_level && trimmed.starts_with("variability") {
            out.push_str(&key);
            written = true;
            continue;
        }
        out.push_str(line);
        out.push('\n');
    }
    if !written {
        out.push_str(&key);
    }
    let world = phd_sim::World::from_toml_str(&out, "world.toml")?;
    Ok((world, out))
}
