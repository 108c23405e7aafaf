//! `phd run`: executes a checked script against a robot that speaks LCM
//! (or `phd sim-robot`): compliance commands out, robot state in, task
//! status out, at the control rate, until the task is done, fails or stops
//! safely (Ctrl-C is a safe stop). `--record` writes the run as an LCM
//! event log.

use super::check::refuse;
use anyhow::{anyhow, Context, Result};
use phd::pipeline::check::{check_file, RobotSpec, Target};
use phd_runtime::bus::Bus;
use phd_runtime::executor::{Executor, ExecutorConfig, Outcome};
use phd_runtime::node::{run_executor, stop_on_ctrl_c};
use std::path::PathBuf;
use std::process::ExitCode;

#[derive(clap::Args)]
pub struct Args {
    /// The script to run.
    file: PathBuf,
    /// The robot model (URDF) the script is checked against first.
    #[arg(long)]
    robot: PathBuf,
    /// The chain's base link, when the URDF has several chains.
    #[arg(long)]
    base: Option<String>,
    /// The chain's tip link, when the URDF has several chains.
    #[arg(long)]
    tip: Option<String>,
    /// LCM provider URL, e.g. `udpm://239.255.76.67:7667?ttl=0` or `memq://`.
    #[arg(long)]
    lcm: String,
    /// Write every message of the run to this LCM event log.
    #[arg(long)]
    record: Option<PathBuf>,
    /// Control rate, Hz. At 1 kHz run it real-time scheduled (`chrt -f 50
    /// phd run …`): without it a loaded machine misses deadlines
    /// (runtime/README.md has the figures).
    #[arg(long, default_value_t = 1000.0, value_parser = super::positive_number)]
    rate_hz: f64,
    /// A robot state older than this many cycles is a safe stop.
    #[arg(long, default_value_t = 20)]
    watchdog_cycles: u64,
}

pub fn run(args: &Args) -> Result<ExitCode> {
    let robot = RobotSpec {
        urdf: Some(args.robot.clone()),
        base: args.base.clone(),
        tip: args.tip.clone(),
        target: Some(Target::Lcm),
        profile: None,
    };
    let checked = check_file(&args.file, &robot)?;
    let Some(plan) = checked.plan()? else {
        return refuse(&checked, "run", super::output::Format::Human);
    };
    let name = checked.name;
    let config = ExecutorConfig {
        rate_hz: args.rate_hz,
        watchdog_cycles: args.watchdog_cycles,
        ..ExecutorConfig::default()
    };
    let stop = stop_on_ctrl_c().map_err(|e| anyhow!(e))?;
    let mut bus = Bus::new(&args.lcm)?;
    if let Some(log) = &args.record {
        bus.record(log)
            .with_context(|| format!("recording to {}", log.display()))?;
    }
    let mut executor = Executor::new(plan, config);
    eprintln!(
        "{name}: running task `{}` on {} at {} Hz",
        executor.plan().task,
        args.lcm,
        args.rate_hz
    );
    let (outcome, stats) = run_executor(&mut bus, &mut executor, &stop)?;
    for e in &executor.ended {
        let p = e.position_mm;
        eprintln!(
            "  {}: ended after cycle {} at [{:.1}, {:.1}, {:.1}] mm",
            e.name, e.cycle, p.x, p.y, p.z
        );
    }
    let (malformed, foreign) = executor.ignored();
    eprintln!(
        "{name}: {outcome} ({} cycles, {} missed deadlines, ignored {malformed} malformed and {foreign} wrong-fingerprint messages)",
        stats.work_us.len(),
        stats.missed_deadlines
    );
    Ok(match outcome {
        Outcome::Done => ExitCode::SUCCESS,
        Outcome::Failed(_) | Outcome::SafeStop(_) => ExitCode::from(1),
    })
}
