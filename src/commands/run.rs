//! `phd run`: executes a checked script against a robot that speaks LCM
//! (or `phd sim-robot`): compliance commands out, robot state in, task
//! status out, at the control rate, until the task is done, fails or stops
//! safely (Ctrl-C is a safe stop). `--record` writes the run as an LCM
//! event log.

use super::check::refuse;
use anyhow::{anyhow, Context, Result};
use phd::pipeline::check::{check_file, RobotSpec, Target};
use phd_runtime::arm::run::{run_on_arm, Pace};
use phd_runtime::arm::{ArmConfig, ArmDriver, ArmKind};
use phd_runtime::bus::Bus;
use phd_runtime::executor::{Executor, ExecutorConfig, Outcome};
use phd_runtime::node::{run_executor, stop_on_ctrl_c};
use std::path::PathBuf;
use std::process::ExitCode;
use std::time::Duration;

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
    /// Drive a real arm through its Drake driver (torque mode) instead of
    /// a robot that speaks phd's messages: `drake-iiwa` (IIWA_STATUS,
    /// IIWA_COMMAND) or `drake-panda` (PANDA_STATUS, PANDA_COMMAND). The
    /// URDF's chain (--base/--tip) gives the tool pose and Jacobian.
    #[arg(long, value_parser = clap::builder::PossibleValuesParser::new(ArmKind::NAMES))]
    arm: Option<String>,
    /// With --arm: one cycle per arm status, on the arm's clock (a
    /// simulated arm that steps when commanded), instead of real time.
    #[arg(long, requires = "arm")]
    lock_step: bool,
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
        return Ok(refuse(&checked, "run"));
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
    let driver = match &args.arm {
        Some(name) => Some(arm_driver(args, name, plan.tool_offset_mm)?),
        None => None,
    };
    let mut executor = Executor::new(plan, config);
    eprintln!(
        "{name}: running task `{}` on {} at {} Hz",
        executor.plan().task,
        args.lcm,
        args.rate_hz
    );
    let (outcome, stats) = match driver {
        Some(mut driver) => {
            let pace = if args.lock_step {
                Pace::LockStep {
                    timeout: Duration::from_secs(2),
                }
            } else {
                Pace::RealTime
            };
            let run = run_on_arm(&mut bus, &mut executor, &mut driver, &stop, pace)?;
            eprintln!(
                "{name}: {} commands to {}{}",
                run.commands,
                driver.arm(),
                run.fault
                    .map(|f| format!("; the driver stopped: {f}"))
                    .unwrap_or_default()
            );
            (run.outcome, run.stats)
        }
        None => run_executor(&mut bus, &mut executor, &stop)?,
    };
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

/// The driver of `--arm NAME` for the URDF's chain and the script's tool.
fn arm_driver(
    args: &Args,
    name: &str,
    tool_offset_mm: nalgebra::Vector3<f64>,
) -> Result<ArmDriver> {
    let arm = ArmKind::from_name(name).ok_or_else(|| anyhow!("unknown arm `{name}`"))?;
    let urdf = std::fs::read_to_string(&args.robot)
        .with_context(|| format!("reading {}", args.robot.display()))?;
    let config = ArmConfig {
        stale_after_cycles: args.watchdog_cycles,
        ..ArmConfig::default()
    };
    ArmDriver::from_urdf(
        arm,
        &urdf,
        args.base.as_deref(),
        args.tip.as_deref(),
        tool_offset_mm,
        config,
    )
    .with_context(|| format!("the chain of {}", args.robot.display()))
}
