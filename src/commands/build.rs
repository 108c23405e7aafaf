//! `phd build`: a checked script to a target's program. With `--target
//! movemaster`, a line-numbered Movemaster command file for the profile's
//! robot (RV-M1 by default), or the diagnostics of what it cannot do.

use super::check::{check_file, RobotArgs, Target};
use anyhow::{bail, Context, Result};
use phd_compiler::check::robot::load_chain;
use phd_compiler::diagnostics::{has_errors, render_all};
use phd_targets::movemaster::{self, Arm};
use phd_targets::Profile;
use std::io::IsTerminal;
use std::path::PathBuf;
use std::process::ExitCode;

#[derive(clap::Args)]
pub struct Args {
    /// The script to build.
    pub file: PathBuf,
    #[command(flatten)]
    pub robot: RobotArgs,
    /// The target profile (TOML); default: the RV-M1 profile shipped with phd.
    #[arg(long)]
    pub profile: Option<PathBuf>,
    /// Where to write the program; default: the script with `.mvm`.
    #[arg(short, long)]
    pub output: Option<PathBuf>,
    /// One line per diagnostic instead of the full reports (`phd demo`).
    #[arg(skip)]
    pub brief: bool,
}

pub fn run(args: &Args) -> Result<ExitCode> {
    if args.robot.target != Some(Target::Movemaster) {
        bail!("`phd build` needs `--target movemaster` (the only backend that writes a program)");
    }
    let Some(urdf_path) = &args.robot.robot else {
        bail!("`phd build` needs `--robot URDF` to check that every position is reachable");
    };
    let profile = profile_of(args.profile.as_deref())?;
    let color = std::io::stderr().is_terminal();
    let name = args.file.display().to_string();
    // The backend checks the target itself, with the profile's knowledge
    // (contact inputs, the wrist): the checker's generic capability check
    // would reject a velocity predicate that lowers as a lost contact.
    let model_only = RobotArgs {
        target: None,
        ..args.robot.clone()
    };
    let (source, diagnostics) = check_file(&args.file, &model_only)?;
    if has_errors(&diagnostics) {
        eprint!("{}", render_all(&diagnostics, &name, &source, color));
        eprintln!("{name}: not built");
        return Ok(ExitCode::from(1));
    }
    let parsed = phd_compiler::parse(&source);
    let plan = phd_compiler::plan::lower(&parsed.file, &source)
        .map_err(|e| anyhow::anyhow!("{name}: {e}"))?;
    let urdf = std::fs::read_to_string(urdf_path)
        .with_context(|| format!("reading {}", urdf_path.display()))?;
    let (chain, _) = load_chain(
        &urdf,
        &urdf_path.display().to_string(),
        args.robot.base.as_deref(),
        args.robot.tip.as_deref(),
        &parsed.file,
    )
    .map_err(|d| anyhow::anyhow!("{}: {}", urdf_path.display(), d.message))?;
    let arm = Arm::new(chain, plan.tool_offset_mm.z.round());
    // The header names the script by its file name, so the bytes do not
    // depend on the directory the build ran in.
    let script_name = args
        .file
        .file_name()
        .map_or(name.clone(), |n| n.to_string_lossy().into_owned());
    match movemaster::command_file(&plan, &script_name, &source, &profile, Some(&arm)) {
        Ok(file) => {
            let out = args
                .output
                .clone()
                .unwrap_or_else(|| args.file.with_extension("mvm"));
            std::fs::write(&out, file.as_bytes())
                .with_context(|| format!("writing {}", out.display()))?;
            let lines = file.lines().filter(|l| !l.starts_with(';')).count();
            eprintln!("{name}: wrote {} ({lines} commands)", out.display());
            Ok(ExitCode::SUCCESS)
        }
        Err(ds) => {
            if args.brief {
                for d in &ds {
                    eprintln!("  [{}] {}", d.code.id(), d.message);
                }
            } else {
                eprint!("{}", movemaster::render_all(&ds, &name, &source, color));
            }
            eprintln!(
                "{name}: {} error(s), not built for `{}`",
                ds.len(),
                profile.name
            );
            Ok(ExitCode::from(1))
        }
    }
}

/// The target profile of `--profile FILE`, or the built-in RV-M1 one.
pub fn profile_of(path: Option<&std::path::Path>) -> Result<Profile> {
    Ok(match path {
        Some(p) => {
            let text =
                std::fs::read_to_string(p).with_context(|| format!("reading {}", p.display()))?;
            Profile::from_toml_str(&text, &p.display().to_string())?
        }
        None => Profile::rv_m1(),
    })
}
