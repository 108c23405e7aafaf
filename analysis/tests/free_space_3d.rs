//! The spatial free-motion analysis (App. III) on the hand-built box task:
//! the shorter path is no longer than the quadrant-method path on the same
//! data, both keep the buffer (checked by an independent cross-section
//! hull computation), and neither touches the true obstacle.

#[path = "free_space_fixtures.rs"]
mod fixtures;
#[path = "free_space_sim_3d/reference.rs"]
mod reference;

use fixtures::{fixture_3d, length3, segment_box_distance, OBSTACLE_3D};
use phd_analysis::free_space::{analyse_spatial, FreeMotionConfig, NoiseModel, SpatialAnalysis};
use reference::min_clearance;

fn analysis() -> (fixtures::Fixture, SpatialAnalysis) {
    let f = fixture_3d(15, 200, 11);
    let config = FreeMotionConfig {
        buffer_mm: 2.0,
        noise: NoiseModel::Uniform { half_width_mm: 2.0 },
        // Zones from the data (zones.rs): where the bundle first holds the
        // buffer, plus one buffer.
        zone_mm: None,
        ..FreeMotionConfig::default()
    };
    let a = analyse_spatial(&f.demos, &config).expect("the fixture is consistent");
    (f, a)
}

#[test]
fn shorter_path_beats_the_quadrant_method_and_keeps_the_buffer() {
    let (f, a) = analysis();
    let quadrant_path = a
        .quadrant_path
        .as_ref()
        .expect("the quadrant method works on the fixture");
    let quadrant = length3(quadrant_path);
    let path = length3(&a.path);
    assert!(
        path <= quadrant + 1e-9,
        "path {path} mm > quadrant path {quadrant} mm"
    );
    let c_path = min_clearance(&a, &a.path);
    let c_quadrant = min_clearance(&a, quadrant_path);
    assert!(c_path >= 2.0 - 1e-9, "path clearance {c_path} mm");
    assert!(
        c_quadrant >= 2.0 - 1e-9,
        "quadrant clearance {c_quadrant} mm"
    );
    let shortest_truth = f
        .truth
        .iter()
        .map(|t| length3(t))
        .fold(f64::INFINITY, f64::min);
    eprintln!(
        "3D table: mean demo {:.0} mm, shortest demo {:.0} mm (true shortest {:.0}), quadrant path {:.0} mm, robot path {:.0} mm \
         (buffer 2 mm, 15 demos, zones {:.1}/{:.1} mm, clearance {:.2} mm)",
        a.plan.evidence.mean_demo_mm,
        a.plan.evidence.shortest_demo_mm,
        shortest_truth,
        quadrant,
        path,
        a.zones[0].1,
        a.zones[1].1,
        c_path
    );
    assert!(
        path < a.plan.evidence.shortest_demo_mm,
        "path {path} not shorter than every demonstration"
    );
}

#[test]
fn paths_avoid_the_true_obstacle() {
    let (_, a) = analysis();
    for path in [Some(&a.path), a.quadrant_path.as_ref()]
        .into_iter()
        .flatten()
    {
        for w in path.windows(2) {
            let d = segment_box_distance(w[0], w[1], &OBSTACLE_3D, false);
            assert!(d > 1.0, "segment {w:?} within {d} mm of the box");
        }
    }
}

#[test]
fn paths_join_start_and_target() {
    let (_, a) = analysis();
    for path in [Some(&a.path), a.quadrant_path.as_ref()]
        .into_iter()
        .flatten()
    {
        assert_eq!(path.first(), a.loop_free[0].first());
        assert_eq!(path.last(), a.loop_free[0].last());
    }
    assert!(!a.plan.planar);
    assert_eq!(a.plan.evidence.demos, 15);
}
