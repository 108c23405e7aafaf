//! Every diagnostic code has bad scripts in tests/cases/<stage>/<CODE>[-what].phd.
//! Each runs through the checks of its stage: `syntax` and `check` the
//! robot-free ones, `robot` also against targets/robots/rv_m1.urdf (or the
//! `<CODE>.urdf` beside the case), `target` also against the capabilities
//! of the Movemaster's profile (no force or velocity sensing, contact
//! inputs). The report must carry the code its file is named after, and the
//! rendered report is a snapshot beside the source. The backend's own codes
//! (M00xx) have their cases in targets/tests/cases/diagnostics.

use phd_compiler::check::robot::Capabilities;
use phd_compiler::check::{check_all, Against};
use phd_compiler::diagnostics::{render_all, Diagnostic, CODES};
use std::path::{Path, PathBuf};

fn cases() -> Vec<PathBuf> {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/cases");
    let mut files = Vec::new();
    for stage in ["syntax", "check", "robot", "target"] {
        for entry in std::fs::read_dir(root.join(stage)).expect("cases folder") {
            let path = entry.expect("entry").path();
            if path.extension().is_some_and(|e| e == "phd") {
                files.push(path);
            }
        }
    }
    files.sort();
    files
}

fn code_of(path: &Path) -> String {
    let stem = path
        .file_stem()
        .and_then(|s| s.to_str())
        .unwrap_or_default();
    stem.split('-').next().unwrap_or_default().to_string()
}

/// The checks a case's stage folder calls for, in the order `phd check` runs them.
fn run_stage(path: &Path, source: &str) -> Vec<Diagnostic> {
    let stage = path
        .parent()
        .and_then(|p| p.file_name())
        .and_then(|s| s.to_str())
        .unwrap_or_default();
    let own = path.with_extension("urdf");
    let urdf_path = if own.exists() {
        own
    } else {
        Path::new(env!("CARGO_MANIFEST_DIR")).join("../targets/robots/rv_m1.urdf")
    };
    let urdf = std::fs::read_to_string(&urdf_path).expect("urdf");
    let origin = urdf_path
        .file_name()
        .and_then(|s| s.to_str())
        .unwrap_or_default();
    // As targets/profiles/rv_m1.toml says; the compiler does not read profiles.
    let movemaster = Capabilities {
        name: "movemaster".into(),
        senses_force: false,
        contact_input: true,
        senses_velocity: false,
    };
    let against = Against {
        urdf: (stage == "robot").then_some((urdf.as_str(), origin, None, None)),
        target: (stage == "target").then_some(&movemaster),
    };
    check_all(source, &against)
}

#[test]
fn every_code_has_a_bad_script() {
    let covered: Vec<String> = cases().iter().map(|p| code_of(p)).collect();
    for info in CODES
        .iter()
        .filter(|c| !c.code.is_backend() && !c.code.is_demo_file() && !c.code.is_pipeline())
    {
        assert!(
            covered.iter().any(|c| c == info.id),
            "no tests/cases/*/{}.phd for `{}`",
            info.id,
            info.title
        );
    }
}

#[test]
fn bad_scripts_report_their_code() {
    for path in cases() {
        let source = std::fs::read_to_string(&path).expect("readable case");
        let diagnostics = run_stage(&path, &source);
        let code = code_of(&path);
        let name = format!(
            "{}/{}",
            path.parent()
                .and_then(|p| p.file_name())
                .and_then(|s| s.to_str())
                .unwrap_or(""),
            path.file_name().and_then(|s| s.to_str()).unwrap_or("")
        );
        assert!(
            diagnostics.iter().any(|d| d.code.id() == code),
            "{name}: expected {code}, got {:?}",
            diagnostics.iter().map(|d| d.code.id()).collect::<Vec<_>>()
        );
        assert!(
            diagnostics.iter().all(|d| d.help.is_some()),
            "{name}: a report without a help line"
        );
        let rendered = render_all(&diagnostics, &name, &source, false);
        let snapshot = name.trim_end_matches(".phd").replace('/', "__");
        insta::with_settings!({ snapshot_path => "cases/snapshots", prepend_module_to_snapshot => false, description => name.clone() }, {
            insta::assert_snapshot!(snapshot, format!("{source}\n----- report -----\n{rendered}"));
        });
    }
}
