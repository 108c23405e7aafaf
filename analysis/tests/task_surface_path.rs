//! The path a one-surface state gets inside X_A (§3.5.2.1), read back the
//! way the executor reads the script — the printed `surface(normal n)`
//! frame as the compiler lowers it, points relative to where the subtask
//! starts — goes where the demonstrations went. The truth is the simulated
//! demonstrations' own positions: on the corner world the floor state has
//! to swing 70 mm sideways round a triangular hole, so a path turned or
//! mirrored about the normal misses every demonstration by tens of mm.

use nalgebra::Vector3;
use phd_analysis::contact::GravityLoad;
use phd_analysis::task::{analyze_task, TaskOptions};
use phd_compiler::plan::{Motion, PointFrame, Step};

const SEEDS: [u64; 2] = [41, 7310];

fn options(world: &phd_sim::World) -> TaskOptions {
    TaskOptions {
        name: "surface_path".into(),
        robot: None,
        tool: None,
        gravity: GravityLoad {
            tool_mass_kg: world.spec.tool_mass_kg,
            gravity_m_per_s2: world.spec.gravity_m_per_s2,
        },
        free_motion: Default::default(),
        contact: Default::default(),
        segmentation: Default::default(),
        termination: Default::default(),
        provenance: String::new(),
        min_demos: 3,
    }
}

#[test]
fn the_floor_path_follows_the_demonstrations_round_the_hole() {
    let world = phd_sim::worlds::builtin("corner").expect("corner world");
    for seed in SEEDS {
        let demos: Vec<_> = phd_sim::demonstrator::demonstrate(&world, 10, seed)
            .into_iter()
            .map(|(d, _)| d)
            .collect();
        let analysis = analyze_task(&demos, &options(&world), &mut |_| {}).expect("analysis");
        let source = phd_compiler::printer::print(&analysis.file);
        let parsed = phd_compiler::parse(&source);
        let plan = phd_compiler::plan::lower(&parsed.file, &source).expect("lowers");
        let subtasks: Vec<_> = plan
            .steps
            .iter()
            .filter_map(|s| match s {
                Step::Subtask(s) => Some(s),
                Step::Grip { .. } => None,
            })
            .collect();
        let mut checked = 0;
        for (subtask, summary) in subtasks.iter().zip(&analysis.subtasks) {
            let Motion::Path {
                frame: PointFrame::Constraint,
                points_mm,
                ..
            } = &subtask.motion
            else {
                continue;
            };
            let rotation = subtask.compliance.as_ref().expect("comply").rotation;
            let mut worst_mm = 0.0f64;
            let mut swing_mm = 0.0f64;
            for (demo, range) in demos.iter().zip(&summary.ranges) {
                let samples = &demo.samples[range.clone()];
                let start = Vector3::from(samples[0].position_mm);
                let end = Vector3::from(samples[samples.len() - 1].position_mm);
                let chord = (end - start).normalize();
                for p in points_mm {
                    let w = start + rotation * p;
                    let nearest = samples
                        .iter()
                        .map(|s| (Vector3::from(s.position_mm) - w).norm())
                        .fold(f64::INFINITY, f64::min);
                    worst_mm = worst_mm.max(nearest);
                    // How far the path leaves the straight start–end line.
                    let off = (w - start) - chord * (w - start).dot(&chord);
                    swing_mm = swing_mm.max(off.norm());
                }
            }
            eprintln!(
                "seed {seed}, {}: {} points, farthest from a demonstration {worst_mm:.1} mm, swing {swing_mm:.1} mm",
                subtask.name,
                points_mm.len()
            );
            // The demonstrations spread over the region by ±2 cm about
            // each other; the path keeps inside it, so every point lies
            // near every demonstration.
            assert!(worst_mm < 30.0, "{}: {worst_mm} mm", subtask.name);
            assert!(swing_mm > 30.0, "{}: no swing round the hole", subtask.name);
            checked += 1;
        }
        assert!(
            checked >= 1,
            "seed {seed}: no one-surface path in\n{source}"
        );
    }
}
