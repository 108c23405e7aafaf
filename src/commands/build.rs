//! `phd build`: a checked script to a target's program. With `--target
//! movemaster`, a line-numbered Movemaster command file for the profile's
//! robot (RV-M1 by default), or the diagnostics of what it cannot do.

use super::check::{refuse, RobotArgs};
use anyhow::{bail, Result};
use phd::pipeline::check::{build_movemaster, profile_of, Built, Target};
use phd::pipeline::files::write_atomically;
use phd_targets::movemaster;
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
}

pub fn run(args: &Args) -> Result<ExitCode> {
    if args.robot.target != Some(Target::Movemaster) {
        bail!("`phd build` needs `--target movemaster` (the only backend that writes a program)");
    }
    if args.robot.robot.is_none() {
        bail!("`phd build` needs `--robot URDF` to check that every position is reachable");
    }
    let profile = profile_of(args.profile.as_deref())?;
    let name = args.file.display().to_string();
    match build_movemaster(&args.file, &args.robot.spec(None), &profile)? {
        Built::File(file) => {
            let out = args
                .output
                .clone()
                .unwrap_or_else(|| args.file.with_extension("mvm"));
            write_atomically(&out, &file)?;
            let lines = file.lines().filter(|l| !l.starts_with(';')).count();
            eprintln!("{name}: wrote {} ({lines} commands)", out.display());
            Ok(ExitCode::SUCCESS)
        }
        Built::NotChecked(checked) => Ok(refuse(&checked, "built")),
        Built::NotBuildable {
            checked,
            diagnostics,
        } => {
            let color = std::io::stderr().is_terminal();
            eprint!(
                "{}",
                movemaster::render_all(&diagnostics, &name, &checked.source, color)
            );
            eprintln!(
                "{name}: {} error(s), not built for `{}`",
                diagnostics.len(),
                profile.name
            );
            Ok(ExitCode::from(1))
        }
    }
}
