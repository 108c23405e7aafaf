//! Shared by the target tests: example scripts, the RV-M1 model, building.
#![allow(dead_code)]

pub mod sim_cell;

use phd_kinematics::RobotModel;
use phd_targets::movemaster::{command_file, render_all, Arm, MDiagnostic};
use phd_targets::Profile;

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

/// Builds a script text with a profile; the tool length comes from the plan.
pub fn build_text(name: &str, text: &str, profile: &Profile) -> Result<String, Vec<MDiagnostic>> {
    let parsed = phd_compiler::parse(text);
    assert!(
        parsed.diagnostics.is_empty(),
        "{name}: {:?}",
        parsed.diagnostics
    );
    let plan =
        phd_compiler::plan::lower(&parsed.file, text).unwrap_or_else(|e| panic!("{name}: {e}"));
    let arm = arm(plan.tool_offset_mm.z.round());
    command_file(&plan, name, text, profile, Some(&arm))
}

pub fn build_example(name: &str) -> Result<String, Vec<MDiagnostic>> {
    let text = read(&format!("examples/tasks/{name}.phd"));
    build_text(&format!("{name}.phd"), &text, &profile())
}

pub fn rendered(name: &str, text: &str, ds: &[MDiagnostic]) -> String {
    render_all(ds, name, text, false)
}
