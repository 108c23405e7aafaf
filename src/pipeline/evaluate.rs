//! Monte Carlo evaluation of a checked script (`phd sim`): N misaligned
//! workpieces of a world, beside the replay baseline on the same N, into
//! one [`SimReport`]. The success definition is phd-eval's module doc.

use super::coded::bad_argument;
use anyhow::Result;
use phd_compiler::diagnostics::Code;
use phd_compiler::plan::Plan;
use phd_eval::replay::{choose, Choice, ReplayConfig};
use phd_eval::shard::Shard;
use phd_eval::{
    evaluate, Cell, Evaluation, Method, MisalignmentRange, SimReport, Timing, TrialConfig,
};
use std::path::{Path, PathBuf};

use super::coded::Coded;
use super::folder::DemoFolder;

/// What to evaluate.
#[derive(Debug, Clone)]
pub struct SimOptions {
    /// The script as the user named it.
    pub script: String,
    /// A built-in world or a world file.
    pub world: String,
    pub trials: usize,
    pub config: TrialConfig,
    /// The demonstrations: their misalignments bound the trials' range
    /// (unless `world_range`), and the replay baseline is chosen among them
    /// when `replay` is set.
    pub demos: Option<PathBuf>,
    pub replay: Option<ReplayConfig>,
    pub world_range: bool,
    pub threads: usize,
    /// Run only this shard's trials.
    pub shard: Option<Shard>,
    /// Evaluate the task alone when no demonstration can be the baseline
    /// (the reason goes to [`Evaluated::no_replay`]) instead of failing.
    pub replay_optional: bool,
}

/// What came of it.
#[derive(Debug, Clone)]
pub struct Evaluated {
    pub report: SimReport,
    pub timing: Timing,
    /// Things the user should know (a folder recorded in another world, a
    /// replay measured as one contact state).
    pub warnings: Vec<String>,
    /// Why the baseline did not run, when it was optional and could not.
    pub no_replay: Option<String>,
}

fn validate(opts: &SimOptions) -> Result<()> {
    if !(opts.config.rate_hz.is_finite() && opts.config.rate_hz > 0.0) {
        return Err(bad_argument(
            "--rate-hz",
            format!("must be a positive number, not {}", opts.config.rate_hz),
        ));
    }
    if let Some(r) = &opts.replay {
        if !(r.stiffness_n_per_mm.is_finite() && r.stiffness_n_per_mm > 0.0) {
            return Err(bad_argument(
                "--replay-stiffness-n-per-mm",
                "must be a positive number",
            ));
        }
        if opts.demos.is_none() {
            return Err(bad_argument(
                "--baseline replay",
                "needs the demonstrations (--demos DIR)",
            ));
        }
    }
    if opts.trials == 0 {
        return Err(bad_argument("--trials", "at least one trial is needed"));
    }
    Ok(())
}

/// The demonstrated range and, if asked for, the baseline.
fn from_demos(
    opts: &SimOptions,
    cell: &Cell,
    warnings: &mut Vec<String>,
    no_replay: &mut Option<String>,
) -> Result<(Option<MisalignmentRange>, Option<Choice>)> {
    let Some(dir) = &opts.demos else {
        return Ok((None, None));
    };
    let folder = DemoFolder::read(dir)?;
    if let Some(theirs) = &folder.world {
        if theirs.spec.name != cell.world.spec.name {
            warnings.push(format!(
                "{} was recorded in world `{}`, evaluated in `{}`",
                dir.display(),
                theirs.spec.name,
                cell.world.spec.name
            ));
        }
    }
    let range = folder
        .misalignments()
        .and_then(|m| MisalignmentRange::spanned(&m));
    let Some(replay) = &opts.replay else {
        return Ok((range, None));
    };
    let chosen = if simulated_without_truth(&folder) {
        Err(replay_error(dir, &folder, ""))
    } else {
        choose(
            &folder.with_misalignments(),
            folder.gravity()?,
            cell,
            replay,
        )
        .map_err(|e| replay_error(dir, &folder, e))
    };
    let (choice, unsegmented) = match chosen {
        Ok(c) => c,
        Err(e) if opts.replay_optional => {
            *no_replay = Some(e.to_string());
            return Ok((range, None));
        }
        Err(e) => return Err(e.into()),
    };
    if let Some(e) = unsegmented {
        warnings.push(format!(
            "{}: the demonstrations do not segment ({e}); the replay's constraint force is measured as one state",
            dir.display()
        ));
    }
    Ok((range, Some(choice)))
}

/// Demonstrations the simulator wrote (their metadata has its `seed`), or
/// beside others that have one, without their ground-truth sidecar: their
/// misalignment is lost, not absent (a recording of a real arm has none).
fn simulated_without_truth(folder: &DemoFolder) -> bool {
    let missing = folder.demos.iter().filter(|d| d.truth.is_none());
    let some_have = folder.demos.iter().any(|d| d.truth.is_some());
    missing
        .clone()
        .any(|d| some_have || d.file.metadata.seed.is_some())
}

/// Why the replay baseline could not be chosen: D0017 when demonstrations
/// lack their ground-truth sidecar (each was then judged against the
/// nominal workpiece, not the one it was recorded on), else the reason.
fn replay_error(dir: &Path, folder: &DemoFolder, e: impl std::fmt::Display) -> Coded {
    let missing: Vec<&str> = folder
        .demos
        .iter()
        .filter(|d| d.truth.is_none())
        .map(|d| d.name())
        .collect();
    if missing.is_empty() {
        return Coded::at(Code::NoReplay, dir, e.to_string());
    }
    Coded::at(
        Code::DemoNoTruth,
        dir,
        format!(
            "no ground-truth sidecar (NAME.truth.json) for {} of {} demonstrations ({}): the replay baseline would judge each against the nominal workpiece, not the one it was recorded on{}; copy the sidecars `phd demonstrate` wrote beside them",
            missing.len(),
            folder.demos.len(),
            missing.join(", "),
            Some(e.to_string())
                .filter(|e| !e.is_empty())
                .map_or(String::new(), |e| format!(" ({e})"))
        ),
    )
}

/// The cell of an evaluation and its baseline, before any trial runs.
#[derive(Debug, Clone)]
pub struct Prepared {
    /// The world placed for the plan's robot, in the demonstrated range
    /// unless `world_range`.
    pub cell: Cell,
    pub choice: Option<Choice>,
    pub warnings: Vec<String>,
    pub no_replay: Option<String>,
}

/// Checks the options and reads the world and the demonstrations.
pub fn prepare(opts: &SimOptions, plan: &Plan) -> Result<Prepared> {
    validate(opts)?;
    let (world, _) = super::world::resolve(&opts.world)?;
    // The script is in its robot's base frame: place the world for it.
    let mut cell = Cell::for_robot(world, plan.robot.as_deref());
    let mut warnings = Vec::new();
    let mut no_replay = None;
    let (range, choice) = from_demos(opts, &cell, &mut warnings, &mut no_replay)?;
    if !opts.world_range {
        cell.range = range;
    }
    Ok(Prepared {
        cell,
        choice,
        warnings,
        no_replay,
    })
}

/// Runs the evaluation of `plan`; `progress` is called once per trial.
pub fn run(
    opts: &SimOptions,
    plan: &Plan,
    progress: &(dyn Fn(Method) + Sync),
) -> Result<Evaluated> {
    let prepared = prepare(opts, plan)?;
    let evaluation = Evaluation {
        script: &opts.script,
        plan,
        cell: &prepared.cell,
        trials: opts.trials,
        config: opts.config,
        threads: opts.threads,
        baseline: prepared.choice.as_ref().zip(opts.replay),
        shard: opts.shard,
    };
    let (report, timing) = evaluate(&evaluation, progress);
    Ok(Evaluated {
        report,
        timing,
        warnings: prepared.warnings,
        no_replay: prepared.no_replay,
    })
}
