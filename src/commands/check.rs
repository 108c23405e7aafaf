//! `phd check`: the robot-free checks (names, units, directions, stiffness
//! ranges, agreement with evidence) and, with `--robot`, the checks against
//! a URDF model and a target profile. One report per problem.

use anyhow::{Context, Result};
use phd_compiler::check::robot::Capabilities;
use phd_compiler::check::{check_all, Against};
use phd_compiler::diagnostics::{render_all, Diagnostic};
use std::io::IsTerminal;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

#[derive(clap::Args)]
pub struct Args {
    /// The scripts to check.
    #[arg(required = true)]
    files: Vec<PathBuf>,
    #[command(flatten)]
    robot: RobotArgs,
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
    /// The target whose capabilities the script must fit.
    #[arg(long, value_enum)]
    pub target: Option<Target>,
}

#[derive(clap::ValueEnum, Clone, Copy, PartialEq, Eq)]
pub enum Target {
    Movemaster,
    Lcm,
}

impl Target {
    fn capabilities(self) -> Capabilities {
        match self {
            Target::Lcm => Capabilities::lcm(),
            // The RV-M1 has no force sensor; its profile maps contact to input bits.
            Target::Movemaster => Capabilities::contact_inputs_only("movemaster"),
        }
    }
}

/// The robot model and target capabilities a script is checked against,
/// read once from the command line's files.
pub struct LoadedRobot {
    /// URDF text and its name for messages.
    urdf: Option<(String, String)>,
    base: Option<String>,
    tip: Option<String>,
    target: Option<Capabilities>,
}

impl LoadedRobot {
    pub fn load(robot: &RobotArgs) -> Result<LoadedRobot> {
        let urdf = match &robot.robot {
            Some(p) => Some((
                std::fs::read_to_string(p).with_context(|| format!("reading {}", p.display()))?,
                p.display().to_string(),
            )),
            None => None,
        };
        Ok(LoadedRobot {
            urdf,
            base: robot.base.clone(),
            tip: robot.tip.clone(),
            target: robot.target.map(Target::capabilities),
        })
    }

    pub fn against(&self) -> Against<'_> {
        Against {
            urdf: self.urdf.as_ref().map(|(text, origin)| {
                (
                    text.as_str(),
                    origin.as_str(),
                    self.base.as_deref(),
                    self.tip.as_deref(),
                )
            }),
            target: self.target.as_ref(),
        }
    }
}

/// Parses and checks one script; returns its source and all diagnostics.
pub fn check_file(path: &Path, robot: &RobotArgs) -> Result<(String, Vec<Diagnostic>)> {
    let source =
        std::fs::read_to_string(path).with_context(|| format!("reading {}", path.display()))?;
    let loaded = LoadedRobot::load(robot)?;
    let against = loaded.against();
    let diagnostics = check_all(&source, &against);
    Ok((source, diagnostics))
}

pub fn run(args: &Args) -> Result<ExitCode> {
    let color = std::io::stderr().is_terminal();
    let mut failed = 0;
    for path in &args.files {
        let (source, diagnostics) = check_file(path, &args.robot)?;
        let name = path.display().to_string();
        eprint!("{}", render_all(&diagnostics, &name, &source, color));
        let errors = diagnostics
            .iter()
            .filter(|d| d.severity == phd_compiler::diagnostics::Severity::Error)
            .count();
        if errors > 0 {
            failed += 1;
            eprintln!("{name}: {errors} error(s)");
        } else {
            eprintln!("{name}: ok");
        }
    }
    Ok(if failed > 0 {
        ExitCode::from(1)
    } else {
        ExitCode::SUCCESS
    })
}

/// Checks a script against `robot` and lowers it: the plan and its source,
/// or, when the check finds errors, `Err` with the exit code after printing
/// the reports and "`FILE`: not `verb`".
pub fn checked_plan(
    path: &Path,
    robot: &RobotArgs,
    verb: &str,
) -> Result<std::result::Result<(String, phd_compiler::plan::Plan), ExitCode>> {
    let (source, diagnostics) = check_file(path, robot)?;
    let name = path.display().to_string();
    if phd_compiler::diagnostics::has_errors(&diagnostics) {
        let color = std::io::stderr().is_terminal();
        eprint!("{}", render_all(&diagnostics, &name, &source, color));
        eprintln!("{name}: not {verb}");
        return Ok(Err(ExitCode::from(1)));
    }
    let parsed = phd_compiler::parse(&source);
    let plan = phd_compiler::plan::lower(&parsed.file, &source)
        .map_err(|e| anyhow::anyhow!("{name}: {e}"))?;
    Ok(Ok((source, plan)))
}
