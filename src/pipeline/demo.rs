//! The whole pipeline on a simulated task, as a user meets it first:
//! simulated demonstrations → analysis → task.phd → format and check
//! against the RV-M1 model → Movemaster command file (checked by the
//! emulator's loader) → a run over LCM (memq://, in process, recorded as an
//! event log) against the simulated robot on a misaligned workpiece →
//! Monte Carlo against the replay baseline → the report. Every artefact
//! goes to one folder; [`DemoSummary`] says how each step went. With an
//! arm ([`DemoOptions::arm`]) the script is analysed and checked for the
//! Drake peer's model of it, the Movemaster file is not built (it is the
//! RV-M1's), and the run and the Monte Carlo are on the Drake peer
//! ([`super::drake_sim`]).

use anyhow::{Context, Result};
use indicatif::{ProgressBar, ProgressStyle};
use phd_eval::replay::ReplayConfig;
use phd_eval::{SimReport, TrialConfig, EVALUATION_RATE_HZ};
use serde::{Deserialize, Serialize};
use std::path::PathBuf;
use std::time::Instant;

use super::analyze::{kind_name, AnalysisSummary, AnalyzeOptions};
use super::check::{build_movemaster, check_file, Built, Checked, RobotSpec, Target};
use super::drake_peer::PeerArm;
use super::drake_sim::DrakeOptions;
use super::evaluate::SimOptions;
use super::files::write_atomically;

/// The RV-M1 model, shipped inside the binary so `phd demo` runs anywhere.
pub const RV_M1_URDF: &str = include_str!("../../targets/robots/rv_m1.urdf");

/// What to run.
#[derive(Debug, Clone)]
pub struct DemoOptions {
    /// A built-in world or a world file.
    pub world: String,
    /// The folder for the artefacts; default `phd-demo-WORLD`.
    pub out: Option<PathBuf>,
    pub count: usize,
    /// Seed of the demonstrations and of the run's workpiece misalignment;
    /// the Monte Carlo trials start at seed 1000 + this.
    pub seed: u64,
    /// Monte Carlo trials of the script and of the replay baseline; 0 skips.
    pub trials: usize,
    /// Spinners and progress bars on standard error.
    pub progress: bool,
    /// Run on this Drake arm instead of the RV-M1 and phd-sim.
    pub arm: Option<PeerArm>,
}

/// What `phd demo --arm` says without the Drake venv.
pub fn drake_missing(arm: PeerArm) -> String {
    format!(
        "`phd demo --arm {}` runs the pipeline on the Drake peer, which needs its Python venv (target/drake-venv, drake==1.51.1): run runtime/peers/setup_drake.sh in the checkout this phd was built from (scripts/bootstrap does), or leave out --arm for the RV-M1 on phd-sim",
        arm.name()
    )
}

/// How a step went.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Status {
    Ok,
    /// The robot cannot do this task: the diagnostics say why (not a fault
    /// of the pipeline).
    NotPossible,
    Failed,
}

impl Status {
    fn of(ok: bool) -> Status {
        if ok {
            Status::Ok
        } else {
            Status::Failed
        }
    }

    pub fn word(self) -> &'static str {
        match self {
            Status::Ok => "ok",
            Status::NotPossible => "n/a",
            Status::Failed => "FAIL",
        }
    }
}

/// One line of the summary.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct StepResult {
    pub step: String,
    pub status: Status,
    pub detail: String,
    /// Lines to show under it (warnings, codes), one each.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub lines: Vec<String>,
}

impl StepResult {
    fn new(step: &str, status: Status, detail: String) -> StepResult {
        StepResult {
            step: step.into(),
            status,
            detail,
            lines: Vec::new(),
        }
    }
}

/// What `phd demo` did: `summary.json`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct DemoSummary {
    pub world: String,
    pub out: PathBuf,
    pub seconds: f64,
    pub steps: Vec<StepResult>,
}

impl DemoSummary {
    /// Whether any step failed (a step the robot cannot do is not a failure).
    pub fn failed(&self) -> bool {
        self.steps.iter().any(|s| s.status == Status::Failed)
    }
}

fn spinner(progress: bool, step: &str) -> ProgressBar {
    if !progress {
        return ProgressBar::hidden();
    }
    let bar = ProgressBar::new_spinner();
    bar.set_style(
        ProgressStyle::with_template("{spinner} {prefix:>12} {msg}")
            .unwrap_or_else(|_| ProgressStyle::default_spinner()),
    );
    bar.set_prefix(step.to_string());
    bar.enable_steady_tick(std::time::Duration::from_millis(120));
    bar
}

/// The folder and what the steps share.
struct Run<'a> {
    opts: &'a DemoOptions,
    world: phd_sim::World,
    world_text: String,
    out: PathBuf,
    urdf: PathBuf,
    drake: Option<DrakeOptions>,
}

impl Run<'_> {
    fn demos_dir(&self) -> PathBuf {
        self.out.join("demos")
    }

    fn script(&self) -> PathBuf {
        self.out.join("task.phd")
    }

    /// The robot the script is for, in words.
    fn robot_name(&self) -> String {
        match &self.drake {
            Some(d) => format!("the Drake {}'s model", d.arm.name()),
            None => "the RV-M1 model".into(),
        }
    }

    fn robot(&self, target: Target) -> RobotSpec {
        RobotSpec {
            urdf: Some(self.urdf.clone()),
            base: None,
            tip: None,
            target: Some(target),
            profile: None,
        }
    }
}

/// Runs the whole pipeline.
pub fn run(opts: &DemoOptions) -> Result<DemoSummary> {
    let started = Instant::now();
    let (world, world_text) = super::world::resolve(&opts.world)?;
    let out = opts
        .out
        .clone()
        .unwrap_or_else(|| PathBuf::from(format!("phd-demo-{}", world.spec.name)));
    let drake = match opts.arm {
        Some(arm) => Some(DrakeOptions {
            arm,
            python: super::drake_peer::require_python(&drake_missing(arm))?,
            urdf: None,
        }),
        None => None,
    };
    std::fs::create_dir_all(&out).with_context(|| format!("cannot create {}", out.display()))?;
    let urdf = match &drake {
        Some(d) => d.arm.model(),
        None => {
            let urdf = out.join("rv_m1.urdf");
            std::fs::write(&urdf, RV_M1_URDF)
                .with_context(|| format!("cannot write {}", urdf.display()))?;
            urdf
        }
    };
    let run = Run {
        opts,
        world,
        world_text,
        out,
        urdf,
        drake,
    };
    let mut steps = vec![demonstrate(&run)?, analyze(&run)?];
    let checked = check(&run)?;
    steps.push(checked.1);
    let checked = checked.0;
    steps.push(movemaster(&run, checked.as_ref())?);
    steps.push(match run.drake {
        Some(_) => drake_run(&run, checked.as_ref())?,
        None => lcm_run(&run, checked.as_ref())?,
    });
    if opts.trials > 0 {
        if let Some(c) = &checked {
            steps.push(monte_carlo(&run, c)?);
        }
    }
    steps.push(report(&run));
    let summary = DemoSummary {
        world: run.world.spec.name.clone(),
        out: run.out.clone(),
        seconds: started.elapsed().as_secs_f64(),
        steps,
    };
    let text = serde_json::to_string_pretty(&summary)? + "\n";
    write_atomically(&run.out.join("summary.json"), &text)?;
    Ok(summary)
}

fn demonstrate(run: &Run<'_>) -> Result<StepResult> {
    let bar = spinner(run.opts.progress, "demonstrate");
    let dir = run.demos_dir();
    let written = super::demonstrate::write_demonstrations(
        &run.world,
        &run.world_text,
        run.opts.count,
        run.opts.seed,
        &dir,
    )?;
    bar.finish_and_clear();
    let failed = written.failures.len();
    let mut step = StepResult::new(
        "demonstrate",
        Status::of(failed == 0),
        format!(
            "{} demonstrations of `{}` in {}/ (mean {:.0} mm, shortest {:.0} mm{})",
            run.opts.count,
            run.world.spec.name,
            dir.display(),
            written.mean_mm(),
            written.shortest_mm(),
            if failed > 0 {
                format!(", {failed} did not reach the goal")
            } else {
                String::new()
            }
        ),
    );
    step.lines = written
        .failures
        .iter()
        .map(|(name, why)| format!("warning: {name}: {why}"))
        .collect();
    Ok(step)
}

fn analyze(run: &Run<'_>) -> Result<StepResult> {
    let script = run.script();
    let opts = AnalyzeOptions {
        name: Some(run.world.spec.name.clone()),
        urdf: run.drake.as_ref().map(|_| run.urdf.clone()),
        // The peer's models end in the `tool` link at the sphere's centre,
        // as `phd analyze --robot` assumes.
        tool_mm: match run.drake {
            Some(_) => [0.0; 3],
            None => super::analyze::RV_M1_TOOL_MM,
        },
        ..AnalyzeOptions::new(run.demos_dir())
    };
    let analyzed = super::analyze::analyze(&opts, run.opts.progress)?;
    let printed = analyzed.script.clone();
    write_atomically(&script, &printed)?;
    write_atomically(
        &run.out.join("analysis.json"),
        &AnalysisSummary::of(&analyzed, &script).to_json(),
    )?;
    let kinds: Vec<String> = analyzed
        .analysis
        .subtasks
        .iter()
        .map(|s| format!("{} ({})", s.name, kind_name(s.kind)))
        .collect();
    Ok(StepResult::new(
        "analyze",
        Status::Ok,
        format!(
            "{}: {} subtasks: {}",
            script.display(),
            kinds.len(),
            kinds.join(", ")
        ),
    ))
}

/// `file:line: [CODE] message`, one line per diagnostic.
fn brief(checked: &Checked) -> Vec<String> {
    checked
        .diagnostics
        .iter()
        .map(|d| {
            let at = (d.primary_span().start as usize).min(checked.source.len());
            let line = checked.source[..at].matches('\n').count() + 1;
            format!("{}:{line}: [{}] {}", checked.name, d.code.id(), d.message)
        })
        .collect()
}

/// The canonical layout and the checks against the robot's model: the
/// checked script when it passes.
fn check(run: &Run<'_>) -> Result<(Option<Checked>, StepResult)> {
    let checked = check_file(&run.script(), &run.robot(Target::Lcm))?;
    let reparsed = phd_compiler::parse(&checked.source);
    let formatted = reparsed.diagnostics.is_empty()
        && phd_compiler::printer::print(&reparsed.file) == checked.source;
    let passes = checked.passes();
    let mut step = StepResult::new(
        "check",
        Status::of(formatted && passes),
        format!(
            "{}; {} against {} and the LCM target ({} diagnostics)",
            if formatted {
                "formatted"
            } else {
                "NOT in canonical layout"
            },
            if passes { "passes" } else { "FAILS" },
            run.robot_name(),
            checked.diagnostics.len()
        ),
    );
    step.lines = brief(&checked);
    Ok((passes.then_some(checked), step))
}

/// The Movemaster command file, then the emulator's loader.
fn movemaster(run: &Run<'_>, checked: Option<&Checked>) -> Result<StepResult> {
    const STEP: &str = "movemaster";
    let mvm = run.out.join("task.mvm");
    let _ = std::fs::remove_file(&mvm);
    if run.drake.is_some() {
        let why = "not built: the Movemaster file is the RV-M1's, the script is the arm's".into();
        return Ok(StepResult::new(STEP, Status::NotPossible, why));
    }
    if checked.is_none() {
        let why = "not built: the script does not check".into();
        return Ok(StepResult::new(STEP, Status::Failed, why));
    }
    let profile = phd_targets::Profile::rv_m1();
    let file = match build_movemaster(&run.script(), &run.robot(Target::Movemaster))? {
        Built::File { file, .. } => file,
        Built::Refused(c) => {
            // The script checked against the model for LCM: what stops it
            // now is what the Movemaster cannot do.
            let mut step = StepResult::new(
                STEP,
                Status::NotPossible,
                "not built: the RV-M1 cannot do this task as analysed (the codes below say why; `phd build` shows them in full)".into(),
            );
            step.lines = brief(&c);
            return Ok(step);
        }
    };
    write_atomically(&mvm, &file)?;
    Ok(
        match phd_targets::movemaster::emulator::load(&file, &profile, None) {
            Ok(_) => StepResult::new(
                STEP,
                Status::Ok,
                format!(
                    "{}: {} lines, accepted by the emulator",
                    mvm.display(),
                    file.lines().count()
                ),
            ),
            Err(rejections) => StepResult::new(
                STEP,
                Status::Failed,
                format!(
                    "{}: REJECTED by the emulator: {} lines, first: {:?}",
                    mvm.display(),
                    rejections.len(),
                    rejections.first()
                ),
            ),
        },
    )
}

/// The run over LCM against the simulated robot.
fn lcm_run(run: &Run<'_>, checked: Option<&Checked>) -> Result<StepResult> {
    const STEP: &str = "run (LCM)";
    let Some(plan) = checked.map(Checked::plan).transpose()?.flatten() else {
        let why = "not run: the script does not check".into();
        return Ok(StepResult::new(STEP, Status::Failed, why));
    };
    let bar = spinner(run.opts.progress, STEP);
    let log = run.out.join("run.lcmlog");
    let r = super::simulated_run::run(&run.world, plan, run.opts.seed, &log)?;
    bar.finish_and_clear();
    let outcome = r
        .outcome
        .as_ref()
        .map_or("did not end".to_string(), |o| o.to_string());
    let ended: Vec<String> = r
        .ended
        .iter()
        .map(|(name, cycle)| format!("{name} at {:.1} s", *cycle as f64 / 1000.0))
        .collect();
    let m = r.misalignment;
    let round = |v: [f64; 3], k: f64| v.map(|x| (x * k).round() / k);
    Ok(StepResult::new(
        STEP,
        Status::of(r.succeeded()),
        format!(
            "{outcome} after {:.1} s simulated (subtasks ended: {}); {:.1} mm from the goal (tolerance {} mm); misalignment {:?} mm, {:?} deg; log {}",
            r.cycles as f64 / 1000.0,
            ended.join(", "),
            r.goal_error_mm,
            r.goal_tolerance_mm,
            round(m.translation_mm, 10.0),
            round(m.rotation_deg, 100.0),
            log.display()
        ),
    ))
}

/// One run on the Drake peer on a workpiece misaligned as the run on
/// phd-sim draws it for the seed (the world's full range).
fn drake_run(run: &Run<'_>, checked: Option<&Checked>) -> Result<StepResult> {
    const STEP: &str = "run (Drake)";
    let (Some(drake), Some(checked)) = (&run.drake, checked) else {
        let why = "not run: the script does not check".into();
        return Ok(StepResult::new(STEP, Status::Failed, why));
    };
    let Some(plan) = checked.plan()? else {
        let why = "not run: the script does not check".into();
        return Ok(StepResult::new(STEP, Status::Failed, why));
    };
    let opts = SimOptions {
        script: checked.name.clone(),
        world: run.opts.world.clone(),
        trials: 1,
        config: TrialConfig {
            rate_hz: EVALUATION_RATE_HZ,
            seed: run.opts.seed,
        },
        demos: None,
        replay: None,
        world_range: true,
        replay_optional: false,
        shard: None,
        threads: 1,
    };
    let bar = spinner(run.opts.progress, STEP);
    let evaluated = super::drake_sim::run(&opts, drake, &plan, &|_| {})?;
    bar.finish_and_clear();
    let Some(t) = evaluated.report.methods[0].trials.first() else {
        return Ok(StepResult::new(STEP, Status::Failed, "no trial ran".into()));
    };
    let engine = t.engine.as_ref();
    let m = t.misalignment;
    let round = |v: [f64; 3], k: f64| v.map(|x| (x * k).round() / k);
    Ok(StepResult::new(
        STEP,
        Status::of(t.success),
        format!(
            "{} on the Drake {} after {:.1} s simulated; {:.1} mm from the goal (tolerance {} mm), peak constraint force {:.2} N at the sensor rate (Drake's contact results, every step: {:.2} N); misalignment {:?} mm, {:?} deg",
            t.outcome,
            drake.arm.name(),
            t.time_s,
            t.goal_error_mm,
            evaluated.report.goal_tolerance_mm,
            t.peak_constraint_force_n,
            engine.map_or(f64::NAN, |e| e.peak_constraint_force_n),
            round(m.translation_mm, 10.0),
            round(m.rotation_deg, 100.0),
        ),
    ))
}

/// The script and the replay baseline on the same misaligned workpieces;
/// `sim.json` is the report.
fn monte_carlo(run: &Run<'_>, checked: &Checked) -> Result<StepResult> {
    let Some(plan) = checked.plan()? else {
        return Ok(StepResult::new(
            "monte carlo",
            Status::Failed,
            "does not check".into(),
        ));
    };
    let opts = SimOptions {
        script: checked.name.clone(),
        world: run.opts.world.clone(),
        trials: run.opts.trials,
        config: TrialConfig {
            rate_hz: EVALUATION_RATE_HZ,
            seed: 1000 + run.opts.seed,
        },
        demos: Some(run.demos_dir()),
        replay: Some(ReplayConfig::default()),
        world_range: false,
        replay_optional: false,
        shard: None,
        threads: std::thread::available_parallelism().map_or(1, std::num::NonZeroUsize::get),
    };
    let bar = spinner(run.opts.progress, "monte carlo");
    let evaluated = match &run.drake {
        Some(d) => super::drake_sim::run(&opts, d, &plan, &|_| {})?,
        None => super::evaluate::run(&opts, &plan, &|_| {})?,
    };
    bar.finish_and_clear();
    let path = run.out.join("sim.json");
    write_atomically(&path, &evaluated.report.to_json())?;
    let mut step = StepResult::new(
        "monte carlo",
        Status::Ok,
        format!(
            "{} on misaligned workpieces; {}",
            methods_line(&evaluated.report),
            path.display()
        ),
    );
    step.lines = evaluated
        .warnings
        .iter()
        .map(|w| format!("warning: {w}"))
        .collect();
    Ok(step)
}

/// `task 20/20 (84-100 %), replay 0/20 (0-16 %)`.
fn methods_line(report: &SimReport) -> String {
    report
        .methods
        .iter()
        .filter_map(|m| {
            let s = m.summary.as_ref()?;
            Some(format!(
                "{} {}/{} ({:.0}-{:.0} %)",
                m.method.name(),
                s.successes,
                s.trials,
                100.0 * s.success_ci95[0],
                100.0 * s.success_ci95[1]
            ))
        })
        .collect::<Vec<_>>()
        .join(", ")
}

fn report(run: &Run<'_>) -> StepResult {
    let out = run.out.join("report.html");
    match super::report::write_report(&run.out, &out, None) {
        Ok(line) => StepResult::new("report", Status::Ok, line),
        Err(e) => StepResult::new("report", Status::Failed, format!("{e:#}")),
    }
}
