//! `phd sim-robot`: a simulated compliant robot (thesis App. IV) on LCM.
//! It follows compliance commands against a world whose workpiece is placed
//! with a random misalignment and publishes its state at the control rate,
//! until Ctrl-C, `--duration-s`, or (with `--until-task-ends`) the end of
//! the executor's task.

use anyhow::{Context, Result};
use phd::pipeline::coded::bad_argument;
use phd_eval::sim_robot::{SimRobot, SimRobotConfig};
use phd_runtime::bus::Bus;
use phd_runtime::node::{run_robot, stop_on_ctrl_c};
use std::process::ExitCode;
use std::time::Duration;

#[derive(clap::Args)]
pub struct Args {
    /// A built-in world (obstacles2d, obstacles3d, corner, lid_on_box) or a
    /// world file (TOML).
    #[arg(long)]
    world: String,
    /// LCM provider URL, e.g. `udpm://239.255.76.67:7667?ttl=0`.
    #[arg(long)]
    lcm: String,
    /// Seed of the workpiece misalignment.
    #[arg(long, default_value_t = 0)]
    seed: u64,
    /// The robot (its URDF's name, a script's `robot`) whose placement in
    /// the world (`[placements.NAME]`) places the world; default: the
    /// world's `[placement]`.
    #[arg(long)]
    robot_name: Option<String>,
    #[command(flatten)]
    placement: super::placement::PlacementArgs,
    /// Start of the tool point in the base frame, mm; default: the world's.
    #[arg(long, value_delimiter = ',', allow_negative_numbers = true)]
    start_mm: Option<Vec<f64>>,
    /// State publication rate, Hz.
    #[arg(long, default_value_t = 1000.0, value_parser = super::control_rate_hz)]
    rate_hz: f64,
    /// Stop after this long.
    #[arg(long, default_value_t = 3600.0, value_parser = super::positive_number)]
    duration_s: f64,
    /// Commands silent for longer than this drop the robot to a zero-force
    /// hold (and free it for another executor), s.
    #[arg(long, default_value_t = 0.1, value_parser = super::positive_number)]
    command_timeout_s: f64,
    /// Stop when a task status says the task ended.
    #[arg(long)]
    until_task_ends: bool,
}

fn point(v: &[f64]) -> Result<[f64; 3]> {
    <[f64; 3]>::try_from(v)
        .map_err(|_| bad_argument("POINT", format!("a point needs 3 coordinates, not {v:?}")))
}

pub fn run(args: &Args) -> Result<ExitCode> {
    let (world, _) = phd::pipeline::world::resolve(&args.world)?;
    if !(args.rate_hz.is_finite() && args.rate_hz > 0.0 && args.duration_s >= 0.0) {
        return Err(bad_argument(
            "--rate-hz/--duration-s",
            "--rate-hz must be positive and --duration-s not negative",
        ));
    }
    let config = SimRobotConfig {
        seed: args.seed,
        placement: args
            .placement
            .parse()?
            .over(world.spec.placement_for(args.robot_name.as_deref())),
        start_mm: args.start_mm.as_deref().map(point).transpose()?,
        command_timeout_s: args.command_timeout_s,
        ..SimRobotConfig::default()
    };
    let mut robot = SimRobot::new(&world, config);
    let m = robot.misalignment();
    let p = robot.position_mm();
    eprintln!(
        "sim-robot `{}` on {}: misalignment {:?} mm, {:?} deg; tool at [{:.1}, {:.1}, {:.1}] mm",
        world.spec.name, args.lcm, m.translation_mm, m.rotation_deg, p.x, p.y, p.z
    );
    let stop = stop_on_ctrl_c().context("cannot install the Ctrl-C handler")?;
    let mut bus = Bus::new(&args.lcm)?;
    let stats = run_robot(
        &mut bus,
        &mut robot,
        args.rate_hz,
        &stop,
        Duration::from_secs_f64(args.duration_s),
        args.until_task_ends,
    )?;
    let gate = robot.gate();
    eprintln!(
        "sim-robot: {} states published, {} missed deadlines, {} cycles skipped, {} commands ignored, {} refused (another executor), {} out of sequence, {} not finite",
        stats.work_us.len(),
        stats.missed_deadlines,
        stats.skipped_cycles,
        robot.ignored,
        gate.refused,
        gate.out_of_sequence,
        gate.not_finite
    );
    Ok(ExitCode::SUCCESS)
}
