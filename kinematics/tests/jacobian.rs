//! The geometric Jacobian (`Chain::jacobian`) against central finite
//! differences of forward kinematics on the real arms of targets/robots
//! (KUKA iiwa, Franka Panda, UR5), and the effort limits read from their
//! URDFs. The Jacobian drives the Cartesian impedance law and the wrench
//! estimate of runtime/src/arm, so an error here is a wrong torque there.

mod common;

use common::{chain, Rng};
use nalgebra::{Isometry3, Vector3};
use phd_kinematics::Chain;

/// The arms, with their tool chains and a tool point off the flange axis
/// (so angular errors show in the linear rows too).
fn arms() -> Vec<(&'static str, Chain)> {
    let tool = Vector3::new(20.0, -10.0, 120.0);
    vec![
        (
            "iiwa",
            chain("kuka_iiwa_pybullet.urdf", None, None).with_tool_offset_mm(tool),
        ),
        (
            "panda",
            chain(
                "franka_panda_pybullet.urdf",
                None,
                Some("panda_grasptarget"),
            )
            .with_tool_offset_mm(tool),
        ),
        (
            "ur5",
            chain("ur5_robot.urdf", None, Some("tool0")).with_tool_offset_mm(tool),
        ),
    ]
}

/// Rotation from `a` to `b` as a rotation vector in the base frame.
fn rotation_vector(a: &Isometry3<f64>, b: &Isometry3<f64>) -> Vector3<f64> {
    (b.rotation * a.rotation.inverse()).scaled_axis()
}

/// Central difference of the tool pose in joint `i`: mm/rad and rad/rad.
fn numeric_column(c: &Chain, q: &[f64], i: usize, h: f64) -> (Vector3<f64>, Vector3<f64>) {
    let mut plus = q.to_vec();
    let mut minus = q.to_vec();
    plus[i] += h;
    minus[i] -= h;
    let (p, m) = (c.tool_pose_mm(&plus), c.tool_pose_mm(&minus));
    let v = (p.translation.vector - m.translation.vector) / (2.0 * h);
    let w = rotation_vector(&m, &p) / (2.0 * h);
    (v, w)
}

#[test]
fn jacobian_columns_are_the_derivatives_of_forward_kinematics() {
    // Central differences err by O(h²·|d³x/dq³|): with h = 1e-5 rad and a
    // reach near 1 m that is ~1e-7 mm/rad, far under the tolerances.
    let h = 1e-5;
    for (name, c) in arms() {
        let mut rng = Rng(0x5eed ^ c.dof() as u64);
        for trial in 0..50 {
            let q = rng.joints_within(&c);
            let (pose, columns) = c.jacobian(&q);
            assert_eq!(columns.len(), c.dof());
            let fk = c.tool_pose_mm(&q);
            assert!(
                (pose.translation.vector - fk.translation.vector).norm() < 1e-9,
                "{name}: the Jacobian's pose is FK's"
            );
            for (i, col) in columns.iter().enumerate() {
                let (v, w) = numeric_column(&c, &q, i, h);
                let dv = (col.fixed_rows::<3>(0) - v).norm();
                let dw = (col.fixed_rows::<3>(3) - w).norm();
                assert!(
                    dv < 1e-4,
                    "{name} trial {trial} joint {i}: linear column off by {dv} mm/rad"
                );
                assert!(
                    dw < 1e-7,
                    "{name} trial {trial} joint {i}: angular column off by {dw} rad/rad"
                );
            }
        }
    }
}

#[test]
fn a_revolute_column_is_unit_angular_and_perpendicular_linear() {
    // For a revolute joint the angular part is the unit axis and the linear
    // part ω × r is perpendicular to it: properties FK differences cannot
    // fake by accident.
    for (name, c) in arms() {
        let q = c.home();
        let (_, columns) = c.jacobian(&q);
        for (i, col) in columns.iter().enumerate() {
            let w = col.fixed_rows::<3>(3).into_owned();
            let v = col.fixed_rows::<3>(0).into_owned();
            assert!((w.norm() - 1.0).abs() < 1e-12, "{name} joint {i}: |ω| = 1");
            assert!(v.dot(&w).abs() < 1e-9, "{name} joint {i}: v ⟂ ω");
        }
    }
}

#[test]
fn effort_limits_are_the_urdfs() {
    let by_arm: Vec<(&str, Vec<f64>)> = vec![
        // bullet3's iiwa model: 300 N·m on every joint (the real arm's
        // 320/176/110/40 are not in this file).
        ("iiwa", vec![300.0; 7]),
        ("panda", vec![87.0, 87.0, 87.0, 87.0, 12.0, 12.0, 12.0]),
        ("ur5", vec![150.0, 150.0, 150.0, 28.0, 28.0, 28.0]),
    ];
    for ((name, c), (same, expected)) in arms().into_iter().zip(by_arm) {
        assert_eq!(name, same);
        let limits: Vec<f64> = c.effort_limits().into_iter().flatten().collect();
        assert_eq!(limits, expected, "{name}");
    }
}
