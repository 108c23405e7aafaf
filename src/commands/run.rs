//! `phd run`: executes a checked script against a robot that speaks LCM
//! (or `phd sim-robot`): compliance commands out, robot state in, task
//! status out, at the control rate, until the task is done, fails or stops
//! safely (SIGINT, SIGTERM and SIGHUP are a safe stop). Every commanded
//! pose stays inside the arm's reach (from the URDF) and a workspace box
//! (`--workspace-mm`, or derived from the plan and the start). `--record`
//! writes the run as an LCM event log.

use super::check::refuse;
use anyhow::{Context, Result};
use phd::pipeline::check::{check_file, RobotSpec, Target};
use phd::pipeline::coded::bad_argument;
use phd::pipeline::run::{executor_id, reach_of};
use phd_runtime::arm::run::{run_on_arm, Pace};
use phd_runtime::arm::{ArmConfig, ArmDriver, ArmKind};
use phd_runtime::bus::Bus;
use phd_runtime::executor::{Executor, ExecutorConfig, Outcome};
use phd_runtime::node::{run_executor, stop_on_ctrl_c};
use phd_runtime::safety::{Bounds, StateLimits};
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
    #[arg(long, default_value_t = 1000.0, value_parser = super::control_rate_hz)]
    rate_hz: f64,
    /// A robot state older than this many cycles is a safe stop.
    #[arg(long, default_value_t = 20, value_parser = clap::value_parser!(u64).range(1..=100_000))]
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
    /// The workspace box in the base frame, `xmin,ymin,zmin,xmax,ymax,zmax`
    /// mm; default: the plan's points and the start, grown by the plan's
    /// relative moves and `--workspace-margin-mm`.
    #[arg(
        long,
        value_delimiter = ',',
        allow_negative_numbers = true,
        num_args = 1
    )]
    workspace_mm: Option<Vec<f64>>,
    /// Margin of the derived workspace box, mm.
    #[arg(long, default_value_t = 50.0, value_parser = super::bounded_mm)]
    workspace_margin_mm: f64,
    /// The arm's fastest tool speed, mm/s: a robot state that jumps
    /// farther than this allows is a fault.
    #[arg(long, default_value_t = 1000.0, value_parser = super::bounded_mm)]
    max_tool_speed_mm_s: f64,
}

fn bounds(v: &[f64]) -> Result<Bounds> {
    let ok = v.len() == 6 && v.iter().all(|c| c.is_finite()) && (0..3).all(|i| v[i] < v[i + 3]);
    if !ok {
        return Err(bad_argument(
            "--workspace-mm",
            format!("needs xmin,ymin,zmin,xmax,ymax,zmax (finite, min < max), not {v:?}"),
        ));
    }
    Ok(Bounds {
        min_mm: nalgebra::Vector3::new(v[0], v[1], v[2]),
        max_mm: nalgebra::Vector3::new(v[3], v[4], v[5]),
    })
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
    let reach = reach_of(
        &args.robot,
        args.base.as_deref(),
        args.tip.as_deref(),
        plan.tool_offset_mm,
    )?;
    let config = ExecutorConfig {
        rate_hz: args.rate_hz,
        watchdog_cycles: args.watchdog_cycles,
        executor_id: executor_id(),
        reach: Some(reach),
        workspace_bounds: args.workspace_mm.as_deref().map(bounds).transpose()?,
        workspace_margin_mm: args.workspace_margin_mm,
        state_limits: StateLimits {
            max_tool_speed_mm_s: args.max_tool_speed_mm_s,
            ..StateLimits::default()
        },
        ..ExecutorConfig::default()
    };
    let stop = stop_on_ctrl_c().context("cannot install the Ctrl-C handler")?;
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
        "{name}: running task `{}` on {} at {} Hz as executor {}",
        executor.plan().task,
        args.lcm,
        args.rate_hz,
        executor.config().executor_id
    );
    let (outcome, stats) = match driver {
        Some(mut driver) => {
            let pace = if args.lock_step {
                Pace::LockStep {
                    timeout: Duration::from_secs(2),
                    startup_timeout: Duration::from_secs(60),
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
    if let Some(w) = executor.workspace() {
        eprintln!("  workspace: {}", w.describe());
    }
    eprintln!(
        "{name}: {outcome} ({} cycles, {} missed deadlines, ignored {malformed} malformed and {foreign} wrong-fingerprint messages, {} invalid robot states)",
        stats.work_us.len(),
        stats.missed_deadlines,
        executor.invalid_states()
    );
    if let Some(p99) = percentile_99(&stats.lateness_us) {
        eprintln!("{name}: wake-up lateness p99 {p99:.1} µs");
    }
    Ok(match outcome {
        Outcome::Done => ExitCode::SUCCESS,
        Outcome::Failed(_) | Outcome::SafeStop(_) | Outcome::Recovered { .. } => ExitCode::from(1),
        Outcome::Refused { .. } => ExitCode::from(3),
    })
}

/// The driver of `--arm NAME` for the URDF's chain and the script's tool.
fn arm_driver(
    args: &Args,
    name: &str,
    tool_offset_mm: nalgebra::Vector3<f64>,
) -> Result<ArmDriver> {
    let arm = ArmKind::from_name(name)
        .ok_or_else(|| bad_argument("--arm", format!("unknown arm `{name}`")))?;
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

/// The 99th percentile (nearest rank), None for no samples.
fn percentile_99(samples: &[f64]) -> Option<f64> {
    let mut sorted = samples.to_vec();
    sorted.sort_by(f64::total_cmp);
    let rank = (0.99 * sorted.len() as f64).ceil() as usize;
    sorted.get(rank.saturating_sub(1)).copied()
}
