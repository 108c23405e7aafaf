//! `phd sim`: Monte Carlo evaluation of a checked script against N
//! misaligned workpieces of a world (the executor and the simulated robot
//! in one process, in lock step), beside the replay baseline (the best
//! demonstration played back by position) on the same N workpieces. The
//! success definition is phd-eval's module doc. Prints a table; `--json`
//! writes the report (phd_eval::SimReport: every trial's misalignment and
//! success too) for a success-versus-misalignment curve.

use super::check::RobotArgs;
use anyhow::{anyhow, Context, Result};
use indicatif::{ProgressBar, ProgressStyle};
use phd::pipeline::check::{check_file, Target};
use phd::pipeline::drake_peer::{self, PeerArm};
use phd::pipeline::drake_sim::{self, DrakeOptions};
use phd::pipeline::evaluate::{run as evaluate, SimOptions};
use phd::pipeline::files::write_or_stdout;
use phd_eval::replay::ReplayConfig;
use phd_eval::shard::Shard;
use phd_eval::{Method, SimReport};
use phd_eval::{TrialConfig, EVALUATION_RATE_HZ};
use std::path::PathBuf;
use std::process::ExitCode;

#[derive(clap::ValueEnum, Clone, Copy, PartialEq, Eq)]
pub enum Engine {
    /// This project's simulated compliant robot (thesis App. IV).
    Phd,
    /// A Drake arm behind its LCM messages (runtime/peers/drake_iiwa.py),
    /// driven by the runtime's arm driver: one peer per trial, lock-step.
    Drake,
}

#[derive(clap::ValueEnum, Clone, Copy, PartialEq, Eq)]
pub enum DrakeArm {
    Iiwa,
    Panda,
}

impl DrakeArm {
    pub fn peer(self) -> PeerArm {
        match self {
            DrakeArm::Iiwa => PeerArm::Iiwa,
            DrakeArm::Panda => PeerArm::Panda,
        }
    }
}

#[derive(clap::ValueEnum, Clone, Copy, PartialEq, Eq)]
pub enum Baseline {
    /// The shortest successful demonstration played back by position.
    Replay,
}

#[derive(clap::Args)]
pub struct Args {
    /// The script to evaluate (written in the robot base frame).
    file: PathBuf,
    /// A built-in world (obstacles2d, obstacles3d, corner, lid_on_box) or a
    /// world file (TOML); placed for the script's `robot` (its
    /// `[placements.ROBOT]`, else `[placement]`).
    #[arg(long)]
    world: String,
    #[arg(long, default_value_t = 100)]
    trials: usize,
    /// Trial i draws its misalignment from seed S + i.
    #[arg(long, default_value_t = 0)]
    seed: u64,
    /// Also evaluate a baseline on the same misaligned workpieces.
    #[arg(long, value_enum, requires = "demos")]
    baseline: Option<Baseline>,
    /// The demonstrations (CSV files and their .truth.json, as `phd
    /// demonstrate` writes them): the trials stay within the misalignment
    /// range they span (see --world-range), and the baseline is chosen
    /// among them.
    #[arg(long)]
    demos: Option<PathBuf>,
    /// Write the report as JSON to FILE (`-` or no value: stdout, instead
    /// of the table).
    #[arg(long, num_args = 0..=1, default_missing_value = "-")]
    json: Option<PathBuf>,
    /// The simulated control rate of executor and robot, Hz: the real
    /// loop's 1000 by default; 250 is 4x faster and agreed on corner, not
    /// always on lid_on_box (velocity terminations).
    #[arg(long, default_value_t = EVALUATION_RATE_HZ, value_parser = super::positive_number)]
    rate_hz: f64,
    /// Stiffness of the replaying position-controlled robot, N/mm.
    #[arg(long, default_value_t = ReplayConfig::default().stiffness_n_per_mm, value_parser = super::positive_number)]
    replay_stiffness_n_per_mm: f64,
    /// Threads running trials (default: all cores).
    #[arg(long)]
    threads: Option<usize>,
    /// Draw misalignments in the world's full ranges even when the
    /// demonstrations (with ground truth) show a narrower one. By default
    /// trials stay within the demonstrated range (per axis, the interval
    /// the demonstrations' misalignments span): the thesis guarantees
    /// success only for misalignment no larger than the demonstrations saw.
    #[arg(long)]
    world_range: bool,
    /// The robot model (URDF) the script is checked against first; with
    /// `--engine drake` also the arm driver's kinematics (default: the
    /// peer's model of the arm, runtime/peers/models/).
    #[arg(long)]
    robot: Option<PathBuf>,
    /// The physics the trials run on.
    #[arg(long, value_enum, default_value = "phd")]
    engine: Engine,
    /// The arm of `--engine drake`.
    #[arg(long, value_enum, default_value = "iiwa")]
    arm: DrakeArm,
    /// Run only the trials of shard K of N (trial i when i mod N = K - 1);
    /// join the shards' JSON with `phd sim-merge`.
    #[arg(long, value_parser = Shard::parse)]
    shard: Option<Shard>,
}

#[derive(clap::Args)]
pub struct MergeArgs {
    /// The shards' reports (`phd sim --shard K/N --json F`), all N of them.
    #[arg(required = true)]
    reports: Vec<PathBuf>,
    /// Write the merged report here (`-`: standard output, instead of the
    /// table).
    #[arg(long, default_value = "-")]
    json: PathBuf,
}

/// The Drake arm's options, when the trials run on Drake.
fn drake_options(args: &Args) -> Result<Option<DrakeOptions>> {
    if args.engine != Engine::Drake {
        return Ok(None);
    }
    let python = drake_peer::require_python(drake_peer::INSTALL_HINT)?;
    Ok(Some(DrakeOptions {
        arm: args.arm.peer(),
        python,
        urdf: args.robot.clone(),
    }))
}

pub fn run(args: &Args) -> Result<ExitCode> {
    let drake = drake_options(args)?;
    let robot = RobotArgs {
        robot: args
            .robot
            .clone()
            .or_else(|| drake.as_ref().map(|d| d.arm.model())),
        base: None,
        tip: None,
        target: None,
    };
    let checked = check_file(&args.file, &robot.spec(Some(Target::Lcm)))?;
    let Some(plan) = checked.plan()? else {
        return super::check::refuse(&checked, "evaluated", super::output::Format::Human);
    };
    let opts = SimOptions {
        script: checked.name.clone(),
        world: args.world.clone(),
        trials: args.trials,
        config: TrialConfig {
            rate_hz: args.rate_hz,
            seed: args.seed,
        },
        demos: args.demos.clone(),
        replay: args.baseline.map(|Baseline::Replay| ReplayConfig {
            stiffness_n_per_mm: args.replay_stiffness_n_per_mm,
            ..ReplayConfig::default()
        }),
        world_range: args.world_range,
        replay_optional: false,
        shard: args.shard,
        threads: args.threads.unwrap_or_else(|| {
            std::thread::available_parallelism().map_or(1, std::num::NonZeroUsize::get)
        }),
    };
    let mine = Shard::indices(args.shard, args.trials).len();
    let total = mine * if opts.replay.is_some() { 2 } else { 1 };
    let bar = ProgressBar::new(total as u64);
    bar.set_style(
        ProgressStyle::with_template("{msg} [{bar:30}] {pos}/{len} trials, {per_sec}, eta {eta}")
            .map_err(|e| anyhow!("progress style: {e}"))?
            .progress_chars("=> "),
    );
    let progress = |method: Method| {
        bar.set_message(method.name());
        bar.inc(1);
    };
    let evaluated = match &drake {
        Some(d) => drake_sim::run(&opts, d, &plan, &progress)?,
        None => evaluate(&opts, &plan, &progress)?,
    };
    bar.finish_and_clear();
    for w in &evaluated.warnings {
        eprintln!("warning: {w}");
    }
    let report = &evaluated.report;
    let timing = evaluated.timing.line(mine);
    print_or_write(report, args.json.as_ref(), Some(&timing))
}

fn print_or_write(
    report: &SimReport,
    json: Option<&PathBuf>,
    timing: Option<&str>,
) -> Result<ExitCode> {
    let to_stdout = json.is_some_and(|p| p.as_os_str() == "-");
    if !to_stdout {
        print!("{}", report.table());
        print!("{}", timing.unwrap_or_default());
    }
    if let Some(path) = json {
        write_or_stdout(path, &report.to_json())?;
    }
    Ok(ExitCode::SUCCESS)
}

/// `phd sim-merge`: the shards' reports joined into the run's report.
pub fn merge(args: &MergeArgs) -> Result<ExitCode> {
    let reports = args
        .reports
        .iter()
        .map(|p| {
            let text =
                std::fs::read_to_string(p).with_context(|| format!("reading {}", p.display()))?;
            Ok(SimReport::from_json(&text, &p.display().to_string())?)
        })
        .collect::<Result<Vec<_>>>()?;
    let merged = SimReport::merge(reports)?;
    print_or_write(&merged, Some(&args.json), None)
}
