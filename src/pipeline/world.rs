//! A world named on the command line: a built-in world's name or a world
//! file (TOML).

use anyhow::Result;
use std::path::Path;

/// The world `name_or_file` names, and its TOML text (copied beside
/// demonstrations as `world.toml`).
pub fn resolve(name_or_file: &str) -> Result<(phd_sim::World, String)> {
    phd_sim::worlds::resolve(name_or_file, |p| {
        Path::new(p).is_file().then(|| std::fs::read_to_string(p))
    })
    .map_err(anyhow::Error::from)
}

/// The world file at `path`.
pub fn read(path: &Path) -> Result<phd_sim::World> {
    let shown = path.display().to_string();
    let text =
        std::fs::read_to_string(path).map_err(|e| anyhow::anyhow!("cannot read {shown}: {e}"))?;
    Ok(phd_sim::World::from_toml_str(&text, &shown)?)
}
