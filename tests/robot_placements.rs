//! The worlds' placements for the 7-axis arms of runtime/peers
//! (`[placements.lbr_iiwa]`, `[placements.panda]`): every point a set of
//! simulated demonstrations visits, taken into the arm's base frame by
//! `WorldSpec::placement_for`, is reachable with the tool pointing down
//! (the orientation the arm driver holds: it keeps the one the peer starts
//! the arm in), by this project's inverse kinematics seeded along the path
//! as the arm moves, at least 5° inside every joint limit. Independent
//! check of the same: the forward kinematics of each solution puts the tool
//! on the point, pointing down. The world's RV-M1 placement fails this for
//! the iiwa on corner (the start cannot be reached with the tool down).

use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};
use phd_demo::Placement;
use phd_kinematics::{Chain, IkOptions, IkOutcome, IkTarget, RobotModel};

fn chain(file: &str) -> Chain {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("runtime/peers/models")
        .join(file);
    let text = std::fs::read_to_string(&path).expect("model");
    RobotModel::from_urdf_str(&text, None, None).expect("chain")
}

/// The smallest distance to a joint limit along `points` (world frame)
/// with the tool down, degrees; Err with the first point out of reach.
fn margin_deg(chain: &Chain, points: &[[f64; 3]], p: &Placement) -> Result<f64, String> {
    let down = UnitQuaternion::from_axis_angle(&Vector3::x_axis(), std::f64::consts::PI);
    let mut seed: Option<Vec<f64>> = None;
    let mut worst = f64::INFINITY;
    for w in points {
        let base = Vector3::from(p.to_base(*w));
        let pose = Isometry3::from_parts(Translation3::from(base), down);
        let opts = IkOptions {
            seed: seed.clone(),
            ..IkOptions::default()
        };
        let q = match chain.inverse_kinematics(&IkTarget::pose_mm(&pose), &opts) {
            IkOutcome::Reachable(s) => s.joints,
            IkOutcome::Unreachable(why) => return Err(format!("{w:?} (base {base:?}): {why}")),
        };
        let reached = chain.tool_pose_mm(&q);
        assert!((reached.translation.vector - base).norm() < 0.01, "{w:?}");
        assert!(reached.rotation.angle_to(&down) < 1e-3, "{w:?}");
        for (v, j) in q.iter().zip(chain.joints()) {
            worst = worst.min((v - j.lower).min(j.upper - v).to_degrees());
        }
        seed = Some(q);
    }
    Ok(worst)
}

fn demonstrated_points(world: &phd_sim::World) -> Vec<[f64; 3]> {
    phd_sim::demonstrate(world, 4, 1000)
        .iter()
        .flat_map(|(d, _)| d.samples.iter().step_by(20).map(|s| s.position_mm))
        .collect()
}

#[test]
fn the_peer_arms_reach_every_demonstrated_point_with_the_tool_down() {
    for world in ["corner", "lid_on_box"] {
        let w = phd_sim::worlds::builtin(world).expect("world");
        let points = demonstrated_points(&w);
        for (robot, file) in [
            ("lbr_iiwa", "kuka_iiwa_primitive.urdf"),
            ("panda", "franka_panda_primitive.urdf"),
        ] {
            let placement = w.spec.placement_for(Some(robot));
            assert_ne!(placement, w.spec.placement, "{world}: {robot} is listed");
            let m = margin_deg(&chain(file), &points, &placement)
                .unwrap_or_else(|e| panic!("{world}, {robot}: unreachable at {e}"));
            assert!(m >= 5.0, "{world}, {robot}: {m:.1}° from a joint limit");
            eprintln!(
                "{world}, {robot}: {} points, {m:.1}° from the nearest joint limit",
                points.len()
            );
        }
    }
}

/// The test can fail: from the RV-M1's placement of corner the iiwa cannot
/// point down at the demonstrations.
#[test]
fn from_the_rv_m1_placement_the_iiwa_does_not_reach_corner() {
    let w = phd_sim::worlds::builtin("corner").expect("world");
    let points = demonstrated_points(&w);
    let r = margin_deg(
        &chain("kuka_iiwa_primitive.urdf"),
        &points,
        &w.spec.placement,
    );
    assert!(r.is_err(), "{r:?}");
}
