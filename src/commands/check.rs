//! `phd check`: the robot-free checks (names, units, directions, stiffness
//! ranges, agreement with evidence) and, with `--robot` and `--target`, the
//! checks against a URDF model and a target profile: every check `phd
//! build` runs for that target (phd_targets::check). One report per problem.

use anyhow::{Context, Result};
use phd_compiler::check::robot::Capabilities;
use phd_compiler::check::Against;
use phd_compiler::diagnostics::{has_errors, render_all, Diagnostic, Severity};
use phd_targets::{LcmProfile, Robot, Script};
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

#[derive(clap::ValueEnum, Clone, Copy, PartialEq, Eq)]
pub enum Target {
    Movemaster,
    Lcm,
}

/// The profile of `target`: from `path`, or the one shipped with phd.
pub fn target_of(target: Target, path: Option<&Path>) -> Result<phd_targets::Target> {
    Ok(match (target, path) {
        (Target::Movemaster, _) => phd_targets::Target::Movemaster(super::build::profile_of(path)?),
        (Target::Lcm, None) => phd_targets::Target::lcm(),
        (Target::Lcm, Some(p)) => {
            let text =
                std::fs::read_to_string(p).with_context(|| format!("reading {}", p.display()))?;
            phd_targets::Target::Lcm(LcmProfile::from_toml_str(&text, &p.display().to_string())?)
        }
    })
}

/// The robot model and target profile a script is checked against, read
/// once from the command line's files.
pub struct LoadedRobot {
    /// URDF text and its name for messages.
    urdf: Option<(String, String)>,
    base: Option<String>,
    tip: Option<String>,
    target: Option<phd_targets::Target>,
    capabilities: Option<Capabilities>,
}

impl LoadedRobot {
    /// With the shipped profile of `--target`.
    pub fn load(robot: &RobotArgs) -> Result<LoadedRobot> {
        LoadedRobot::load_with(robot, None)
    }

    /// With the profile at `profile`, when given.
    pub fn load_with(robot: &RobotArgs, profile: Option<&Path>) -> Result<LoadedRobot> {
        let urdf = match &robot.robot {
            Some(p) => Some((
                std::fs::read_to_string(p).with_context(|| format!("reading {}", p.display()))?,
                p.display().to_string(),
            )),
            None => None,
        };
        let target = robot.target.map(|t| target_of(t, profile)).transpose()?;
        Ok(LoadedRobot {
            urdf,
            base: robot.base.clone(),
            tip: robot.tip.clone(),
            capabilities: target.as_ref().map(phd_targets::Target::capabilities),
            target,
        })
    }

    /// The robot model, for phd_targets.
    pub fn robot(&self) -> Option<Robot<'_>> {
        self.urdf.as_ref().map(|(urdf, origin)| Robot {
            urdf,
            origin,
            base: self.base.as_deref(),
            tip: self.tip.as_deref(),
        })
    }

    pub fn target(&self) -> Option<&phd_targets::Target> {
        self.target.as_ref()
    }

    /// The compiler's view: the model and the target's capabilities.
    pub fn against(&self) -> Against<'_> {
        Against {
            urdf: self.robot().map(|r| (r.urdf, r.origin, r.base, r.tip)),
            target: self.capabilities.as_ref(),
        }
    }
}

/// How a generated file names the script: its file name, so the bytes do
/// not depend on the directory the command ran in.
pub fn script_name(path: &Path) -> String {
    path.file_name().map_or_else(
        || path.display().to_string(),
        |n| n.to_string_lossy().into_owned(),
    )
}

/// Reads and checks one script; returns its source and all diagnostics.
pub fn check_file(path: &Path, robot: &RobotArgs) -> Result<(String, Vec<Diagnostic>)> {
    check_file_with(path, &LoadedRobot::load(robot)?)
}

fn check_file_with(path: &Path, loaded: &LoadedRobot) -> Result<(String, Vec<Diagnostic>)> {
    let source =
        std::fs::read_to_string(path).with_context(|| format!("reading {}", path.display()))?;
    let name = script_name(path);
    let script = Script {
        name: &name,
        source: &source,
    };
    let diagnostics = phd_targets::check(script, loaded.robot(), loaded.target());
    Ok((source, diagnostics))
}

pub fn run(args: &Args) -> Result<ExitCode> {
    let color = std::io::stderr().is_terminal();
    let loaded = LoadedRobot::load_with(&args.robot, args.profile.as_deref())?;
    let mut failed = 0;
    for path in &args.files {
        let (source, diagnostics) = check_file_with(path, &loaded)?;
        let name = path.display().to_string();
        eprint!("{}", render_all(&diagnostics, &name, &source, color));
        let errors = diagnostics
            .iter()
            .filter(|d| d.severity == Severity::Error)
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
    if has_errors(&diagnostics) {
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
