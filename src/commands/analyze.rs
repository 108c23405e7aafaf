//! `phd analyze DIR -o task.phd`: demonstrations to a complete task script
//! (phd::pipeline::analyze).

use anyhow::Result;
use phd::pipeline::analyze::{analyze, kind_name, AnalysisSummary, AnalyzeOptions, RV_M1_TOOL_MM};
use phd::pipeline::coded::bad_argument;
use phd::pipeline::files::{check_output, write_output, Overwrite};
use std::path::PathBuf;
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
    /// The robot model (URDF) the script is for: the script names its
    /// robot, is written in its base frame (DIR/world.toml's
    /// `[placements.ROBOT]`, else `[placement]`) and must pass `phd check`
    /// against it with the LCM target. Default: the shipped RV-M1.
    #[arg(long)]
    pub robot: Option<PathBuf>,
    /// The tool point (the held sphere's centre) in the frame of the
    /// chain's tip, mm; default: 0,0,105 (the RV-M1's sphere gripper on its
    /// flange), or 0,0,0 with --robot (the chain ends at the tool point, as
    /// runtime/peers/models' `tool` link does).
    #[arg(long, value_delimiter = ',', allow_negative_numbers = true)]
    pub tool_mm: Option<Vec<f64>>,
    /// Keep the script in the demonstrations' (world) frame rather than the
    /// robot's base frame.
    #[arg(long, conflicts_with_all = ["world_origin_mm", "world_yaw_deg"])]
    pub world_frame: bool,
    #[command(flatten)]
    pub placement: super::placement::PlacementArgs,
    /// The task's name; default: from the directory's name.
    #[arg(long)]
    pub name: Option<String>,
    /// Leave out demonstrations that follow another sequence of contact
    /// states (assumption 6) as long as at least this many agree.
    #[arg(long, default_value_t = 3)]
    pub min_demos: usize,
    /// Also write a machine-readable summary (JSON) here (`-` for stdout).
    #[arg(long)]
    pub json: Option<PathBuf>,
    /// Replace an existing script or summary (never a file of DIR).
    #[arg(long)]
    pub force: bool,
}

pub fn run(args: &Args) -> Result<ExitCode> {
    let tool_mm = match (&args.tool_mm, &args.robot) {
        (Some(v), _) => <[f64; 3]>::try_from(v.as_slice())
            .map_err(|_| bad_argument("--tool-mm", format!("needs 3 numbers, not {v:?}")))?,
        (None, None) => RV_M1_TOOL_MM,
        (None, Some(_)) => [0.0; 3],
    };
    let opts = AnalyzeOptions {
        dir: args.dir.clone(),
        buffer_mm: args.buffer_mm,
        urdf: args.robot.clone(),
        tool_mm,
        world_frame: args.world_frame,
        placement: args.placement.parse()?,
        name: args.name.clone(),
        min_demos: args.min_demos,
    };
    let policy = Overwrite::new(args.force).reading_folder(&args.dir);
    check_output(&args.out, &policy)?;
    if let Some(json) = &args.json {
        check_output(json, &policy)?;
    }
    let analyzed = analyze(&opts, true)?;
    write_output(&args.out, &analyzed.script, &policy)?;
    println!(
        "{}: {} demonstrations, {} subtasks",
        args.out.display(),
        analyzed.demos.len(),
        analyzed.analysis.subtasks.len()
    );
    for d in &analyzed.decimated {
        eprintln!("warning: decimated for the analysis: {d}");
    }
    for l in &analyzed.analysis.left_out {
        eprintln!("warning: left out: {l} (assumption 6)");
    }
    for (i, s) in analyzed.analysis.subtasks.iter().enumerate() {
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
        write_output(
            json,
            &AnalysisSummary::of(&analyzed, &args.out).to_json(),
            &policy,
        )?;
    }
    Ok(ExitCode::SUCCESS)
}
