//! One path from a script to a target, for `phd check --target` and `phd
//! build`: the compiler's checks (with the robot model and the
//! capabilities of the target's profile), then, for a target with a
//! backend, the backend's lowering of the plan. [`check`] stops there;
//! [`build`] also writes the file. So a script passes `check` exactly when
//! `build` can build it, and both report the same diagnostics.

use crate::movemaster::{self, Arm, Program};
use crate::target::Target;
use crate::Profile;
use phd_compiler::check::{check_program, Against};
use phd_compiler::diagnostics::has_errors;
use phd_compiler::plan::Plan;
use phd_compiler::Diagnostic;

/// A script and how the generated file names it (a file name, not a path,
/// so the bytes do not depend on where it was built).
#[derive(Debug, Clone, Copy)]
pub struct Script<'a> {
    pub name: &'a str,
    pub source: &'a str,
}

/// A robot model: URDF text, its name for messages, and the chain's base
/// and tip links when the URDF has several chains.
#[derive(Debug, Clone, Copy)]
pub struct Robot<'a> {
    pub urdf: &'a str,
    pub origin: &'a str,
    pub base: Option<&'a str>,
    pub tip: Option<&'a str>,
}

/// A built command file and the warnings of its checks.
#[derive(Debug, Clone, PartialEq)]
pub struct Built {
    pub file: String,
    /// The sidecar source map: each `PD` and each test line, linked to
    /// its script line (the command set has no comment to carry it).
    pub map: String,
    /// The commands sent: every line but the comments.
    pub commands: usize,
    pub warnings: Vec<Diagnostic>,
}

/// Every check `build` runs for `target` (the compiler's alone without
/// one), with `robot` when given, without writing a file.
pub fn check(
    script: Script<'_>,
    robot: Option<Robot<'_>>,
    target: Option<&Target>,
) -> Vec<Diagnostic> {
    run(script, robot, target).0
}

/// The Movemaster command file for `script`, or every diagnostic that
/// stops it (the same as [`check`] reports for the same arguments).
pub fn build(
    script: Script<'_>,
    robot: Robot<'_>,
    profile: &Profile,
) -> Result<Built, Vec<Diagnostic>> {
    let target = Target::Movemaster(profile.clone());
    match run(script, Some(robot), Some(&target)) {
        (warnings, Some((plan, program))) => {
            let file =
                movemaster::file::write(&program, &plan, script.name, script.source, profile);
            let map = movemaster::file::source_map(&program, script.name, script.source);
            let commands = file
                .lines()
                .filter(|l| !l.starts_with(movemaster::file::COMMENT))
                .count();
            Ok(Built {
                file,
                map,
                commands,
                warnings,
            })
        }
        (diagnostics, None) => Err(diagnostics),
    }
}

/// The diagnostics, and the plan with its program when a Movemaster
/// target could take it.
fn run(
    script: Script<'_>,
    robot: Option<Robot<'_>>,
    target: Option<&Target>,
) -> (Vec<Diagnostic>, Option<(Plan, Program)>) {
    let capabilities = target.map(Target::capabilities);
    let against = Against {
        urdf: robot.map(|r| (r.urdf, r.origin, r.base, r.tip)),
        target: capabilities.as_ref(),
    };
    let checked = check_program(script.source, &against);
    let mut diagnostics = checked.diagnostics;
    let (Some(plan), Some(Target::Movemaster(profile))) = (checked.plan, target) else {
        return (diagnostics, None);
    };
    if has_errors(&diagnostics) {
        return (diagnostics, None);
    }
    // The controller's `TL` is a length along the flange z axis (a tool
    // offset across it is the backend's M0002).
    let arm = checked
        .chain
        .map(|chain| Arm::new(chain, plan.tool_offset_mm.z.round()));
    match movemaster::program(&plan, profile, arm.as_ref(), script.name) {
        Ok(program) => {
            diagnostics.extend_from_slice(program.warnings());
            (diagnostics, Some((plan, program)))
        }
        Err(backend) => {
            diagnostics.extend(backend);
            (diagnostics, None)
        }
    }
}
