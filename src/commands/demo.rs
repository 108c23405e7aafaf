//! `phd demo`: the whole pipeline on a simulated task (phd::pipeline::demo).

use anyhow::Result;
use phd::pipeline::demo::{run as run_demo, DemoOptions};
use std::path::PathBuf;
use std::process::ExitCode;

#[derive(clap::Args)]
pub struct Args {
    /// A built-in world (corner, lid_on_box, obstacles2d, obstacles3d) or a
    /// world file (TOML).
    #[arg(long, default_value = "corner")]
    world: String,
    /// The folder for the artefacts; default `phd-demo-WORLD`.
    #[arg(long)]
    out: Option<PathBuf>,
    /// Number of demonstrations.
    #[arg(long, default_value_t = 10)]
    count: usize,
    /// Seed of the demonstrations and of the run's workpiece misalignment.
    #[arg(long, default_value_t = 1)]
    seed: u64,
    /// Monte Carlo trials of the script and of the replay baseline on
    /// misaligned workpieces (`phd sim`); 0 skips them.
    #[arg(long, default_value_t = 20)]
    trials: usize,
}

pub fn run(args: &Args) -> Result<ExitCode> {
    let summary = run_demo(&DemoOptions {
        world: args.world.clone(),
        out: args.out.clone(),
        count: args.count,
        seed: args.seed,
        trials: args.trials,
        progress: true,
    })?;
    println!(
        "phd demo: `{}` in {}/ ({:.1} s)",
        summary.world,
        summary.out.display(),
        summary.seconds
    );
    for s in &summary.steps {
        println!("  {:<11} {:<4}  {}", s.step, s.status.word(), s.detail);
        for line in &s.lines {
            println!("  {:<11}       {line}", "");
        }
    }
    Ok(if summary.failed() {
        ExitCode::from(1)
    } else {
        ExitCode::SUCCESS
    })
}
