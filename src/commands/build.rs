//! `phd build`: a checked script to a target's program. With `--target
//! movemaster`, a line-numbered Movemaster command file for the profile's
//! robot (RV-M1 by default), or the diagnostics of what it cannot do: the
//! same checks as `phd check` with the same options (phd_targets::build).

use super::check::{script_name, LoadedRobot, RobotArgs, Target};
use anyhow::{bail, Context, Result};
use phd_compiler::diagnostics::{render_all, Diagnostic, Severity};
use phd_targets::{Profile, Script};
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
    if args.robot.robot.is_none() {
        bail!("`phd build` needs `--robot URDF` to check that every position is reachable");
    }
    let loaded = LoadedRobot::load_with(&args.robot, args.profile.as_deref())?;
    let (Some(robot), Some(phd_targets::Target::Movemaster(profile))) =
        (loaded.robot(), loaded.target())
    else {
        bail!("`phd build` needs a URDF and a Movemaster profile");
    };
    let name = args.file.display().to_string();
    let source = std::fs::read_to_string(&args.file)
        .with_context(|| format!("reading {}", args.file.display()))?;
    let script_name = script_name(&args.file);
    let script = Script {
        name: &script_name,
        source: &source,
    };
    match phd_targets::build(script, robot, profile) {
        Ok(built) => {
            // `phd demo` (brief) has shown the check's warnings already.
            if !args.brief {
                print_all(&built.warnings, &name, &source, false);
            }
            let out = args
                .output
                .clone()
                .unwrap_or_else(|| args.file.with_extension("mvm"));
            std::fs::write(&out, built.file.as_bytes())
                .with_context(|| format!("writing {}", out.display()))?;
            eprintln!(
                "{name}: wrote {} ({} commands)",
                out.display(),
                built.commands
            );
            Ok(ExitCode::SUCCESS)
        }
        Err(diagnostics) => {
            print_all(&diagnostics, &name, &source, args.brief);
            let errors = diagnostics
                .iter()
                .filter(|d| d.severity == Severity::Error)
                .count();
            eprintln!(
                "{name}: {errors} error(s), not built for `{}`",
                profile.name
            );
            Ok(ExitCode::from(1))
        }
    }
}

/// The reports on standard error, in full or one line each.
fn print_all(diagnostics: &[Diagnostic], name: &str, source: &str, brief: bool) {
    if brief {
        for d in diagnostics {
            eprintln!("  [{}] {}", d.code.id(), d.message);
        }
    } else {
        let color = std::io::stderr().is_terminal();
        eprint!("{}", render_all(diagnostics, name, source, color));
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
