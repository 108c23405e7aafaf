//! A directory of demonstrations, as `phd demonstrate` writes it: every
//! `*.csv` in name order (and `world.toml`, read by those who need it).

use anyhow::{bail, Context, Result};
use phd_demo::DemoFile;
use std::path::Path;

/// Reads every demonstration CSV of `dir`, in name order.
pub fn read(dir: &Path) -> Result<Vec<DemoFile>> {
    let mut paths: Vec<_> = std::fs::read_dir(dir)
        .with_context(|| format!("cannot read directory {}", dir.display()))?
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|x| x == "csv"))
        .collect();
    paths.sort();
    if paths.is_empty() {
        bail!("no .csv demonstrations in {}", dir.display());
    }
    paths
        .iter()
        .map(|p| {
            let shown = p.display().to_string();
            let file = std::fs::File::open(p).with_context(|| format!("cannot open {shown}"))?;
            Ok(phd_demo::read_csv_from(file, &shown)?)
        })
        .collect()
}
