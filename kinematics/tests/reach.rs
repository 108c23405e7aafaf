//! The arm's reach (`Chain::reach_mm` about `Chain::reach_centre_mm`)
//! against brute force: no sampled configuration within the joint limits
//! puts the tool farther, and some come within a few per cent of it; for
//! the RV-M1, against its published dimensions (shoulder 300 mm above the
//! base, 250 + 160 + 72 mm to the flange, plus the 105 mm gripper).
//! Random configurations are seeded (tuning seeds 1000–1999).

mod common;

use common::{chain, Rng};
use nalgebra::Vector3;
use phd_kinematics::Chain;

/// The farthest tool point of `n` configurations drawn within the limits.
fn sampled_max_mm(c: &Chain, n: usize, seed: u64) -> f64 {
    let centre = c.reach_centre_mm();
    let mut rng = Rng(seed);
    (0..n)
        .map(|_| (c.tool_position_mm(&rng.joints_within(c)).coords - centre).norm())
        .fold(0.0, f64::max)
}

#[test]
fn rv_m1_reach_is_the_arm_straight_out_from_the_shoulder() {
    let c = chain("rv_m1.urdf", None, None).with_tool_offset_mm(Vector3::new(0.0, 0.0, 105.0));
    // The shoulder: on the waist axis, 300 mm up.
    assert!((c.reach_centre_mm() - Vector3::new(0.0, 0.0, 300.0)).norm() < 1e-9);
    // Straight out is within every limit (elbow and pitch 0), so the
    // reach is the link sum from the shoulder: 250 + 160 + 72 + 105 mm.
    assert!((c.reach_mm() - 587.0).abs() < 1e-3, "{}", c.reach_mm());
    // The old bound summed from the base: 300 mm of column more.
    assert!(
        (c.link_sum_mm() - 887.0).abs() < 1e-3,
        "{}",
        c.link_sum_mm()
    );
    let flange = chain("rv_m1.urdf", None, None);
    assert!(
        (flange.reach_mm() - 482.0).abs() < 1e-3,
        "{}",
        flange.reach_mm()
    );
}

#[test]
fn no_sampled_configuration_reaches_farther_and_some_come_close() {
    let arms = [
        ("rv_m1.urdf", None, None, [0.0, 0.0, 105.0]),
        ("kuka_iiwa_pybullet.urdf", None, None, [0.0, 0.0, 0.0]),
        (
            "franka_panda_pybullet.urdf",
            None,
            Some("panda_link8"),
            [0.0, 0.0, 100.0],
        ),
        ("ur5_robot.urdf", None, Some("tool0"), [0.0, 0.0, 0.0]),
        ("movemaster_rv_m2.urdf", None, Some("L52"), [0.0, 0.0, 0.0]),
    ];
    for (i, (file, base, tip, tool)) in arms.into_iter().enumerate() {
        let c = chain(file, base, tip).with_tool_offset_mm(Vector3::from(tool));
        let reach = c.reach_mm();
        let sampled = sampled_max_mm(&c, 100_000, 1000 + i as u64);
        eprintln!(
            "{file}: reach {reach:.1} mm, sampled {sampled:.1} mm, link sum {:.1} mm",
            c.link_sum_mm()
        );
        assert!(
            sampled <= reach + 1e-6,
            "{file}: sampled {sampled} > reach {reach}"
        );
        assert!(reach <= c.link_sum_mm() + 1e-6, "{file}");
        assert!(
            sampled >= 0.95 * reach,
            "{file}: reach {reach} far above sampled {sampled}"
        );
    }
}

/// A planar two-link arm with a limited elbow: the farthest point is the
/// law of cosines at the limit nearest straight, not the link sum.
#[test]
fn a_limited_elbow_reaches_the_law_of_cosines() {
    let urdf = r#"<robot name="two">
      <link name="base"/><link name="upper"/><link name="fore"/>
      <joint name="shoulder" type="revolute">
        <parent link="base"/><child link="upper"/><axis xyz="0 0 1"/>
        <limit lower="-3" upper="3" effort="1" velocity="1"/>
      </joint>
      <joint name="elbow" type="revolute">
        <origin xyz="0.3 0 0"/>
        <parent link="upper"/><child link="fore"/><axis xyz="0 0 1"/>
        <limit lower="1.0" upper="2.5" effort="1" velocity="1"/>
      </joint></robot>"#;
    let c = phd_kinematics::RobotModel::from_urdf_str(urdf, None, None)
        .expect("chain")
        .with_tool_offset_mm(Vector3::new(200.0, 0.0, 0.0));
    // |r|² = 300² + 200² + 2·300·200·cos(1 rad).
    let expected =
        (300.0f64.powi(2) + 200.0f64.powi(2) + 2.0 * 300.0 * 200.0 * 1.0f64.cos()).sqrt();
    assert!(
        (c.reach_mm() - expected).abs() < 1e-6,
        "{} vs {expected}",
        c.reach_mm()
    );
    assert!((c.link_sum_mm() - 500.0).abs() < 1e-9);
}
