//! Lowering to the plan: units to base units, frames resolved.

use nalgebra::Vector3;
use phd_compiler::plan::{lower, Comparison, FrameKind, Motion, PointFrame, Step, Termination};

const SCRIPT: &str = "task t {
  robot rv_m1
  tool gripper at [0, 0, 0.105] m

  supervise {
    force < 16 N
    speed < 0.15 m/s
  }

  guarded slide {
    comply in surface(normal [0, 0, -1]) {
      stiffness x >= 800 N/m, y <= 1.2 N/mm, x <= 2 N/mm
      force 6 N along normal
    }
    path [[0, 0], [35, 80]] mm in surface buffer 1 cm
    speed 20 mm/s
    until force along x > 3.1 N or distance >= 0.041 m
    evidence { misalignment 1.5 deg, f_max 12 N, demos 10 }
  }

  grip open
}
";

#[test]
fn lowers_units_frames_and_directions() {
    // `cm` is not a unit: the check must refuse it before lowering.
    let parsed = phd_compiler::parse(SCRIPT);
    assert!(lower(&parsed.file, SCRIPT).is_err());

    let script = SCRIPT.replace("1 cm", "10 mm");
    let parsed = phd_compiler::parse(&script);
    let plan = lower(&parsed.file, &script).expect("lowers");
    assert_eq!(plan.tool_offset_mm, Vector3::new(0.0, 0.0, 105.0));
    assert_eq!(plan.supervision.max_speed_mm_s, Some(150.0));
    let Step::Subtask(s) = &plan.steps[0] else {
        panic!("first step is the subtask")
    };
    assert_eq!(s.source.line, 10);
    let c = s.compliance.as_ref().expect("compliance");
    assert_eq!(c.frame, FrameKind::Surface);
    assert!((c.stiffness[0].min_n_per_mm.expect("min") - 0.8).abs() < 1e-12);
    assert_eq!(c.stiffness[0].max_n_per_mm, Some(2.0));
    assert_eq!(c.stiffness[1].max_n_per_mm, Some(1.2));
    // Pressing along the normal, straight down.
    assert!((c.nominal_force_n.expect("force") - Vector3::new(0.0, 0.0, -6.0)).norm() < 1e-12);
    // The surface frame's y is the normal; x is world x projected onto it.
    assert!((c.rotation * Vector3::y() - Vector3::new(0.0, 0.0, -1.0)).norm() < 1e-12);
    match &s.motion {
        Motion::Path {
            frame,
            points_mm,
            buffer_mm,
        } => {
            assert_eq!(*frame, PointFrame::Constraint);
            assert_eq!(points_mm[1], Vector3::new(35.0, 0.0, 80.0));
            assert_eq!(*buffer_mm, 10.0);
        }
        other => panic!("not a path: {other:?}"),
    }
    match &s.until[0] {
        Termination::Force {
            direction: Some(d),
            comparison: Comparison::Above,
            threshold_n,
            after_mm: None,
        } => {
            assert!((d - Vector3::x()).norm() < 1e-12);
            assert_eq!(*threshold_n, 3.1);
        }
        other => panic!("{other:?}"),
    }
    assert!(
        matches!(s.until[1], Termination::Distance { threshold_mm, .. } if (threshold_mm - 41.0).abs() < 1e-9)
    );
    assert!((s.evidence["misalignment"] - 1.5f64.to_radians()).abs() < 1e-15);
    assert!(matches!(plan.steps[1], Step::Grip { close: false, source } if source.line == 21));
}

#[test]
fn every_example_lowers() {
    for name in ["corner", "lid_on_box", "obstacles2d", "obstacles3d"] {
        let path = format!(
            "{}/../examples/tasks/{name}.phd",
            env!("CARGO_MANIFEST_DIR")
        );
        let text = std::fs::read_to_string(&path).expect("example");
        let plan = lower(&phd_compiler::parse(&text).file, &text).expect("lowers");
        assert!(!plan.steps.is_empty(), "{name}");
    }
}

/// `in start`: free motion relative to where the subtask starts, world
/// axes, 3D; not where a `comply` frame gives the points their axes.
#[test]
fn in_start_is_relative_free_motion() {
    let free = "task t {
  robot rv_m1
  tool gripper at [0, 0, 105] mm

  supervise {
    force < 16 N
  }

  guarded over {
    path [[0, 0, 0], [-20, 0, 12]] mm in start buffer 1 mm
    speed 20 mm/s
    until distance >= 30 mm
  }
}
";
    let parsed = phd_compiler::parse(free);
    let plan = lower(&parsed.file, free).expect("lowers");
    let Step::Subtask(s) = &plan.steps[0] else {
        panic!("a subtask")
    };
    match &s.motion {
        Motion::Path { frame, .. } => assert_eq!(*frame, PointFrame::Constraint),
        other => panic!("not a path: {other:?}"),
    }
    // 2D points need a surface's axes.
    let flat = free.replace("[[0, 0, 0], [-20, 0, 12]]", "[[0, 0], [-20, 12]]");
    assert!(lower(&phd_compiler::parse(&flat).file, &flat).is_err());
    // Under `comply` the points are in its frame, named by its kind.
    let pressed = SCRIPT.replace("1 cm", "10 mm").replace(
        "[[0, 0], [35, 80]] mm in surface",
        "[[0, 0, 0], [35, 0, 80]] mm in start",
    );
    assert!(lower(&phd_compiler::parse(&pressed).file, &pressed).is_err());
}
