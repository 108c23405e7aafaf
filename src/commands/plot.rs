//! `phd plot DIR --out demos.svg`: the demonstrations of a directory (its
//! `*.csv`, and `world.toml` if present) drawn over their world, with the
//! force magnitude against time.

use anyhow::{Context, Result};
use std::path::PathBuf;
use std::process::ExitCode;

#[derive(clap::Args)]
pub struct Args {
    /// Directory of demonstration CSV files (as `phd demonstrate` writes).
    dir: PathBuf,
    /// SVG file to write.
    #[arg(long, default_value = "demos.svg")]
    out: PathBuf,
}

pub fn run(args: &Args) -> Result<ExitCode> {
    let mut files = Vec::new();
    for demo in phd::pipeline::folder::read_csvs(&args.dir)? {
        let mass = demo.metadata.tool_mass_or_zero_kg();
        let g = demo.metadata.gravity_or_standard_m_per_s2();
        files.push((demo.demonstration, mass, g));
    }
    let world_path = args.dir.join("world.toml");
    let world = if world_path.is_file() {
        Some(phd::pipeline::world::read(&world_path)?)
    } else {
        None
    };
    let drawn: Vec<phd_sim::plot::Drawn> = files
        .iter()
        .map(|(d, m, g)| phd_sim::plot::Drawn {
            demo: d,
            tool_mass_kg: *m,
            gravity_m_per_s2: *g,
        })
        .collect();
    let svg = phd_sim::plot::svg(&drawn, world.as_ref());
    std::fs::write(&args.out, svg)
        .with_context(|| format!("cannot write {}", args.out.display()))?;
    println!(
        "drew {} demonstration(s) to {}",
        drawn.len(),
        args.out.display()
    );
    Ok(ExitCode::SUCCESS)
}

#[cfg(test)]
impl Args {
    pub fn for_test(dir: PathBuf, out: PathBuf) -> Args {
        Args { dir, out }
    }
}
