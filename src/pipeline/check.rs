//! Checking a script against a robot model and a target profile, lowering
//! it to a plan, and building it for the Movemaster: the steps `phd check`,
//! `phd build`, `phd run`, `phd sim`, `phd eval` and `phd demo` share.
//! Check and build are one path (phd_targets::check / build), so a script
//! checks for a target exactly when it builds for it.

use anyhow::{anyhow, Result};
use phd_compiler::check::robot::Capabilities;
use phd_compiler::check::Against;
use phd_compiler::diagnostics::{has_errors, Diagnostic};
use phd_compiler::plan::Plan;
use phd_targets::{LcmProfile, Profile, Robot, Script};
use std::path::{Path, PathBuf};

/// A target a script can be checked for.
#[derive(clap::ValueEnum, Debug, Clone, Copy, PartialEq, Eq)]
pub enum Target {
    Movemaster,
    Lcm,
}

/// The robot model and target a script is checked against, as named.
#[derive(Debug, Clone, Default)]
pub struct RobotSpec {
    pub urdf: Option<PathBuf>,
    /// The chain's base and tip links, when the URDF has several chains.
    pub base: Option<String>,
    pub tip: Option<String>,
    pub target: Option<Target>,
    /// The target's profile (TOML); default: the one shipped for `target`.
    pub profile: Option<PathBuf>,
}

/// The target profile of `--profile FILE`, or the built-in RV-M1 one.
pub fn profile_of(path: Option<&Path>) -> Result<Profile> {
    Ok(match path {
        Some(p) => {
            let text = std::fs::read_to_string(p)
                .map_err(|e| crate::pipeline::coded::unreadable(p.as_ref(), &e))?;
            Profile::from_toml_str(&text, &p.display().to_string())?
        }
        None => Profile::rv_m1(),
    })
}

/// The profile of `target`: from `path`, or the one shipped with phd.
pub fn target_of(target: Target, path: Option<&Path>) -> Result<phd_targets::Target> {
    Ok(match (target, path) {
        (Target::Movemaster, _) => phd_targets::Target::Movemaster(profile_of(path)?),
        (Target::Lcm, None) => phd_targets::Target::lcm(),
        (Target::Lcm, Some(p)) => {
            let text = std::fs::read_to_string(p)
                .map_err(|e| crate::pipeline::coded::unreadable(p.as_ref(), &e))?;
            phd_targets::Target::Lcm(LcmProfile::from_toml_str(&text, &p.display().to_string())?)
        }
    })
}

/// The robot model and target profile, read once from their files.
#[derive(Debug)]
pub struct LoadedRobot {
    /// URDF text and its name for messages.
    urdf: Option<(String, String)>,
    base: Option<String>,
    tip: Option<String>,
    target: Option<phd_targets::Target>,
    capabilities: Option<Capabilities>,
}

impl LoadedRobot {
    pub fn load(spec: &RobotSpec) -> Result<LoadedRobot> {
        let urdf = match &spec.urdf {
            Some(p) => Some((
                std::fs::read_to_string(p)
                    .map_err(|e| crate::pipeline::coded::unreadable(p.as_ref(), &e))?,
                p.display().to_string(),
            )),
            None => None,
        };
        let target = spec
            .target
            .map(|t| target_of(t, spec.profile.as_deref()))
            .transpose()?;
        Ok(LoadedRobot {
            urdf,
            base: spec.base.clone(),
            tip: spec.tip.clone(),
            capabilities: target.as_ref().map(phd_targets::Target::capabilities),
            target,
        })
    }

    /// The RV-M1 model shipped with phd and the LCM target's profile:
    /// what `phd eval` checks every analysed script against.
    pub fn shipped_rv_m1() -> LoadedRobot {
        let target = phd_targets::Target::lcm();
        LoadedRobot {
            urdf: Some((super::demo::RV_M1_URDF.into(), "rv_m1.urdf".into())),
            base: None,
            tip: None,
            capabilities: Some(target.capabilities()),
            target: Some(target),
        }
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

fn read(path: &Path) -> Result<String> {
    std::fs::read_to_string(path).map_err(|e| crate::pipeline::coded::unreadable(path.as_ref(), &e))
}

/// Reads and checks one script: every check `build` runs for the target.
pub fn check_file(path: &Path, spec: &RobotSpec) -> Result<Checked> {
    check_file_with(path, &LoadedRobot::load(spec)?)
}

/// [`check_file`] with the model and profile already read.
pub fn check_file_with(path: &Path, loaded: &LoadedRobot) -> Result<Checked> {
    let source = read(path)?;
    Ok(check_source(&path.display().to_string(), source, loaded))
}

/// Checks a script's text (read from standard input, or an editor's
/// buffer); `name` is how reports and generated files name it.
pub fn check_source(name: &str, source: String, loaded: &LoadedRobot) -> Checked {
    let file_name = script_name(Path::new(name));
    let script = Script {
        name: &file_name,
        source: &source,
    };
    let diagnostics = phd_targets::check(script, loaded.robot(), loaded.target());
    Checked {
        name: name.to_string(),
        source,
        diagnostics,
    }
}

/// What keeps a script's text from being used as written: not canonical
/// (`phd fmt --check`), or an error of the checks against `loaded`
/// (`name:line: [CODE] message`); empty if it is fine.
pub fn text_problems(name: &str, source: &str, loaded: &LoadedRobot) -> Vec<String> {
    let reparsed = phd_compiler::parse(source);
    let canonical =
        reparsed.diagnostics.is_empty() && phd_compiler::printer::print(&reparsed.file) == source;
    let mut out = Vec::new();
    if !canonical {
        out.push(format!("{name}: not in the canonical layout"));
    }
    let script = Script { name, source };
    for d in phd_targets::check(script, loaded.robot(), loaded.target())
        .iter()
        .filter(|d| d.severity == phd_compiler::diagnostics::Severity::Error)
    {
        let at = (d.primary_span().start as usize).min(source.len());
        let line = source[..at].matches('\n').count() + 1;
        out.push(format!("{name}:{line}: [{}] {}", d.code.id(), d.message));
    }
    out
}

/// What building for the Movemaster gave.
#[derive(Debug, Clone)]
pub enum Built {
    File {
        file: String,
        /// The sidecar source map (`phd_targets::Built::map`).
        map: String,
        /// Commands in it (lines but comments).
        commands: usize,
        /// The script, with the warnings of its checks.
        checked: Checked,
    },
    /// Every diagnostic that stops it (what `check_file` reports for the
    /// same model and profile).
    Refused(Checked),
}

/// Builds the Movemaster command file of `script` for the profile of
/// `spec` (the shipped RV-M1 one by default).
pub fn build_movemaster(script: &Path, spec: &RobotSpec) -> Result<Built> {
    let loaded = LoadedRobot::load(&RobotSpec {
        target: Some(Target::Movemaster),
        ..spec.clone()
    })?;
    let (Some(robot), Some(phd_targets::Target::Movemaster(profile))) =
        (loaded.robot(), loaded.target())
    else {
        return Err(super::coded::bad_argument(
            "--robot",
            "building needs a robot model (URDF) to check that every position is reachable",
        ));
    };
    let source = read(script)?;
    let name = script_name(script);
    let s = Script {
        name: &name,
        source: &source,
    };
    Ok(match phd_targets::build(s, robot, profile) {
        Ok(b) => Built::File {
            file: b.file,
            map: b.map,
            commands: b.commands,
            checked: Checked {
                name: script.display().to_string(),
                source,
                diagnostics: b.warnings,
            },
        },
        Err(diagnostics) => Built::Refused(Checked {
            name: script.display().to_string(),
            source,
            diagnostics,
        }),
    })
}
