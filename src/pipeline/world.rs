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
