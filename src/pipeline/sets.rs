//! Evaluation across fresh demonstration sets (`phd eval`): what a new user
//! meets with demonstrations nobody tuned the analysis to. Each set is
//! simulated (`phd demonstrate`), analysed (`phd analyze`), formatted and
//! checked against the robot the script names (`phd fmt --check`, `phd
//! check --target lcm`), and its script and replay baseline are run on the
//! same misaligned workpieces (`phd sim --baseline replay`), all through
//! the files a user would have. Sets are independent and seeded, so a run
//! can be split into shards ([`Shard`]) and merged
//! (`phd_eval::sets::SetsReport::merge`).

use anyhow::{bail, Context, Result};
use phd_eval::replay::ReplayConfig;
use phd_eval::sets::{SetOutcome, SetResult, SetsReport, SetsRun};
use phd_eval::{Method, TrialConfig};
use std::path::{Path, PathBuf};

use super::analyze::{analyze, AnalyzeOptions};
use super::check::{check_file_with, text_problems, Checked, LoadedRobot, RobotSpec, Target};
use super::evaluate::SimOptions;
use super::files::write_atomically;

pub use phd_eval::shard::{BadShard, Shard};

/// What to run.
#[derive(Debug, Clone)]
pub struct SetsOptions {
    pub run: SetsRun,
    pub shard: Option<Shard>,
    pub rate_hz: f64,
    pub threads: usize,
    /// Keep each set's files under this folder (`set_000/` …); otherwise
    /// they live in a temporary folder that is removed.
    pub keep: Option<PathBuf>,
}

/// Progress: a set begins a step.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Step {
    Demonstrate,
    Analyze,
    Check,
    Trial(Method),
    Done,
}

/// The seed of set `index`'s first trial: far from any other set's.
pub fn trial_seed(set_seed: u64) -> u64 {
    set_seed.wrapping_mul(10_000)
}

/// Runs the sets of `opts` (the shard's, or all).
pub fn run(opts: &SetsOptions, progress: &(dyn Fn(usize, Step) + Sync)) -> Result<SetsReport> {
    if opts.run.sets == 0 || opts.run.demonstrations == 0 {
        return Err(super::coded::bad_argument(
            "--sets/--count",
            "sets and demonstrations must each be at least 1",
        ));
    }
    let (world, text) = super::world::resolve(&opts.run.world)?;
    let temp = tempfile::tempdir().context("creating a temporary folder")?;
    let base = opts
        .keep
        .clone()
        .unwrap_or_else(|| temp.path().to_path_buf());
    std::fs::create_dir_all(&base).with_context(|| format!("cannot create {}", base.display()))?;
    let urdf = base.join("rv_m1.urdf");
    std::fs::write(&urdf, super::demo::RV_M1_URDF)
        .with_context(|| format!("cannot write {}", urdf.display()))?;
    let mut sets = Vec::new();
    for index in Shard::indices(opts.shard, opts.run.sets) {
        let seed = opts.run.seed + index as u64;
        let dir = base.join(format!("set_{index:03}"));
        let set = Set {
            opts,
            index,
            seed,
            dir: &dir,
            urdf: &urdf,
            progress,
        };
        sets.push(set.run(&world, &text)?);
        progress(index, Step::Done);
    }
    Ok(SetsReport::new(opts.run.clone(), opts.shard, sets))
}

struct Set<'a> {
    opts: &'a SetsOptions,
    index: usize,
    seed: u64,
    dir: &'a Path,
    urdf: &'a Path,
    progress: &'a (dyn Fn(usize, Step) + Sync),
}

impl Set<'_> {
    fn result(&self, outcome: SetOutcome) -> SetResult {
        SetResult {
            index: self.index,
            seed: self.seed,
            trial_seed: trial_seed(self.seed),
            outcome,
        }
    }

    fn run(&self, world: &phd_sim::World, text: &str) -> Result<SetResult> {
        (self.progress)(self.index, Step::Demonstrate);
        let demos = self.dir.join("demos");
        let count = self.opts.run.demonstrations;
        super::demonstrate::write_demonstrations(world, text, count, self.seed, &demos)?;
        (self.progress)(self.index, Step::Analyze);
        let script = self.dir.join("task.phd");
        let analyzed = match analyze(&AnalyzeOptions::new(demos.clone()), false) {
            Ok(a) => a,
            Err(e) => {
                return Ok(self.result(SetOutcome::NotAnalysed {
                    why: format!("{e:#}"),
                }))
            }
        };
        write_atomically(&script, &analyzed.script)?;
        (self.progress)(self.index, Step::Check);
        let loaded = LoadedRobot::load(&self.robot())?;
        let checked = check_file_with(&script, &loaded)?;
        if let Some(problems) = problems(&checked, &loaded) {
            return Ok(self.result(SetOutcome::NotChecked {
                diagnostics: problems,
            }));
        }
        let Some(plan) = checked.plan()? else {
            bail!("{}: checked but does not lower", checked.name);
        };
        // Without trials the run counts the sets that analyse and check.
        if self.opts.run.trials == 0 {
            return Ok(self.result(SetOutcome::Checked));
        }
        let sim = SimOptions {
            script: checked.name.clone(),
            world: self.opts.run.world.clone(),
            trials: self.opts.run.trials,
            config: TrialConfig {
                rate_hz: self.opts.rate_hz,
                seed: trial_seed(self.seed),
            },
            demos: Some(demos),
            replay: Some(ReplayConfig::default()),
            world_range: self.opts.run.world_range,
            threads: self.opts.threads,
            shard: None,
            replay_optional: true,
        };
        let index = self.index;
        let e = super::evaluate::run(&sim, &plan, &|m| (self.progress)(index, Step::Trial(m)))?;
        let summary = |m| e.report.method(m).and_then(|r| r.summary.clone());
        let Some(task) = summary(Method::Task) else {
            bail!("set {}: no task trials", self.index);
        };
        Ok(self.result(SetOutcome::Evaluated {
            task,
            replay: summary(Method::Replay),
            no_replay: e.no_replay,
        }))
    }

    fn robot(&self) -> RobotSpec {
        RobotSpec {
            urdf: Some(self.urdf.to_path_buf()),
            base: None,
            tip: None,
            target: Some(Target::Lcm),
            profile: None,
        }
    }
}

/// What keeps a script from being used as analysed (see
/// [`super::check::text_problems`]); None if it is fine.
fn problems(checked: &Checked, loaded: &LoadedRobot) -> Option<Vec<String>> {
    let out = text_problems(&checked.name, &checked.source, loaded);
    (!out.is_empty()).then_some(out)
}
