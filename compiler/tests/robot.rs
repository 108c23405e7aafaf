//! Robot-model checks against closed forms on the RV-M1 model.

use phd_compiler::check::robot::{check_robot, load_chain};
use phd_compiler::diagnostics::{Code, Diagnostic, Severity};

fn run(script: &str) -> Vec<Diagnostic> {
    let parsed = phd_compiler::parse(script);
    assert!(parsed.diagnostics.is_empty(), "{:?}", parsed.diagnostics);
    let plan = phd_compiler::plan::lower(&parsed.file, script).expect("lowers");
    let urdf = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../targets/robots/rv_m1.urdf"
    ))
    .expect("urdf");
    let (chain, name) =
        load_chain(&urdf, "rv_m1.urdf", None, None, &parsed.file).expect("one chain");
    check_robot(&parsed.file, &plan, &chain, &name)
}

fn slope(normal: &str) -> String {
    format!(
        "task t {{\n  robot rv_m1\n  tool g at [0, 0, 50] mm\n\n  guarded a {{\n    path [[300, 0, 250], [300, 0, 200]] mm buffer 2 mm\n    speed 20 mm/s\n  }}\n\n  \
         guarded b {{\n    comply in surface(normal {normal}) {{\n      force 6 N along normal\n    }}\n    move along [1, 0, 0]\n    speed 10 mm/s\n    until distance >= 20 mm\n  }}\n}}\n"
    )
}

/// At a point in the arm's vertical plane (y = 0) a 5-axis arm points its
/// tool only within that plane: a normal tilted out of it by asin(0.6)
/// cannot be followed, one tilted within it can.
#[test]
fn dropped_orientation_is_the_tilt_out_of_the_arm_plane() {
    let out = run(&slope("[0, -0.6, -0.8]"));
    let d = out
        .iter()
        .find(|d| d.code == Code::DroppedOrientation)
        .expect("E0402");
    assert_eq!(d.severity, Severity::Warning);
    let label = &d.labels[0].message;
    let deg: f64 = label
        .split("off by ")
        .nth(1)
        .and_then(|s| s.trim_end_matches('°').parse().ok())
        .expect("angle");
    assert!((deg - 0.6f64.asin().to_degrees()).abs() < 0.5, "{label}");
    let inplane = run(&slope("[0.6, 0, -0.8]"));
    assert!(
        inplane.iter().all(|d| d.code != Code::DroppedOrientation),
        "{inplane:?}"
    );
}

/// The RV-M1 reaches at most shoulder-to-tool = 250 + 160 + 72 + 50 mm from
/// its shoulder (300 mm above the base): beyond that nothing is reachable,
/// well inside it everything on a straight line is.
#[test]
fn reach_matches_the_link_lengths() {
    let far = run("task t {\n  robot rv_m1\n  tool g at [0, 0, 50] mm\n\n  guarded a {\n    path [[300, 0, 300], [560, 0, 300]] mm buffer 2 mm\n    speed 20 mm/s\n  }\n}\n");
    assert!(far.iter().any(|d| d.code == Code::Unreachable), "{far:?}");
    let near = run("task t {\n  robot rv_m1\n  tool g at [0, 0, 50] mm\n\n  guarded a {\n    path [[300, 0, 300], [500, 0, 300]] mm buffer 2 mm\n    speed 20 mm/s\n  }\n}\n");
    assert!(near.iter().all(|d| d.code != Code::Unreachable), "{near:?}");
}

/// No tool speed beyond Σ ω_max,i · r_max is possible, with r_max the reach
/// from the base (under 600 mm) and ω_max the URDF's velocity limits
/// (about 9.8 rad/s together): 20 m/s must be refused, 20 mm/s not.
#[test]
fn joint_speed_bound() {
    let script = |v: u32| {
        format!("task t {{\n  robot rv_m1\n  tool g at [0, 0, 50] mm\n\n  guarded a {{\n    path [[300, -100, 250], [300, 100, 250]] mm buffer 2 mm\n    speed {v} mm/s\n  }}\n}}\n")
    };
    assert!(run(&script(20_000))
        .iter()
        .any(|d| d.code == Code::JointSpeed));
    assert!(run(&script(20)).iter().all(|d| d.code != Code::JointSpeed));
}

/// A contact input stands for a rising velocity along the press (the
/// pressed contact gave way), not for any other velocity predicate.
#[test]
fn movemaster_reads_contact_loss_from_its_inputs() {
    use phd_compiler::check::robot::{check_target, Capabilities};
    let movemaster = Capabilities {
        name: "movemaster".into(),
        senses_force: false,
        contact_input: true,
        senses_velocity: false,
    };
    let script = |comply: &str| {
        format!("task t {{\n  guarded side {{\n{comply}    move along [0, 0, 1]\n    speed 10 mm/s\n    until velocity along [-1, 0, 0] > 6 mm/s\n  }}\n}}\n")
    };
    let run = |src: &str| {
        let parsed = phd_compiler::parse(src);
        let plan = phd_compiler::plan::lower(&parsed.file, src).expect("lowers");
        check_target(&parsed.file, &plan, &movemaster)
    };
    let pressing =
        script("    comply in surface(normal [-1, 0, 0]) {\n      force 4 N along normal\n    }\n");
    assert!(run(&pressing).is_empty());
    let sideways =
        script("    comply in surface(normal [0, -1, 0]) {\n      force 4 N along normal\n    }\n");
    assert!(run(&sideways)
        .iter()
        .any(|d| d.code == Code::TargetCannotSense));
    assert!(run(&script(""))
        .iter()
        .any(|d| d.code == Code::TargetCannotSense));
}
