//! `phd demo`: the whole pipeline on a simulated task (phd::pipeline::demo),
//! on the RV-M1 and phd-sim, or with `--arm` on a Drake arm.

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
    /// misaligned workpieces (`phd sim`); 0 skips them. Default 20, with
    /// `--arm` 2 (a Drake trial takes half a minute to minutes).
    #[arg(long)]
    trials: Option<usize>,
    /// Analyse, check, run and evaluate for this arm on the Drake peer
    /// (runtime/peers/drake_iiwa.py; needs target/drake-venv) instead of
    /// the RV-M1 on phd-sim.
    #[arg(long, value_enum)]
    arm: Option<super::sim::DrakeArm>,
}

pub fn run(args: &Args) -> Result<ExitCode> {
    let arm = args.arm.map(super::sim::DrakeArm::peer);
    let summary = run_demo(&DemoOptions {
        world: args.world.clone(),
        out: args.out.clone(),
        count: args.count,
        seed: args.seed,
        trials: args.trials.unwrap_or(if arm.is_some() { 2 } else { 20 }),
        progress: true,
        arm,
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
