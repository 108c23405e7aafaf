//! `phd analyze DIR -o task.phd`: demonstrations to a complete task script
//! (thesis ch. 2–5): segmentation, free-motion and contact analysis per
//! subtask, termination conditions, a `supervise` envelope. The
//! demonstrations are in the world frame; the script is written in the
//! robot's base frame through the world's `[placement]` (DIR/world.toml).

use anyhow::{anyhow, Context, Result};
use indicatif::{ProgressBar, ProgressStyle};
use phd_analysis::contact::GravityLoad;
use phd_analysis::task::{analyze_task, Placement, Stage, SubtaskKind, TaskAnalysis, TaskOptions};
use phd_demo::Demonstration;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

#[derive(clap::Args)]
pub struct Args {
    /// Directory of demonstration CSV files (as `phd demonstrate` writes).
    pub dir: PathBuf,
    /// The task script to write.
    #[arg(short, long, default_value = "task.phd")]
    pub out: PathBuf,
    /// Buffer b kept from the free-space region's boundary, mm (§2.2.5).
    #[arg(long, default_value_t = 2.5)]
    pub buffer_mm: f64,
    /// The robot the script is for (its `robot` statement).
    #[arg(long, default_value = "rv_m1")]
    pub robot: String,
    /// The tool point (the held sphere's centre) in the flange frame, mm.
    #[arg(long, value_delimiter = ',', allow_negative_numbers = true, default_values_t = [0.0, 0.0, 105.0])]
    pub tool_mm: Vec<f64>,
    /// Keep the script in the demonstrations' (world) frame rather than the
    /// robot base frame of DIR/world.toml's `[placement]`.
    #[arg(long)]
    pub world_frame: bool,
    /// The task's name; default: from the directory's name.
    #[arg(long)]
    pub name: Option<String>,
    /// Also write a machine-readable summary (JSON) here (`-` for stdout).
    #[arg(long)]
    pub json: Option<PathBuf>,
}

fn dir_name(dir: &Path) -> String {
    dir.canonicalize()
        .ok()
        .and_then(|p| p.file_name().map(|s| s.to_string_lossy().into_owned()))
        .unwrap_or_else(|| "task".into())
}

/// A task name: letters, digits and `_`, not a keyword, not a digit first.
fn task_name_from(raw: &str) -> String {
    let name: String = raw
        .chars()
        .map(|c| if c.is_ascii_alphanumeric() { c } else { '_' })
        .collect();
    if name.is_empty()
        || name.starts_with(|c: char| c.is_ascii_digit())
        || phd_compiler::syntax::is_keyword(&name)
    {
        format!("task_{name}")
    } else {
        name
    }
}

fn metadata_number(file: &phd_demo::DemoFile, key: &str, shown: &str) -> Result<Option<Vec<f64>>> {
    file.metadata
        .get(key)
        .map(|v| {
            v.split(',')
                .map(|x| x.trim().parse::<f64>())
                .collect::<Result<Vec<f64>, _>>()
                .map_err(|_| anyhow!("{shown}: metadata `{key}: {v}` is not a number list"))
        })
        .transpose()
}

/// The tool's weight on the sensor, from the CSV metadata (the same in every
/// file, or the analysis would mix recordings).
pub(super) fn gravity_of(files: &[phd_demo::DemoFile]) -> Result<GravityLoad> {
    let mut load: Option<GravityLoad> = None;
    for f in files {
        let name = &f.demonstration.name;
        let mass = metadata_number(f, "tool_mass_kg", name)?.and_then(|v| v.first().copied());
        let g = metadata_number(f, "gravity_m_per_s2", name)?;
        let this = GravityLoad {
            tool_mass_kg: mass.unwrap_or(0.0),
            gravity_m_per_s2: match g.as_deref() {
                Some([x, y, z]) => [*x, *y, *z],
                Some(_) => return Err(anyhow!("{name}: gravity_m_per_s2 needs 3 numbers")),
                None => [0.0, 0.0, -9.81],
            },
        };
        match load {
            None => load = Some(this),
            Some(l) if l != this => {
                return Err(anyhow!(
                    "{name}: tool mass or gravity differs from the other demonstrations"
                ))
            }
            Some(_) => {}
        }
    }
    Ok(load.unwrap_or(GravityLoad::NONE))
}

/// The placement of DIR/world.toml, if there is one.
fn placement_of(dir: &Path) -> Result<Option<Placement>> {
    let path = dir.join("world.toml");
    if !path.is_file() {
        return Ok(None);
    }
    let shown = path.display().to_string();
    let text = std::fs::read_to_string(&path).with_context(|| format!("cannot read {shown}"))?;
    let world = phd_sim::World::from_toml_str(&text, &shown).map_err(|e| anyhow!("{e}"))?;
    Ok(Some(world.spec.placement))
}

/// Reads and analyses DIR; what `phd demo` calls too.
pub fn analyze_dir(args: &Args, progress: bool) -> Result<(TaskAnalysis, Vec<Demonstration>)> {
    let files = super::demo_dir::read(&args.dir)?;
    let gravity = gravity_of(&files)?;
    let placement = if args.world_frame {
        None
    } else {
        placement_of(&args.dir)?
    };
    let demos: Vec<Demonstration> = files
        .into_iter()
        .map(|f| match &placement {
            Some(p) => p.apply(&f.demonstration),
            None => f.demonstration,
        })
        .collect();
    let tool: [f64; 3] = <[f64; 3]>::try_from(args.tool_mm.as_slice())
        .map_err(|_| anyhow!("--tool-mm needs 3 numbers, not {:?}", args.tool_mm))?;
    let frame = match &placement {
        Some(p) => format!(
            "robot base frame (world placed at {:?} mm, yaw {} deg)",
            p.origin_mm, p.yaw_deg
        ),
        None => "demonstration (world) frame".into(),
    };
    let mut opts = TaskOptions {
        name: match &args.name {
            Some(n) => task_name_from(n),
            None => task_name_from(&dir_name(&args.dir)),
        },
        robot: Some(args.robot.clone()),
        tool: Some(("sphere_gripper".into(), tool)),
        gravity,
        free_motion: Default::default(),
        contact: Default::default(),
        segmentation: Default::default(),
        termination: Default::default(),
        provenance: format!(
            "Generated by `phd analyze` from {} demonstrations in {}.\nCoordinates: {frame}.",
            demos.len(),
            args.dir.display()
        ),
    };
    opts.free_motion.buffer_mm = args.buffer_mm;
    let bar = if progress {
        ProgressBar::new(1)
    } else {
        ProgressBar::hidden()
    };
    bar.set_style(
        ProgressStyle::with_template("{prefix:>10} [{bar:30}] {pos}/{len} {msg}")
            .unwrap_or_else(|_| ProgressStyle::default_bar())
            .progress_chars("=> "),
    );
    bar.set_prefix("analyze");
    bar.set_message("segmenting");
    let analysis = analyze_task(&demos, &opts, &mut |stage| match stage {
        Stage::Segmented { subtasks } => {
            bar.set_length(subtasks as u64);
            bar.set_message("subtasks");
        }
        Stage::Subtask { index } => bar.set_position(index as u64 + 1),
    })
    .map_err(|e| anyhow!("{}: {e}", args.dir.display()))?;
    bar.finish_and_clear();
    Ok((analysis, demos))
}

pub fn kind_name(kind: SubtaskKind) -> &'static str {
    use phd_analysis::contact::Configuration as C;
    match kind {
        SubtaskKind::Free => "free motion",
        SubtaskKind::Contact(C::Free) => "contact, free",
        SubtaskKind::Contact(C::OneSurface) => "one surface",
        SubtaskKind::Contact(C::TwoSurfaces) => "two surfaces",
        SubtaskKind::Contact(C::Ambiguous) => "ambiguous",
    }
}

/// The JSON summary.
pub fn summary_json(
    analysis: &TaskAnalysis,
    demos: &[Demonstration],
    out: &Path,
) -> serde_json::Value {
    serde_json::json!({
        "script": out.display().to_string(),
        "demonstrations": demos.iter().map(|d| d.name.clone()).collect::<Vec<_>>(),
        "envelope": {
            "force_max_n": analysis.envelope.force_max_n,
            "speed_max_mm_s": analysis.envelope.speed_max_mm_s,
        },
        "subtasks": analysis.subtasks.iter().map(|s| serde_json::json!({
            "name": s.name,
            "kind": kind_name(s.kind),
            "termination": s.termination,
            "speed_mm_s": s.speed_mm_s,
            "ranges": s.ranges.iter().map(|r| [r.start, r.end]).collect::<Vec<_>>(),
        })).collect::<Vec<_>>(),
    })
}

pub fn run(args: &Args) -> Result<ExitCode> {
    let (analysis, demos) = analyze_dir(args, true)?;
    let text = phd_compiler::printer::print(&analysis.file);
    super::fmt::write_atomically(&args.out, &text)?;
    println!(
        "{}: {} demonstrations, {} subtasks",
        args.out.display(),
        demos.len(),
        analysis.subtasks.len()
    );
    for (i, s) in analysis.subtasks.iter().enumerate() {
        println!(
            "  {:>2}. {:<24} {:<13} {:>4} mm/s  {}",
            i + 1,
            s.name,
            kind_name(s.kind),
            s.speed_mm_s,
            s.termination
        );
    }
    if let Some(json) = &args.json {
        let value = summary_json(&analysis, &demos, &args.out);
        let text = serde_json::to_string_pretty(&value)?;
        if json.as_os_str() == "-" {
            println!("{text}");
        } else {
            std::fs::write(json, text)
                .with_context(|| format!("cannot write {}", json.display()))?;
        }
    }
    Ok(ExitCode::SUCCESS)
}
