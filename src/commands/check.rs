//! `phd check`: the robot-free checks (names, units, directions, stiffness
//! ranges, agreement with evidence) and, with `--robot` and `--target`, the
//! checks against a URDF model and a target profile: every check `phd
//! build` runs for that target (phd_targets::check). One report per problem.

use super::output::{display_name, emit, read_source, Format};
use anyhow::Result;
use phd::pipeline::check::{check_source, Checked, LoadedRobot, RobotSpec, Target};
use phd_compiler::diagnostics::Severity;
use std::path::PathBuf;
use std::process::ExitCode;

#[derive(clap::Args)]
pub struct Args {
    /// The scripts to check.
    #[arg(required = true)]
    files: Vec<PathBuf>,
    #[command(flatten)]
    robot: RobotArgs,
    /// The target profile (TOML); default: the one shipped with phd for
    /// `--target` (targets/profiles/rv_m1.toml or lcm.toml).
    #[arg(long, requires = "target")]
    profile: Option<PathBuf>,
    /// How to print diagnostics (`-` reads the script from standard input).
    #[arg(long, value_enum, default_value_t)]
    format: Format,
}

/// The robot model and target a script is checked against.
#[derive(clap::Args, Clone, Default)]
pub struct RobotArgs {
    /// The robot model (URDF) to check reachability and speeds against.
    #[arg(long)]
    pub robot: Option<PathBuf>,
    /// The chain's base link, when the URDF has several chains.
    #[arg(long, requires = "robot")]
    pub base: Option<String>,
    /// The chain's tip link, when the URDF has several chains.
    #[arg(long, requires = "robot")]
    pub tip: Option<String>,
    /// The target whose profile the script must fit.
    #[arg(long, value_enum)]
    pub target: Option<Target>,
}

impl RobotArgs {
    /// The library's description of the robot, for `target` (the
    /// command's own `--target` when None).
    pub fn spec(&self, target: Option<Target>) -> RobotSpec {
        RobotSpec {
            urdf: self.robot.clone(),
            base: self.base.clone(),
            tip: self.tip.clone(),
            target: target.or(self.target),
            profile: None,
        }
    }
}

/// Prints the reports of a script that does not check and "`FILE`: not
/// `verb`"; the exit code to return.
pub fn refuse(checked: &Checked, verb: &str, format: Format) -> Result<ExitCode> {
    emit(format, &checked.diagnostics, &checked.name, &checked.source)?;
    if format.chatty() {
        eprintln!("{}: not {verb}", checked.name);
    }
    Ok(ExitCode::from(1))
}

pub fn run(args: &Args) -> Result<ExitCode> {
    let loaded = LoadedRobot::load(&RobotSpec {
        profile: args.profile.clone(),
        ..args.robot.spec(None)
    })?;
    let mut failed = 0;
    for path in &args.files {
        let c = check_source(&display_name(path), read_source(path)?, &loaded);
        emit(args.format, &c.diagnostics, &c.name, &c.source)?;
        let errors = c
            .diagnostics
            .iter()
            .filter(|d| d.severity == Severity::Error)
            .count();
        if errors > 0 {
            failed += 1;
        }
        if !args.format.chatty() {
        } else if errors > 0 {
            eprintln!("{}: {errors} error(s)", c.name);
        } else {
            eprintln!("{}: ok", c.name);
        }
    }
    Ok(if failed > 0 {
        ExitCode::from(1)
    } else {
        ExitCode::SUCCESS
    })
}
