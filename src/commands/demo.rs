//! `phd demo`: the whole pipeline on a simulated task, as a user meets it
//! first. Simulated demonstrations → analysis → task.phd → format and check
//! against the RV-M1 model → Movemaster command file (checked by the
//! emulator's loader) → a run over LCM (memq://, in process, recorded as an
//! event log) against the simulated compliant robot on a misaligned
//! workpiece → a summary. Every artefact goes to one folder.

use super::check::{check_file, RobotArgs, Target};
use anyhow::{anyhow, Context, Result};
use indicatif::{ProgressBar, ProgressStyle};
use phd_compiler::diagnostics::{has_errors, render_all};
use phd_eval::lockstep::{run_lockstep, Tamper};
use phd_eval::sim_robot::{SimRobot, SimRobotConfig};
use phd_runtime::bus::Bus;
use phd_runtime::executor::{Executor, ExecutorConfig, Outcome};
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::time::Instant;

/// The RV-M1 model, shipped inside the binary so `phd demo` runs anywhere.
const RV_M1_URDF: &str = include_str!("../../targets/robots/rv_m1.urdf");

#[derive(clap::Args)]
pub struct Args {
    /// A built-in world (corner, lid_on_box, obstacles2d, obstacles3d) or a
    /// world file (TOML).
    #[arg(long, default_value = "corner")]
    world: String,
    /// The folder for the artefacts; default `phd-demo-WORLD`.
    #[arg(long)]
    out: Option<PathBuf>,
    /// Number of demonstrations.
    #[arg(long, default_value_t = 10)]
    count: usize,
    /// Seed of the demonstrations and of the run's workpiece misalignment.
    #[arg(long, default_value_t = 1)]
    seed: u64,
    /// Monte Carlo trials of the script and of the replay baseline on
    /// misaligned workpieces (`phd sim`); 0 skips them.
    #[arg(long, default_value_t = 20)]
    trials: usize,
}

/// `phd sim`'s arguments, parsed as its command line would be.
#[derive(clap::Parser)]
struct SimCommand {
    #[command(flatten)]
    args: super::sim::Args,
}

/// How a step went.
#[derive(Clone, Copy, PartialEq, Eq)]
enum Status {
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

    fn word(self) -> &'static str {
        match self {
            Status::Ok => "ok",
            Status::NotPossible => "n/a",
            Status::Failed => "FAIL",
        }
    }
}

/// One line of the summary.
struct StepResult {
    step: &'static str,
    status: Status,
    detail: String,
}

fn spinner(step: &str) -> ProgressBar {
    let bar = ProgressBar::new_spinner();
    bar.set_style(
        ProgressStyle::with_template("{spinner} {prefix:>12} {msg}")
            .unwrap_or_else(|_| ProgressStyle::default_spinner()),
    );
    bar.set_prefix(step.to_string());
    bar.enable_steady_tick(std::time::Duration::from_millis(120));
    bar
}

pub fn run(args: &Args) -> Result<ExitCode> {
    let started = Instant::now();
    let (world, text) = phd_sim::worlds::resolve(&args.world, |p| {
        Path::new(p)
            .is_file()
            .then(|| std::fs::read_to_string(p).map_err(|e| e.to_string()))
    })
    .map_err(anyhow::Error::msg)?;
    let out = args
        .out
        .clone()
        .unwrap_or_else(|| PathBuf::from(format!("phd-demo-{}", world.spec.name)));
    std::fs::create_dir_all(&out).with_context(|| format!("cannot create {}", out.display()))?;
    let urdf = out.join("rv_m1.urdf");
    std::fs::write(&urdf, RV_M1_URDF)
        .with_context(|| format!("cannot write {}", urdf.display()))?;
    let mut steps = Vec::new();

    // 1. Demonstrations.
    let bar = spinner("demonstrate");
    let demos_dir = out.join("demos");
    let written =
        super::demonstrate::write_demonstrations(&world, &text, args.count, args.seed, &demos_dir)?;
    bar.finish_and_clear();
    let shortest = written
        .lengths_mm
        .iter()
        .copied()
        .fold(f64::INFINITY, f64::min);
    let mean = written.lengths_mm.iter().sum::<f64>() / written.lengths_mm.len().max(1) as f64;
    steps.push(StepResult {
        step: "demonstrate",
        status: Status::of(written.failed == 0),
        detail: format!(
            "{} demonstrations of `{}` in {}/ (mean {mean:.0} mm, shortest {shortest:.0} mm{})",
            args.count,
            world.spec.name,
            demos_dir.display(),
            if written.failed > 0 {
                format!(", {} did not reach the goal", written.failed)
            } else {
                String::new()
            }
        ),
    });

    // 2. Analysis.
    let script = out.join("task.phd");
    let analyze_args = super::analyze::Args {
        dir: demos_dir.clone(),
        out: script.clone(),
        buffer_mm: 2.5,
        robot: "rv_m1".into(),
        tool_mm: vec![0.0, 0.0, 105.0],
        world_frame: false,
        name: Some(world.spec.name.clone()),
        json: None,
    };
    let (analysis, demos) = super::analyze::analyze_dir(&analyze_args, true)?;
    let printed = phd_compiler::printer::print(&analysis.file);
    super::fmt::write_atomically(&script, &printed)?;
    let json = super::analyze::summary_json(&analysis, &demos, &script);
    std::fs::write(
        out.join("analysis.json"),
        serde_json::to_string_pretty(&json)?,
    )?;
    let kinds: Vec<String> = analysis
        .subtasks
        .iter()
        .map(|s| format!("{} ({})", s.name, super::analyze::kind_name(s.kind)))
        .collect();
    steps.push(StepResult {
        step: "analyze",
        status: Status::Ok,
        detail: format!(
            "{}: {} subtasks: {}",
            script.display(),
            analysis.subtasks.len(),
            kinds.join(", ")
        ),
    });

    // 3. Canonical layout and checks against the robot model.
    let reparsed = phd_compiler::parse(&printed);
    let formatted =
        reparsed.diagnostics.is_empty() && phd_compiler::printer::print(&reparsed.file) == printed;
    let robot = RobotArgs {
        robot: Some(urdf.clone()),
        base: None,
        tip: None,
        target: Some(Target::Lcm),
    };
    let (source, diagnostics) = check_file(&script, &robot)?;
    let name = script.display().to_string();
    let checked = !has_errors(&diagnostics);
    if !checked {
        eprint!("{}", render_all(&diagnostics, &name, &source, false));
    } else {
        // Warnings in one line each; `phd check` shows them in full.
        for d in &diagnostics {
            let line = d.labels.first().map_or(0, |l| {
                source[..(l.span.start as usize).min(source.len())]
                    .lines()
                    .count()
            });
            eprintln!("  {name}:{line}: [{}] {}", d.code.id(), d.message);
        }
    }
    steps.push(StepResult {
        step: "check",
        status: Status::of(formatted && checked),
        detail: format!(
            "{}; {} against the RV-M1 model and the LCM target ({} diagnostics)",
            if formatted {
                "formatted"
            } else {
                "NOT in canonical layout"
            },
            if checked { "passes" } else { "FAILS" },
            diagnostics.len()
        ),
    });

    // 4. Movemaster command file, then the emulator's loader.
    let mvm = out.join("task.mvm");
    let build = super::build::Args {
        file: script.clone(),
        robot: RobotArgs {
            target: Some(Target::Movemaster),
            ..robot.clone()
        },
        profile: None,
        output: Some(mvm.clone()),
        brief: true,
    };
    let _ = std::fs::remove_file(&mvm);
    let built = checked && super::build::run(&build)? == ExitCode::SUCCESS && mvm.is_file();
    let (status, detail) = if built {
        let file = std::fs::read_to_string(&mvm)?;
        let profile = phd_targets::Profile::rv_m1();
        match phd_targets::movemaster::emulator::load(&file, &profile, None) {
            Ok(_) => (
                Status::Ok,
                format!(
                    "{}: {} lines, accepted by the emulator",
                    mvm.display(),
                    file.lines().count()
                ),
            ),
            Err(rejections) => (
                Status::Failed,
                format!(
                    "{}: REJECTED by the emulator: {} lines, first: {:?}",
                    mvm.display(),
                    rejections.len(),
                    rejections.first()
                ),
            ),
        }
    } else if checked {
        (
            Status::NotPossible,
            "not built: the RV-M1 cannot do this task as analysed (the codes above say why; `phd build` shows them in full)"
                .into(),
        )
    } else {
        (
            Status::Failed,
            "not built: the script does not check".into(),
        )
    };
    steps.push(StepResult {
        step: "movemaster",
        status,
        detail,
    });

    // 5. The run over LCM against the simulated robot.
    let bar = spinner("run (LCM)");
    let (ok, detail) = if checked {
        lcm_run(&world, &source, &name, args.seed, &out.join("run.lcmlog"))?
    } else {
        (false, "not run: the script does not check".into())
    };
    bar.finish_and_clear();
    steps.push(StepResult {
        step: "run (LCM)",
        status: Status::of(ok),
        detail,
    });

    // 6. Monte Carlo: the script and the replay baseline on the same
    // misaligned workpieces.
    if args.trials > 0 && checked {
        let sim_json = out.join("sim.json");
        let argv: Vec<String> = vec![
            "sim".into(),
            script.display().to_string(),
            "--world".into(),
            args.world.clone(),
            "--trials".into(),
            args.trials.to_string(),
            "--seed".into(),
            (1000 + args.seed).to_string(),
            "--baseline".into(),
            "replay".into(),
            "--demos".into(),
            demos_dir.display().to_string(),
            "--json".into(),
            sim_json.display().to_string(),
        ];
        let sim = <SimCommand as clap::Parser>::try_parse_from(&argv)?;
        super::sim::run(&sim.args)?;
        steps.push(monte_carlo_step(&sim_json)?);
    }

    // 7. The report.
    let report = out.join("report.html");
    match super::report::write_report(&out, &report, None) {
        Ok(line) => steps.push(StepResult {
            step: "report",
            status: Status::Ok,
            detail: line,
        }),
        Err(e) => steps.push(StepResult {
            step: "report",
            status: Status::Failed,
            detail: format!("{e:#}"),
        }),
    }

    let seconds = started.elapsed().as_secs_f64();
    println!(
        "phd demo: `{}` in {}/ ({seconds:.1} s)",
        world.spec.name,
        out.display()
    );
    for s in &steps {
        println!("  {:<11} {:<4}  {}", s.step, s.status.word(), s.detail);
    }
    let summary = serde_json::json!({
        "world": world.spec.name,
        "seconds": seconds,
        "steps": steps.iter().map(|s| serde_json::json!({
            "step": s.step,
            "status": s.status.word(),
            "detail": s.detail,
        })).collect::<Vec<_>>(),
    });
    std::fs::write(
        out.join("summary.json"),
        serde_json::to_string_pretty(&summary)?,
    )?;
    let failed = steps.iter().any(|s| s.status == Status::Failed);
    Ok(if failed {
        ExitCode::from(1)
    } else {
        ExitCode::SUCCESS
    })
}

/// The Monte Carlo line of the summary, from `phd sim`'s JSON.
fn monte_carlo_step(path: &Path) -> Result<StepResult> {
    let text =
        std::fs::read_to_string(path).with_context(|| format!("cannot read {}", path.display()))?;
    let value: serde_json::Value =
        serde_json::from_str(&text).with_context(|| format!("{}: not JSON", path.display()))?;
    let methods = value["methods"].as_array().cloned().unwrap_or_default();
    let parts: Vec<String> = methods
        .iter()
        .map(|m| {
            let s = &m["summary"];
            format!(
                "{} {}/{} ({:.0}-{:.0} %)",
                m["method"].as_str().unwrap_or("?"),
                s["successes"],
                s["trials"],
                100.0 * s["success_ci95"][0].as_f64().unwrap_or(f64::NAN),
                100.0 * s["success_ci95"][1].as_f64().unwrap_or(f64::NAN)
            )
        })
        .collect();
    Ok(StepResult {
        step: "monte carlo",
        status: if methods.is_empty() {
            Status::Failed
        } else {
            Status::Ok
        },
        detail: format!(
            "{} on misaligned workpieces; {}",
            parts.join(", "),
            path.display()
        ),
    })
}

/// Executor and simulated robot in lock step on one memq:// bus, recorded.
fn lcm_run(
    world: &phd_sim::World,
    source: &str,
    name: &str,
    seed: u64,
    log: &Path,
) -> Result<(bool, String)> {
    let parsed = phd_compiler::parse(source);
    let plan =
        phd_compiler::plan::lower(&parsed.file, source).map_err(|e| anyhow!("{name}: {e}"))?;
    let placement = world.spec.placement;
    let config = SimRobotConfig {
        seed,
        world_origin_mm: placement.origin_mm,
        world_yaw_deg: placement.yaw_deg,
        ..SimRobotConfig::default()
    };
    let mut robot = SimRobot::new(world, config);
    let misalignment = robot.misalignment();
    // memq:// keeps every message in this process: nothing on the network.
    let mut bus = Bus::new("memq://")?;
    let _ = std::fs::remove_file(log);
    bus.record(log)
        .with_context(|| format!("recording to {}", log.display()))?;
    let mut executor = Executor::new(plan, ExecutorConfig::default());
    let max_cycles = 600_000; // ten minutes at 1 kHz
    let report = run_lockstep(&mut bus, &mut executor, &mut robot, max_cycles, |_, _| {
        Tamper::Publish
    })?;
    let goal = world
        .workpiece_pose(&misalignment)
        .apply(&nalgebra::Vector3::from(world.spec.task.goal));
    let end_world = robot.to_world(robot.position_mm());
    let goal = if world.spec.task.goal_frame == "workpiece" {
        goal
    } else {
        nalgebra::Vector3::from(world.spec.task.goal)
    };
    let miss = (end_world - goal).norm();
    let done = matches!(report.outcome, Some(Outcome::Done));
    let reached = miss <= world.spec.task.goal_tolerance_mm;
    let outcome = report
        .outcome
        .map_or("did not end".to_string(), |o| o.to_string());
    let ended: Vec<String> = executor
        .ended
        .iter()
        .map(|e| format!("{} at {:.1} s", e.name, e.cycle as f64 / 1000.0))
        .collect();
    Ok((
        done && reached,
        format!(
            "{outcome} after {:.1} s simulated (subtasks ended: {}); {miss:.1} mm from the goal (tolerance {} mm); misalignment {:?} mm, {:?} deg; log {}",
            report.cycles as f64 / 1000.0,
            if ended.is_empty() { "none".to_string() } else { ended.join(", ") },
            world.spec.task.goal_tolerance_mm,
            misalignment.translation_mm.map(|v| (v * 10.0).round() / 10.0),
            misalignment.rotation_deg.map(|v| (v * 100.0).round() / 100.0),
            log.display()
        ),
    ))
}
