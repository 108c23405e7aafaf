//! `phd check`: the robot-free checks (names, units, directions, stiffness
//! ranges, agreement with evidence) and, with `--robot` and `--target`, the
//! checks against a URDF model and a target profile: every check `phd
//! build` runs for that target (phd_targets::check). One report per problem.

use anyhow::Result;
use phd::pipeline::check::{check_file_with, Checked, LoadedRobot, RobotSpec, Target};
use phd_compiler::diagnostics::{render_all, Severity};
use std::io::IsTerminal;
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
pub fn refuse(checked: &Checked, verb: &str) -> ExitCode {
    let color = std::io::stderr().is_terminal();
    eprint!(
        "{}",
        render_all(&checked.diagnostics, &checked.name, &checked.source, color)
    );
    eprintln!("{}: not {verb}", checked.name);
    ExitCode::from(1)
}

pub fn run(args: &Args) -> Result<ExitCode> {
    let color = std::io::stderr().is_terminal();
    let loaded = LoadedRobot::load(&RobotSpec {
        profile: args.profile.clone(),
        ..args.robot.spec(None)
    })?;
    let mut failed = 0;
    for path in &args.files {
        let c = check_file_with(path, &loaded)?;
        eprint!("{}", render_all(&c.diagnostics, &c.name, &c.source, color));
        let errors = c
            .diagnostics
            .iter()
            .filter(|d| d.severity == Severity::Error)
            .count();
        if errors > 0 {
            failed += 1;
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
