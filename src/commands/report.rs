//! `phd report DIR --out report.html`: one self-contained HTML page of an
//! artefact folder as `phd demo` writes it: `DIR/demos/` (demonstration
//! CSVs, `.truth.json` sidecars, `world.toml`), `DIR/task.phd` (the analysed
//! script, robot base frame) and, if present, `DIR/analysis.json` (the
//! analysis's segmentation: each subtask's samples in each demonstration)
//! and `DIR/sim.json` (the Monte Carlo result of `phd sim --json`);
//! phd::pipeline::report reads them, phd::report draws. `phd report --eval
//! eval.json --out sets.html`: the page of a `phd eval --json` report, how
//! success spreads over its demonstration sets.

use anyhow::Result;
use phd::pipeline::coded::bad_argument;
use phd::pipeline::report::{write_report, write_sets_report};
use std::path::PathBuf;
use std::process::ExitCode;

#[derive(clap::Args)]
pub struct Args {
    /// The artefact folder (demos/, task.phd, optionally sim.json).
    #[arg(required_unless_present = "eval")]
    dir: Option<PathBuf>,
    /// Instead of a folder, a `phd eval --json` report: the page shows how
    /// success spreads over its demonstration sets.
    #[arg(long, conflicts_with_all = ["dir", "svg_dir"])]
    eval: Option<PathBuf>,
    /// The HTML file to write.
    #[arg(long, default_value = "report.html")]
    out: PathBuf,
    /// Also write every plot as its own SVG file into this folder
    /// (`top-view.svg`, `forces-demo_00.svg`, …).
    #[arg(long)]
    svg_dir: Option<PathBuf>,
    /// Replace an existing report (never a file of DIR).
    #[arg(long)]
    force: bool,
}

pub fn run(args: &Args) -> Result<ExitCode> {
    let overwrite = phd::pipeline::files::Overwrite::new(args.force);
    let (Some(dir), None) = (&args.dir, &args.eval) else {
        let Some(json) = &args.eval else {
            return Err(bad_argument(
                "DIR",
                "give the artefact folder or --eval FILE",
            ));
        };
        phd::pipeline::files::check_output(&args.out, &overwrite.reading(json))?;
        println!("{}", write_sets_report(json, &args.out)?);
        return Ok(ExitCode::SUCCESS);
    };
    let policy = overwrite.reading_folder(dir);
    phd::pipeline::files::check_output(&args.out, &policy)?;
    if let Some(svg) = &args.svg_dir {
        phd::pipeline::files::check_output_folder(svg, args.force)?;
    }
    println!("{}", write_report(dir, &args.out, args.svg_dir.as_deref())?);
    Ok(ExitCode::SUCCESS)
}
