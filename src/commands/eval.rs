//! `phd eval`: the main job on N fresh demonstration sets
//! (phd::pipeline::sets), pooled success with its 95 % interval, the worst
//! set, every set that failed and why; `--shard K/N` runs one machine's
//! part, `phd eval-merge` joins the parts.

use anyhow::{anyhow, Context, Result};
use indicatif::{ProgressBar, ProgressStyle};
use phd::pipeline::files::write_or_stdout;
use phd::pipeline::sets::{run as run_sets, SetsOptions, Shard, Step};
use phd_eval::sets::{SetsReport, SetsRun};
use phd_eval::EVALUATION_RATE_HZ;
use std::path::PathBuf;
use std::process::ExitCode;

#[derive(clap::Args)]
pub struct Args {
    /// A built-in world (corner, lid_on_box, obstacles2d, obstacles2d_varied,
    /// obstacles3d) or a world file (TOML).
    #[arg(long)]
    world: String,
    /// Demonstration sets; set i is simulated from seed S + i.
    #[arg(long, default_value_t = 10)]
    sets: usize,
    /// Demonstrations per set.
    #[arg(long, default_value_t = 10)]
    count: usize,
    /// Monte Carlo trials per set, of the script and of its replay baseline;
    /// 0 only analyses and checks each set (how many of 200 analyse).
    #[arg(long, default_value_t = 40)]
    trials: usize,
    /// Seed S of set 0.
    #[arg(long, default_value_t = 1)]
    seed: u64,
    /// Run only the sets of shard K of N (set i when i mod N = K - 1); join
    /// the shards' JSON with `phd eval-merge`.
    #[arg(long, value_parser = Shard::parse)]
    shard: Option<Shard>,
    /// Draw misalignments in the world's full ranges, not the demonstrated.
    #[arg(long)]
    world_range: bool,
    /// Keep every set's demonstrations and script under this folder.
    #[arg(long)]
    keep: Option<PathBuf>,
    /// Threads running trials (default: all cores).
    #[arg(long)]
    threads: Option<usize>,
    /// The simulated control rate, Hz.
    #[arg(long, default_value_t = EVALUATION_RATE_HZ, value_parser = super::positive_number)]
    rate_hz: f64,
    /// Write the report as JSON here (`-`: standard output, instead of the table).
    #[arg(long)]
    json: Option<PathBuf>,
}

#[derive(clap::Args)]
pub struct MergeArgs {
    /// The shards' reports (`phd eval --shard K/N --json F`).
    #[arg(required = true)]
    reports: Vec<PathBuf>,
    /// Write the merged report here (`-`: standard output).
    #[arg(long, default_value = "-")]
    json: PathBuf,
}

fn bar(sets: usize, trials: usize) -> Result<ProgressBar> {
    let bar = ProgressBar::new((sets * (2 * trials + 1)) as u64);
    bar.set_style(
        ProgressStyle::with_template("{msg:<28} [{bar:30}] {percent}% eta {eta}")
            .map_err(|e| anyhow!("progress style: {e}"))?
            .progress_chars("=> "),
    );
    Ok(bar)
}

pub fn run(args: &Args) -> Result<ExitCode> {
    let opts = SetsOptions {
        run: SetsRun {
            world: args.world.clone(),
            demonstrations: args.count,
            trials: args.trials,
            seed: args.seed,
            sets: args.sets,
            world_range: args.world_range,
        },
        shard: args.shard,
        rate_hz: args.rate_hz,
        threads: args.threads.unwrap_or_else(|| {
            std::thread::available_parallelism().map_or(1, std::num::NonZeroUsize::get)
        }),
        keep: args.keep.clone(),
    };
    let mine = Shard::indices(args.shard, args.sets).len();
    let bar = bar(mine, args.trials)?;
    let report = run_sets(&opts, &|index, step| {
        let what = match step {
            Step::Demonstrate => "demonstrate",
            Step::Analyze => "analyze",
            Step::Check => "check",
            Step::Trial(m) => m.name(),
            Step::Done => "done",
        };
        bar.set_message(format!("set {index}: {what}"));
        if matches!(step, Step::Trial(_) | Step::Done) {
            bar.inc(1);
        }
    })?;
    bar.finish_and_clear();
    print_or_write(&report, args.json.as_ref())
}

fn print_or_write(report: &SetsReport, json: Option<&PathBuf>) -> Result<ExitCode> {
    let to_stdout = json.is_some_and(|p| p.as_os_str() == "-");
    if !to_stdout {
        print!("{}", report.table());
    }
    if let Some(path) = json {
        write_or_stdout(path, &report.to_json())?;
    }
    Ok(ExitCode::SUCCESS)
}

pub fn merge(args: &MergeArgs) -> Result<ExitCode> {
    let reports = args
        .reports
        .iter()
        .map(|p| {
            let text =
                std::fs::read_to_string(p).with_context(|| format!("reading {}", p.display()))?;
            serde_json::from_str::<SetsReport>(&text).map_err(|e| {
                anyhow!(
                    "{}:{}:{}: not a `phd eval` report: {e}",
                    p.display(),
                    e.line(),
                    e.column()
                )
            })
        })
        .collect::<Result<Vec<_>>>()?;
    let merged = SetsReport::merge(reports)?;
    print_or_write(&merged, Some(&args.json))
}
