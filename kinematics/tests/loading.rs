//! Loading real URDFs (targets/robots, copied from their public sources) and
//! choosing chains in them; errors on bad input. Truth: the files' own
//! numbers, summed by hand, and well-known zero poses.

mod common;

use common::{chain, robot_text};
use nalgebra::Vector3;
use phd_kinematics::{JointKind, LinkRole, ModelError, RobotModel};

fn error_of(text: &str, base: Option<&str>, tip: Option<&str>) -> ModelError {
    match RobotModel::from_urdf_str(text, base, tip) {
        Ok(c) => panic!("expected an error, got a chain to {}", c.tip_link),
        Err(e) => e,
    }
}

fn assert_close(a: Vector3<f64>, b: [f64; 3], tol: f64) {
    assert!((a - Vector3::from(b)).norm() < tol, "{a:?} vs {b:?}");
}

#[test]
fn ur5_has_one_chain_and_its_known_zero_pose() {
    let c = chain("ur5_robot.urdf", None, None);
    assert_eq!(c.base_link, "world");
    // Two leaf frames (ee_link, tool0) hang from wrist_3_link: the default
    // tip is the last moving link.
    assert_eq!(c.tip_link, "wrist_3_link");
    assert_eq!(c.dof(), 6);
    // tool0 at zero: x = 0.425 + 0.39225, y = 0.13585 - 0.1197 + 0.093 + 0.0823,
    // z = 0.089159 - 0.09465 (m), the UR5's well-known zero pose.
    let tool0 = chain("ur5_robot.urdf", None, Some("tool0"));
    let p = tool0.tool_position_mm(&[0.0; 6]);
    assert_close(p.coords, [817.25, 191.45, -5.491], 1e-6);
    assert_eq!(tool0.velocity_limits()[0], Some(3.15));
}

#[test]
fn franka_fingers_make_the_chain_ambiguous() {
    let text = robot_text("franka_panda_pybullet.urdf");
    let ModelError::AmbiguousChain { base, candidates } = error_of(&text, None, None) else {
        panic!("expected an ambiguous chain");
    };
    assert_eq!(base, None);
    let tips: Vec<&str> = candidates.iter().map(|c| c.tip_link.as_str()).collect();
    assert_eq!(
        tips,
        ["panda_leftfinger", "panda_rightfinger", "panda_grasptarget"]
    );
    assert!(candidates.iter().all(|c| c.base_link == "panda_link0"));
    assert_eq!(candidates[0].joints.len(), 8);
    assert_eq!(candidates[2].joints.len(), 7);

    // panda_link8 at zero: x = 0.0825 - 0.0825 + 0.088, z = 0.333 + 0.316 + 0.384 - 0.107.
    let arm = chain("franka_panda_pybullet.urdf", None, Some("panda_link8"));
    assert_eq!(arm.dof(), 7);
    assert_close(
        arm.tool_position_mm(&[0.0; 7]).coords,
        [88.0, 0.0, 926.0],
        1e-6,
    );

    // A finger is a prismatic joint: metres become millimetres.
    let finger = chain("franka_panda_pybullet.urdf", None, Some("panda_leftfinger"));
    let j = &finger.joints()[7];
    assert_eq!(j.kind, JointKind::Prismatic);
    assert!((j.upper - 40.0).abs() < 1e-9 && j.lower == 0.0);
    assert!((j.velocity_limit.unwrap_or(0.0) - 200.0).abs() < 1e-9);
}

#[test]
fn kuka_iiwa_and_urdf_rs_sample_load_without_arguments() {
    let kuka = chain("kuka_iiwa_pybullet.urdf", None, None);
    assert_eq!((kuka.dof(), kuka.tip_link.as_str()), (7, "lbr_iiwa_link_7"));
    // Straight up at zero: 0.1575 + 0.2025 + 0.2045 + 0.2155 + 0.1845 + 0.2155 + 0.081 m.
    assert_close(
        kuka.tool_position_mm(&[0.0; 7]).coords,
        [0.0, 0.0, 1261.0],
        1e-6,
    );
    let sample = chain("urdf_rs_sample.urdf", None, None);
    assert_eq!(sample.dof(), 6);
    assert_eq!(sample.tip_link, "wrist2");
}

#[test]
fn rv_m2_three_arms_need_base_or_tip() {
    let text = robot_text("movemaster_rv_m2.urdf");
    let ModelError::AmbiguousChain { candidates, .. } = error_of(&text, None, None) else {
        panic!("expected an ambiguous chain");
    };
    let pairs: Vec<(&str, &str)> = candidates
        .iter()
        .map(|c| (c.base_link.as_str(), c.tip_link.as_str()))
        .collect();
    assert_eq!(pairs, [("Base", "L5"), ("Base2", "L52"), ("Base3", "L53")]);
    assert_eq!(candidates[1].joints, ["J12", "J22", "J32", "J42", "J52"]);
    assert_eq!(
        candidates[0].leaf_links,
        ["d400_link", "Grip1", "Grip2"],
        "camera and gripper frames offered as tips"
    );

    // Base3 hangs below Base2, so naming Base2 alone still leaves two arms.
    let ModelError::AmbiguousChain { base, candidates } = error_of(&text, Some("Base2"), None)
    else {
        panic!("expected an ambiguous chain");
    };
    assert_eq!(base.as_deref(), Some("Base2"));
    assert_eq!(candidates.len(), 2);

    let only = chain("movemaster_rv_m2.urdf", Some("Base3"), None);
    assert_eq!(only.joint_names(), ["J13", "J23", "J33", "J43", "J53"]);
    // Arm 2 from the world frame: Base2 is 0.7 m along -y of Base;
    // J1 at z 0.400, then 0.120 + 0.250 + 0.200 m along x at zero.
    let arm2 = chain("movemaster_rv_m2.urdf", None, Some("L52"));
    assert_eq!(arm2.base_link, "Base");
    assert_close(
        arm2.tool_position_mm(&[0.0; 5]).coords,
        [570.0, -700.0, 400.0],
        1e-6,
    );

    assert_eq!(
        error_of(&text, Some("Base3"), Some("L52")),
        ModelError::NotConnected {
            base: "Base3".into(),
            tip: "L52".into()
        }
    );
}

#[test]
fn k_sample_names_an_undeclared_root_link() {
    // The `k` crate's sample declares `root_body` but its joints hang from
    // `root`; urdfdom rejects that too.
    let text = robot_text("k_sample.urdf");
    assert_eq!(
        error_of(&text, None, Some("l_wrist2")),
        ModelError::UndeclaredLink {
            joint: "l_shoulder_yaw".into(),
            link: "root".into(),
            line: Some(165)
        }
    );
    // Repaired, it is a two-arm robot: the chain must be named.
    let repaired = text.replace("link=\"root\"", "link=\"root_body\"");
    let ModelError::AmbiguousChain { candidates, .. } = error_of(&repaired, None, None) else {
        panic!("expected an ambiguous chain");
    };
    let tips: Vec<&str> = candidates.iter().map(|c| c.tip_link.as_str()).collect();
    assert_eq!(tips, ["l_wrist2", "r_wrist2"]);
}

#[test]
fn unknown_link_is_named_with_a_suggestion() {
    let text = robot_text("movemaster_rv_m2.urdf");
    assert_eq!(
        error_of(&text, None, Some("L6")),
        ModelError::UnknownLink {
            name: "L6".into(),
            role: LinkRole::Tip,
            suggestion: Some("L1".into())
        }
    );
    let ModelError::UnknownLink {
        role, suggestion, ..
    } = error_of(&text, Some("base3"), None)
    else {
        panic!("expected an unknown link");
    };
    assert_eq!(
        (role, suggestion.as_deref()),
        (LinkRole::Base, Some("Base3"))
    );
}

const ONE_JOINT: &str = r#"<robot name="t">
  <link name="a"/>
  <link name="b"/>
  <link name="c"/>
  <joint name="j" type="TYPE">
    <parent link="a"/>
    <child link="b"/>
    <axis xyz="AXIS"/>
    <limit lower="LOWER" upper="1" effort="1" velocity="1"/>
  </joint>
  <joint name="f" type="fixed">
    <parent link="b"/>
    <child link="c"/>
    <origin xyz="0 0 0.1" rpy="RPY"/>
  </joint>
</robot>"#;

fn one_joint(kind: &str, axis: &str, lower: &str, rpy: &str) -> String {
    ONE_JOINT
        .replace("TYPE", kind)
        .replace("AXIS", axis)
        .replace("LOWER", lower)
        .replace("RPY", rpy)
}

#[test]
fn rpy_is_fixed_axis_roll_pitch_yaw() {
    // Pitch +90° about y turns the tip's z onto the parent's +x, so a tool
    // 50 mm along tip z sits at +x; yaw +90° about z turns x onto y.
    let text = one_joint("revolute", "0 0 1", "-1", "0 1.5707963267948966 0");
    let c = RobotModel::from_urdf_str(&text, None, None)
        .expect("valid")
        .with_tool_offset_mm(Vector3::new(0.0, 0.0, 50.0));
    assert_close(c.tool_position_mm(&[0.0]).coords, [50.0, 0.0, 100.0], 1e-9);
    let text = one_joint("revolute", "0 0 1", "-1", "0 0 1.5707963267948966");
    let c = RobotModel::from_urdf_str(&text, None, None)
        .expect("valid")
        .with_tool_offset_mm(Vector3::new(10.0, 0.0, 0.0));
    assert_close(c.tool_position_mm(&[0.0]).coords, [0.0, 10.0, 100.0], 1e-9);
}

#[test]
fn bad_joints_on_the_chain_are_errors_with_lines() {
    let text = one_joint("revolute", "0 0 1", "2", "0 0 0");
    assert_eq!(
        error_of(&text, None, None),
        ModelError::InvalidLimit {
            joint: "j".into(),
            lower: 2.0,
            upper: 1.0,
            line: Some(5)
        }
    );
    let text = one_joint("revolute", "0 0 0", "-1", "0 0 0");
    assert_eq!(
        error_of(&text, None, None),
        ModelError::ZeroAxis {
            joint: "j".into(),
            line: Some(5)
        }
    );
    let text = one_joint("floating", "0 0 1", "-1", "0 0 0");
    assert!(matches!(
        error_of(&text, None, Some("c")),
        ModelError::UnsupportedJoint { ref joint, ref kind, line: Some(5) } if joint == "j" && kind == "floating"
    ));
    let text = one_joint("fixed", "0 0 1", "-1", "0 0 0");
    assert_eq!(
        error_of(&text, None, None),
        ModelError::NoMovableJoint {
            base: "a".into(),
            tip: None
        }
    );
    // Continuous joints have no position limits.
    let text = one_joint("continuous", "0 0 1", "-1", "0 0 0");
    let c = RobotModel::from_urdf_str(&text, None, None).expect("valid");
    assert!(c.joints()[0].lower.is_infinite() && c.joints()[0].upper.is_infinite());
}

#[test]
fn not_a_tree_or_not_urdf() {
    let text = one_joint("revolute", "0 0 1", "-1", "0 0 0").replace(
        "<parent link=\"b\"/>\n    <child link=\"c\"/>",
        "<parent link=\"a\"/>\n    <child link=\"b\"/>",
    );
    assert!(matches!(
        error_of(&text, None, None),
        ModelError::SeveralParents { ref link, line: Some(3), .. } if link == "b"
    ));
    assert!(matches!(
        error_of("<robot name=\"x\"><link name=", None, None),
        ModelError::Parse { .. }
    ));
    // Parse errors point at the likely line.
    let cases = [
        ("<robot name=\"x\">\n<link name=\"a\"/>\n<link name=\"b\">\n</robot>", 4),
        (
            "<robot name=\"x\">\n<link name=\"a\"/>\n<joint name=\"j\" type=\"revolute\">\n<parent link=\"a\"/>\n</joint>\n</robot>",
            3,
        ),
        (
            "<robot name=\"x\">\n<link name=\"a\"/>\n<joint name=\"j\" type=\"fixed\">\n<origin xyz=\"0 0 0.1m\"/>\n</joint></robot>",
            4,
        ),
    ];
    for (text, line) in cases {
        let ModelError::Parse {
            line: found,
            message,
        } = error_of(text, None, None)
        else {
            panic!("expected a parse error for {text}");
        };
        assert_eq!(found, Some(line), "{message}");
    }
    assert_eq!(
        error_of("<robot name=\"x\"></robot>", None, None),
        ModelError::NoLinks
    );
}

#[test]
fn nan_or_negative_velocity_limits_and_deep_or_huge_files_are_errors() {
    let text = robot_text("rv_m1.urdf");
    for bad in ["-2", "nan", "NaN"] {
        let broken = text.replacen("velocity=\"2.0943951\"", &format!("velocity=\"{bad}\""), 1);
        match error_of(&broken, None, None) {
            // The joint's `<joint name="waist"` line (its limit is on 55).
            ModelError::InvalidVelocity {
                line: Some(50),
                ref joint,
                ..
            } if joint == "waist" => {}
            e => panic!("velocity {bad}: {e:?}"),
        }
    }
    // 15 000 nested elements once overflowed the XML reader's stack.
    let deep = format!(
        "<robot name=\"r\">{}{}</robot>",
        "<link name=\"l\">".repeat(15_000),
        "</link>".repeat(15_000)
    );
    assert!(matches!(
        error_of(&deep, None, None),
        ModelError::TooDeep { line: 1 }
    ));
    let huge = format!(
        "{text}<!--{}-->",
        " ".repeat(phd_kinematics::MAX_URDF_BYTES)
    );
    assert!(matches!(
        error_of(&huge, None, None),
        ModelError::TooLarge { .. }
    ));
}

/// A chain of `n` joints of `kind` below the RV-M1's flange.
fn longer_rv_m1(n: usize, kind: &str) -> String {
    let mut added = String::new();
    let mut parent = "flange".to_string();
    for i in 0..n {
        let child = format!("extra_{i}");
        added.push_str(&format!(
            "<link name=\"{child}\"/><joint name=\"j_{i}\" type=\"{kind}\"><parent link=\"{parent}\"/><child link=\"{child}\"/><origin xyz=\"0 0 0.01\"/><axis xyz=\"0 0 1\"/><limit lower=\"-1\" upper=\"1\" effort=\"1\" velocity=\"1\"/></joint>\n"
        ));
        parent = child;
    }
    robot_text("rv_m1.urdf").replacen("</robot>", &format!("{added}</robot>"), 1)
}

#[test]
fn a_chain_of_more_movable_joints_than_any_robot_is_an_error() {
    // The fuzz harness's 20 000-joint chain took 90 s to check; 5 + 59
    // joints are the limit, 5 + 60 one over it, fixed joints do not count.
    let at_limit = RobotModel::from_urdf_str(&longer_rv_m1(59, "revolute"), None, None);
    assert_eq!(at_limit.expect("64 joints").dof(), 64);
    match error_of(&longer_rv_m1(60, "revolute"), None, None) {
        ModelError::TooManyJoints {
            joints: 65,
            ref tip,
        } if tip == "extra_59" => {}
        e => panic!("{e:?}"),
    }
    let fixed = RobotModel::from_urdf_str(&longer_rv_m1(20_000, "fixed"), None, None);
    assert_eq!(fixed.expect("fixed joints").dof(), 5);
}

#[test]
fn joints_in_a_cycle_are_an_error() {
    let joint = |name: &str, parent: &str, child: &str| {
        format!("<joint name=\"{name}\" type=\"revolute\"><parent link=\"{parent}\"/><child link=\"{child}\"/><axis xyz=\"0 0 1\"/><limit lower=\"-1\" upper=\"1\" effort=\"1\" velocity=\"1\"/></joint>")
    };
    let text = format!(
        "<robot name=\"r\"><link name=\"base\"/><link name=\"a\"/><link name=\"b\"/><link name=\"c\"/>{}{}{}{}</robot>",
        joint("j0", "base", "tip_of_nothing").replace("tip_of_nothing", "a").replace("j0", "jx").replace("base", "c"),
        joint("j1", "a", "b"),
        joint("j2", "b", "c"),
        ""
    );
    // a → b → c → a, each link with one parent; `base` alone is a root.
    match RobotModel::parse(&text) {
        Err(ModelError::Cycle { link }) => assert!(["a", "b", "c"].contains(&link.as_str())),
        other => panic!("{other:?}"),
    }
}

#[test]
fn non_finite_origins_axes_and_limits_are_errors() {
    // Each once loaded (the fuzz harness's finds) and gave NaN poses or an
    // infinite home and reach.
    let text = robot_text("rv_m1.urdf");
    let cases = [
        ("<origin xyz=\"0 0 0.300\"", "<origin xyz=\"0 0 NaN\""),
        (
            "<origin xyz=\"0 0 0.300\" rpy=\"0 0 0\"",
            "<origin xyz=\"0 0 0.300\" rpy=\"inf 0 0\"",
        ),
        ("<axis xyz=\"0 -1 0\"/>", "<axis xyz=\"0 NaN 0\"/>"),
        ("lower=\"-0.5235988\"", "lower=\"-inf\""),
        ("upper=\"1.7453293\"", "upper=\"1e400\""),
    ];
    for (from, to) in cases {
        let broken = text.replacen(from, to, 1);
        assert_ne!(broken, text, "{from}");
        match error_of(&broken, None, None) {
            ModelError::InvalidOrigin {
                ref joint,
                line: Some(60),
            }
            | ModelError::ZeroAxis {
                ref joint,
                line: Some(60),
            }
            | ModelError::InvalidLimit {
                ref joint,
                line: Some(60),
                ..
            } if joint == "shoulder" => {}
            e => panic!("{to}: {e:?}"),
        }
    }
    // Limits near f64::MAX are finite, and so is the home between them.
    let huge = text
        .replacen("upper=\"1.7453293\"", "upper=\"1e308\"", 1)
        .replacen("lower=\"-0.5235988\"", "lower=\"1e308\"", 1);
    let chain = RobotModel::from_urdf_str(&huge, None, None).expect("finite limits");
    assert!(
        chain.home().iter().all(|q| q.is_finite()),
        "{:?}",
        chain.home()
    );
}
