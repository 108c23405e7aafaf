//! Checking a script against a robot model and a target, lowering it to a
//! plan, and building it for the Movemaster: the steps `phd check`, `phd
//! build`, `phd run`, `phd sim` and `phd demo` share.

use anyhow::{anyhow, Context, Result};
use phd_compiler::check::robot::{load_chain, Capabilities};
use phd_compiler::check::{check_all, Against};
use phd_compiler::diagnostics::{has_errors, Diagnostic};
use phd_compiler::plan::Plan;
use phd_targets::movemaster::{self, Arm, MDiagnostic};
use phd_targets::Profile;
use std::path::{Path, PathBuf};

/// A target a script can be checked for.
#[derive(clap::ValueEnum, Debug, Clone, Copy, PartialEq, Eq)]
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

/// The robot model and target a script is checked against, as named.
#[derive(Debug, Clone, Default)]
pub struct RobotSpec {
    pub urdf: Option<PathBuf>,
    /// The chain's base and tip links, when the URDF has several chains.
    pub base: Option<String>,
    pub tip: Option<String>,
    pub target: Option<Target>,
}

/// The robot model and target capabilities, read once.
#[derive(Debug)]
pub struct LoadedRobot {
    /// URDF text and its name for messages.
    urdf: Option<(String, String)>,
    base: Option<String>,
    tip: Option<String>,
    target: Option<Capabilities>,
}

impl LoadedRobot {
    pub fn load(robot: &RobotSpec) -> Result<LoadedRobot> {
        let urdf = match &robot.urdf {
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

/// A script read and checked.
#[derive(Debug, Clone)]
pub struct Checked {
    /// The file as named, for messages.
    pub name: String,
    pub source: String,
    pub diagnostics: Vec<Diagnostic>,
}

impl Checked {
    pub fn passes(&self) -> bool {
        !has_errors(&self.diagnostics)
    }

    /// The lowered plan of a script that passes (None if it does not).
    pub fn plan(&self) -> Result<Option<Plan>> {
        if !self.passes() {
            return Ok(None);
        }
        let parsed = phd_compiler::parse(&self.source);
        phd_compiler::plan::lower(&parsed.file, &self.source)
            .map(Some)
            .map_err(|e| anyhow!("{}: {e}", self.name))
    }
}

/// Reads and checks one script.
pub fn check_file(path: &Path, robot: &RobotSpec) -> Result<Checked> {
    let source =
        std::fs::read_to_string(path).with_context(|| format!("reading {}", path.display()))?;
    let loaded = LoadedRobot::load(robot)?;
    let diagnostics = check_all(&source, &loaded.against());
    Ok(Checked {
        name: path.display().to_string(),
        source,
        diagnostics,
    })
}

/// The target profile of `--profile FILE`, or the built-in RV-M1 one.
pub fn profile_of(path: Option<&Path>) -> Result<Profile> {
    Ok(match path {
        Some(p) => {
            let text =
                std::fs::read_to_string(p).with_context(|| format!("reading {}", p.display()))?;
            Profile::from_toml_str(&text, &p.display().to_string())?
        }
        None => Profile::rv_m1(),
    })
}

/// What building for the Movemaster gave.
#[derive(Debug, Clone)]
pub enum Built {
    /// The command file's text.
    File(String),
    /// The script does not check against the model.
    NotChecked(Checked),
    /// The backend cannot lower it for the profile's robot.
    NotBuildable {
        checked: Checked,
        diagnostics: Vec<MDiagnostic>,
    },
}

/// Builds the Movemaster command file of `script` for `profile`'s robot.
pub fn build_movemaster(script: &Path, robot: &RobotSpec, profile: &Profile) -> Result<Built> {
    let Some(urdf_path) = &robot.urdf else {
        return Err(anyhow!(
            "building needs a robot model (URDF) to check that every position is reachable"
        ));
    };
    // The backend checks the target itself, with the profile's knowledge
    // (contact inputs, the wrist): the checker's generic capability check
    // would reject a velocity predicate that lowers as a lost contact.
    let model_only = RobotSpec {
        target: None,
        ..robot.clone()
    };
    let checked = check_file(script, &model_only)?;
    let Some(plan) = checked.plan()? else {
        return Ok(Built::NotChecked(checked));
    };
    let parsed = phd_compiler::parse(&checked.source);
    let urdf = std::fs::read_to_string(urdf_path)
        .with_context(|| format!("reading {}", urdf_path.display()))?;
    let (chain, _) = load_chain(
        &urdf,
        &urdf_path.display().to_string(),
        robot.base.as_deref(),
        robot.tip.as_deref(),
        &parsed.file,
    )
    .map_err(|d| anyhow!("{}: {}", urdf_path.display(), d.message))?;
    let arm = Arm::new(chain, plan.tool_offset_mm.z.round());
    // The header names the script by its file name, so the bytes do not
    // depend on the directory the build ran in.
    let script_name = script
        .file_name()
        .map_or(checked.name.clone(), |n| n.to_string_lossy().into_owned());
    Ok(
        match movemaster::command_file(&plan, &script_name, &checked.source, profile, Some(&arm)) {
            Ok(file) => Built::File(file),
            Err(diagnostics) => Built::NotBuildable {
                checked,
                diagnostics,
            },
        },
    )
}
