//! `phd sim`: Monte Carlo evaluation of a checked script against N
//! misaligned workpieces of a world (the executor and the simulated robot
//! in one process, in lock step), beside the replay baseline (the best
//! demonstration played back by position) on the same N workpieces. The
//! success definition is phd_runtime::evaluation's module doc. Prints a
//! table; `--json` writes every trial too (misalignment, success) for a
//! success-versus-misalignment curve.

use super::check::{RobotArgs, Target};
use anyhow::{anyhow, bail, Context, Result};
use indicatif::{ProgressBar, ProgressStyle};
use phd_eval::replay::{best_demonstration, replay_trial, Choice, ReplayConfig};
use phd_eval::statistics::Summary;
use phd_eval::{
    f_max_evidence_n, run_trials, task_trial, Cell, Criteria, MisalignmentRange, TrialConfig,
    TrialRecord, EVALUATION_RATE_HZ,
};
use serde_json::{json, Value};
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::time::Instant;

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
    /// world file (TOML); placed by its `[placement]`.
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
    /// Demonstrations for the baseline (CSV files and their .truth.json,
    /// as `phd demonstrate` writes them).
    #[arg(long)]
    demos: Option<PathBuf>,
    /// Write the report as JSON to FILE (`-` or no value: stdout, instead
    /// of the table).
    #[arg(long, num_args = 0..=1, default_missing_value = "-")]
    json: Option<PathBuf>,
    /// The simulated control rate of executor and robot, Hz: the real
    /// loop's 1000 by default; 250 is 4x faster and agreed on corner, not
    /// always on lid_on_box (velocity terminations).
    #[arg(long, default_value_t = EVALUATION_RATE_HZ)]
    rate_hz: f64,
    /// Stiffness of the replaying position-controlled robot, N/mm.
    #[arg(long, default_value_t = ReplayConfig::default().stiffness_n_per_mm)]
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
    /// The robot model (URDF) the script is checked against first.
    #[arg(long)]
    robot: Option<PathBuf>,
}

pub fn run(args: &Args) -> Result<ExitCode> {
    let robot = RobotArgs {
        robot: args.robot.clone(),
        base: None,
        tip: None,
        target: Some(Target::Lcm),
    };
    let name = args.file.display().to_string();
    let (_, plan) = match super::check::checked_plan(&args.file, &robot, "evaluated")? {
        Ok(checked) => checked,
        Err(code) => return Ok(code),
    };
    if !(args.rate_hz.is_finite() && args.rate_hz > 0.0) {
        bail!("--rate-hz must be a positive number, not {}", args.rate_hz);
    }
    if !(args.replay_stiffness_n_per_mm.is_finite() && args.replay_stiffness_n_per_mm > 0.0) {
        bail!("--replay-stiffness-n-per-mm must be a positive number");
    }
    if args.trials == 0 {
        bail!("--trials must be at least 1");
    }
    let (world, _) = phd_sim::worlds::resolve(&args.world, |p| {
        Path::new(p)
            .is_file()
            .then(|| std::fs::read_to_string(p).map_err(|e| e.to_string()))
    })
    .map_err(|e| anyhow!(e))?;
    let mut cell = Cell::of(world);
    let criteria = Criteria::of(&plan, &cell);
    let config = TrialConfig {
        rate_hz: args.rate_hz,
        seed: args.seed,
    };
    let replay_config = ReplayConfig {
        stiffness_n_per_mm: args.replay_stiffness_n_per_mm,
        ..ReplayConfig::default()
    };
    let (choice, demonstrated) = match (args.baseline, &args.demos) {
        (Some(Baseline::Replay), Some(dir)) => {
            let (choice, range) = choose(dir, &cell, &replay_config)?;
            (Some(choice), range)
        }
        _ => (None, None),
    };
    if !args.world_range {
        cell.range = demonstrated;
    }
    let threads = args.threads.unwrap_or_else(|| {
        std::thread::available_parallelism().map_or(1, std::num::NonZeroUsize::get)
    });
    let total = args.trials * if choice.is_some() { 2 } else { 1 };
    let bar = ProgressBar::new(total as u64);
    bar.set_style(
        ProgressStyle::with_template("{msg} [{bar:30}] {pos}/{len} trials, {per_sec}, eta {eta}")
            .map_err(|e| anyhow!("progress style: {e}"))?
            .progress_chars("=> "),
    );
    let tick = || bar.inc(1);
    let started = Instant::now();
    bar.set_message("task");
    let task_records = run_trials(
        &cell,
        args.trials,
        args.seed,
        threads,
        &|i, m| task_trial(&plan, &cell, &criteria, &config, i, m),
        &tick,
    );
    let task_wall_s = started.elapsed().as_secs_f64();
    let baseline_records = choice.as_ref().map(|c| {
        bar.set_message("replay");
        run_trials(
            &cell,
            args.trials,
            args.seed,
            threads,
            &|i, m| {
                let limit = &plan.supervision;
                replay_trial(
                    &c.replay,
                    &replay_config,
                    limit,
                    &cell,
                    &criteria,
                    &config,
                    i,
                    m,
                )
            },
            &tick,
        )
    });
    bar.finish_and_clear();
    let wall_s = started.elapsed().as_secs_f64();
    let report = Report {
        script: &name,
        f_max_from_evidence: f_max_evidence_n(&plan).is_some(),
        task: &plan.task,
        cell: &cell,
        criteria,
        config,
        threads,
        task_records: &task_records,
        task_wall_s,
        wall_s,
        baseline: choice.as_ref().zip(baseline_records.as_deref()),
        replay_config,
    };
    match args.json.as_deref() {
        Some(p) if p == Path::new("-") => println!("{:#}", report.json()),
        Some(p) => {
            print!("{}", report.table());
            std::fs::write(p, format!("{:#}\n", report.json()))
                .with_context(|| format!("writing {}", p.display()))?;
        }
        None => print!("{}", report.table()),
    }
    Ok(ExitCode::SUCCESS)
}

/// Reads the demonstrations of `dir` with their ground-truth
/// misalignments and picks the best one.
/// The per-axis intervals the demonstrations' misalignments span, when
/// every one has ground truth.
fn demonstrated_range(
    demos: &[(phd_demo::Demonstration, Option<phd_demo::Misalignment>)],
) -> Option<MisalignmentRange> {
    let ms: Option<Vec<phd_demo::Misalignment>> = demos.iter().map(|(_, m)| *m).collect();
    MisalignmentRange::spanned(&ms?)
}

fn choose(
    dir: &Path,
    cell: &Cell,
    config: &ReplayConfig,
) -> Result<(Choice, Option<MisalignmentRange>)> {
    let world_file = dir.join("world.toml");
    if let Ok(text) = std::fs::read_to_string(&world_file) {
        let theirs = phd_sim::World::from_toml_str(&text, &world_file.display().to_string())
            .map_err(|e| anyhow!(e))?;
        if theirs.spec.name != cell.world.spec.name {
            eprintln!(
                "warning: {} was recorded in world `{}`, evaluated in `{}`",
                dir.display(),
                theirs.spec.name,
                cell.world.spec.name
            );
        }
    }
    let files = super::demo_dir::read(dir)?;
    let mut demos = Vec::new();
    for file in &files {
        let demo = file.demonstration.clone();
        let sidecar = dir.join(format!("{}.truth.json", demo.name));
        let misalignment = match std::fs::read_to_string(&sidecar) {
            Ok(text) => Some(
                phd_demo::GroundTruth::from_json(&text, &sidecar.display().to_string())?
                    .misalignment,
            ),
            Err(_) => None,
        };
        demos.push((demo, misalignment));
    }
    let range = demonstrated_range(&demos);
    let mut choice =
        best_demonstration(&demos, cell, config).map_err(|e| anyhow!("{}: {e}", dir.display()))?;
    // The replay's contact states, for measuring its constraint force as
    // the analysis measures f_max: the demonstrations segmented as
    // `phd analyze` segments them.
    let only: Vec<phd_demo::Demonstration> = demos.into_iter().map(|(d, _)| d).collect();
    let segmentation = phd_analysis::segmentation::SegmentationOptions {
        gravity: super::analyze::gravity_of(&files)?,
        ..Default::default()
    };
    match phd_analysis::segmentation::segment(&only, &segmentation) {
        Ok(s) => {
            let i = s.demos.iter().position(|n| *n == choice.replay.name);
            let demo = only.iter().find(|d| d.name == choice.replay.name);
            if let (Some(i), Some(demo)) = (i, demo) {
                let t0 = demo.samples.first().map_or(0.0, |s| s.t_s);
                choice.replay.state_starts_s = s.segments[i]
                    .iter()
                    .skip(1)
                    .filter_map(|seg| demo.samples.get(seg.start).map(|s| s.t_s - t0))
                    .collect();
            }
        }
        Err(e) => eprintln!(
            "warning: {}: the demonstrations do not segment ({e}); the replay's constraint force is measured as one state",
            dir.display()
        ),
    }
    Ok((choice, range))
}

struct Report<'a> {
    script: &'a str,
    f_max_from_evidence: bool,
    task: &'a str,
    cell: &'a Cell,
    criteria: Criteria,
    config: TrialConfig,
    threads: usize,
    task_records: &'a [TrialRecord],
    task_wall_s: f64,
    wall_s: f64,
    baseline: Option<(&'a Choice, &'a [TrialRecord])>,
    replay_config: ReplayConfig,
}

impl Report<'_> {
    /// Per-axis (low, high) translation (mm) and rotation (deg) the trials
    /// drew from.
    fn range_bounds(&self) -> ([[f64; 2]; 3], [[f64; 2]; 3]) {
        match &self.cell.range {
            Some(r) => (
                std::array::from_fn(|i| [r.low.translation_mm[i], r.high.translation_mm[i]]),
                std::array::from_fn(|i| [r.low.rotation_deg[i], r.high.rotation_deg[i]]),
            ),
            None => {
                let w = self.cell.world.spec.workpiece.misalignment;
                (
                    w.translation_mm.map(|v| [-v, v]),
                    w.rotation_deg.map(|v| [-v, v]),
                )
            }
        }
    }

    /// Which misalignment range the trials drew from.
    fn range_name(&self) -> &'static str {
        if self.cell.range.is_some() {
            "demonstrated"
        } else {
            "world"
        }
    }

    fn range_text(&self) -> String {
        let (t, r) = self.range_bounds();
        let list = |v: [[f64; 2]; 3], digits: usize| {
            v.iter()
                .map(|[lo, hi]| format!("{lo:.digits$}..{hi:.digits$}"))
                .collect::<Vec<_>>()
                .join(", ")
        };
        format!(
            "translation [{}] mm, rotation [{}] deg",
            list(t, 1),
            list(r, 2)
        )
    }

    fn range_json(&self) -> Value {
        let (t, r) = self.range_bounds();
        json!({ "from": self.range_name(), "translation_mm": t, "rotation_deg": r })
    }

    fn criteria_text(&self) -> String {
        let force = match self.criteria.f_max_n {
            Some(f) if self.f_max_from_evidence => {
                format!("peak constraint force <= {f} N (largest f_max evidence; measured per contact state as the analysis measures f_max)")
            }
            Some(f) => {
                format!("peak constraint force <= {f} N (supervise limit, no f_max evidence)")
            }
            None => "no force bound".into(),
        };
        format!(
            "success = done without a safe stop, sphere within {} mm of the goal, {force}",
            self.criteria.goal_tolerance_mm
        )
    }

    fn table(&self) -> String {
        let mut out = format!(
            "phd sim: `{}` ({}) on world `{}`, {} trials from seed {}, simulated control at {} Hz\n{}\n\n",
            self.task,
            self.script,
            self.cell.world.spec.name,
            self.task_records.len(),
            self.config.seed,
            self.config.rate_hz,
            self.criteria_text()
        );
        out.push_str(&format!(
            "misalignment uniform in the {} range: {}\n\n",
            self.range_name(),
            self.range_text()
        ));
        out.push_str(&format!(
            "{:<20} {:>9} {:>16} {:>16} {:>16} {:>8}\n",
            "method", "success", "95% CI (Wilson)", "peak |f| N", "peak |f_c| N", "time s"
        ));
        out.push_str(&format!(
            "{:<20} {:>9} {:>16} {:>16} {:>16} {:>8}\n",
            "", "", "", "median / max", "median / max", "median"
        ));
        let mut rows = vec![("task".to_string(), self.task_records)];
        if let Some((choice, records)) = self.baseline {
            rows.push((format!("replay {}", choice.replay.name), records));
        }
        for (method, records) in rows {
            if let Some(s) = Summary::of(records) {
                let (lo, hi) = s.success_interval;
                out.push_str(&format!(
                    "{:<20} {:>9} {:>16} {:>16} {:>16} {:>8.2}\n",
                    method,
                    format!("{}/{}", s.successes, s.trials),
                    format!("[{:.1}, {:.1}] %", 100.0 * lo, 100.0 * hi),
                    format!("{:.2} / {:.2}", s.peak_force_median_n, s.peak_force_max_n),
                    format!(
                        "{:.2} / {:.2}",
                        s.peak_constraint_force_median_n, s.peak_constraint_force_max_n
                    ),
                    s.time_median_s
                ));
            }
        }
        if let Some((choice, _)) = self.baseline {
            out.push_str(&format!(
                "\nreplay: {} ({:.0} mm, {:.1} s; shortest of {} successful of {} demonstrations), stiffness {} N/mm\n",
                choice.replay.name,
                choice.replay.path_length_mm,
                choice.replay.duration_s,
                choice.successful,
                choice.candidates,
                self.replay_config.stiffness_n_per_mm
            ));
        }
        let n = self.task_records.len() as f64;
        out.push_str(&format!(
            "wall time {:.1} s on {} threads (task: {:.1} trials/s)\n",
            self.wall_s,
            self.threads,
            n / self.task_wall_s.max(1e-9)
        ));
        out
    }

    fn json(&self) -> Value {
        let mut methods = vec![method_json("task", self.task_records)];
        if let Some((choice, records)) = self.baseline {
            let mut m = method_json("replay", records);
            m["demonstration"] = json!({
                "name": choice.replay.name,
                "path_length_mm": choice.replay.path_length_mm,
                "duration_s": choice.replay.duration_s,
                "successful_demonstrations": choice.successful,
                "demonstrations": choice.candidates,
                "stiffness_n_per_mm": self.replay_config.stiffness_n_per_mm,
                "smoothing_samples": self.replay_config.smoothing_samples,
            });
            methods.push(m);
        }
        json!({
            "script": self.script,
            "task": self.task,
            "world": self.cell.world.spec.name,
            "placement": {
                "origin_mm": self.cell.placement.origin_mm,
                "yaw_deg": self.cell.placement.yaw_deg,
            },
            "trials": self.task_records.len(),
            "seed": self.config.seed,
            "rate_hz": self.config.rate_hz,
            "success_definition": self.criteria_text(),
            "goal_tolerance_mm": self.criteria.goal_tolerance_mm,
            "f_max_n": self.criteria.f_max_n,
            "misalignment_range": self.range_json(),
            "wall_s": self.wall_s,
            "threads": self.threads,
            "methods": methods,
        })
    }
}

fn method_json(name: &str, records: &[TrialRecord]) -> Value {
    let summary = Summary::of(records).map(|s| {
        json!({
            "trials": s.trials,
            "successes": s.successes,
            "success_rate": s.success_rate(),
            "success_ci95": [s.success_interval.0, s.success_interval.1],
            "peak_force_median_n": s.peak_force_median_n,
            "peak_force_max_n": s.peak_force_max_n,
            "peak_constraint_force_median_n": s.peak_constraint_force_median_n,
            "peak_constraint_force_max_n": s.peak_constraint_force_max_n,
            "time_median_s": s.time_median_s,
        })
    });
    let trials: Vec<Value> = records
        .iter()
        .map(|r| {
            json!({
                "index": r.index,
                "seed": r.seed,
                "translation_mm": r.misalignment.translation_mm,
                "rotation_deg": r.misalignment.rotation_deg,
                "misalignment_translation_mm": r.translation_mm,
                "misalignment_rotation_deg": r.rotation_deg,
                "success": r.success,
                "outcome": r.outcome,
                "goal_error_mm": r.goal_error_mm,
                "end_mm": r.end_mm,
                "peak_force_n": r.peak_force_n,
                "peak_constraint_force_n": r.peak_constraint_force_n,
                "peak_cycle_constraint_force_n": r.peak_cycle_constraint_force_n,
                "peak_during": r.peak_during,
                "time_s": r.time_s,
            })
        })
        .collect();
    json!({ "method": name, "summary": summary, "trials": trials })
}
