//! Shared by the target tests: example scripts, the RV-M1 model, building.
#![allow(dead_code)]

pub mod sim_cell;
pub mod tweaks;

use phd_compiler::diagnostics::render_all;
use phd_compiler::Diagnostic;
use phd_kinematics::RobotModel;
use phd_targets::movemaster::Arm;
use phd_targets::{Profile, Robot, Script};

pub fn root() -> std::path::PathBuf {
    std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("..")
}

pub fn read(rel: &str) -> String {
    std::fs::read_to_string(root().join(rel)).unwrap_or_else(|e| panic!("{rel}: {e}"))
}

pub fn profile() -> Profile {
    Profile::from_toml_str(&read("targets/profiles/rv_m1.toml"), "rv_m1.toml").expect("profile")
}

pub fn arm(tool_length_mm: f64) -> Arm {
    let urdf = read("targets/robots/rv_m1.urdf");
    let chain = RobotModel::from_urdf_str(&urdf, None, None).expect("rv_m1 urdf");
    Arm::new(chain, tool_length_mm)
}

/// Builds a script text with a profile as `phd build` does: the compiler's
/// checks against the RV-M1 URDF and the profile, then the backend.
pub fn build_text(name: &str, text: &str, profile: &Profile) -> Result<String, Vec<Diagnostic>> {
    built_text(name, text, profile).map(|built| built.file)
}

/// [`build_text`] with the source map and warnings.
pub fn built_text(
    name: &str,
    text: &str,
    profile: &Profile,
) -> Result<phd_targets::Built, Vec<Diagnostic>> {
    let urdf = read("targets/robots/rv_m1.urdf");
    let robot = Robot {
        urdf: &urdf,
        origin: "rv_m1.urdf",
        base: None,
        tip: None,
    };
    let script = Script { name, source: text };
    phd_targets::build(script, robot, profile)
}

pub fn build_example(name: &str) -> Result<String, Vec<Diagnostic>> {
    let text = read(&format!("examples/tasks/{name}.phd"));
    build_text(&format!("{name}.phd"), &text, &profile())
}

pub fn rendered(name: &str, text: &str, ds: &[Diagnostic]) -> String {
    render_all(ds, name, text, false)
}
