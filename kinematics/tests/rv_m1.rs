//! The RV-M1 model (targets/robots/rv_m1.urdf) against hand computation from
//! its published dimensions: shoulder 300 mm above the base, upper arm
//! 250 mm, forearm 160 mm, wrist pitch axis to flange 72 mm; joint ranges
//! waist ±150°, shoulder -30..100°, elbow -110..0°, pitch ±90°, roll ±180°.
//! In the arm plane, with θ the shoulder, elbow, pitch angles (up positive):
//!   r = 250 cos θ2 + 160 cos(θ2+θ3) + 72 cos(θ2+θ3+θ4)
//!   z = 300 + 250 sin θ2 + 160 sin(θ2+θ3) + 72 sin(θ2+θ3+θ4)
//! and (x, y) = r (cos θ1, sin θ1).

mod common;

use common::{chain, pose_error};
use nalgebra::{Point3, UnitQuaternion, Vector3};
use phd_kinematics::{Chain, IkOptions, IkOutcome, IkTarget, Unreachable};

fn rv_m1() -> Chain {
    chain("rv_m1.urdf", None, None)
}

fn deg(q: [f64; 5]) -> Vec<f64> {
    q.iter().map(|d| d.to_radians()).collect()
}

fn assert_at(c: &Chain, q: [f64; 5], expected: [f64; 3]) {
    let p = c.tool_position_mm(&deg(q));
    let e = Vector3::from(expected);
    assert!((p.coords - e).norm() < 1e-3, "q {q:?}: {p} vs {e}");
}

#[test]
fn chain_is_the_five_axes_with_published_limits_and_speeds() {
    let c = rv_m1();
    assert_eq!(c.base_link, "base_link");
    assert_eq!(c.tip_link, "flange", "the only leaf is the default tip");
    assert_eq!(
        c.joint_names(),
        ["waist", "shoulder", "elbow", "wrist_pitch", "wrist_roll"]
    );
    let limits: Vec<(f64, f64)> = c
        .joints()
        .iter()
        .map(|j| (j.lower.to_degrees(), j.upper.to_degrees()))
        .collect();
    let published = [
        (-150.0, 150.0),
        (-30.0, 100.0),
        (-110.0, 0.0),
        (-90.0, 90.0),
        (-180.0, 180.0),
    ];
    for (l, p) in limits.iter().zip(published) {
        assert!(
            (l.0 - p.0).abs() < 1e-4 && (l.1 - p.1).abs() < 1e-4,
            "{l:?} vs {p:?}"
        );
    }
    let speeds: Vec<f64> = c
        .velocity_limits()
        .iter()
        .map(|v| v.expect("every RV-M1 joint has a speed").to_degrees())
        .collect();
    for (s, p) in speeds.iter().zip([120.0, 72.0, 109.0, 100.0, 163.0]) {
        assert!((s - p).abs() < 1e-4, "{s} vs {p} deg/s");
    }
}

#[test]
fn forward_kinematics_matches_hand_computation() {
    let c = rv_m1();
    // Everything straight forward: r = 250 + 160 + 72.
    assert_at(&c, [0.0, 0.0, 0.0, 0.0, 0.0], [482.0, 0.0, 300.0]);
    // Waist 90°, upper arm up, forearm forward, tool down: (0, 160, 300 + 250 - 72).
    assert_at(&c, [90.0, 90.0, -90.0, -90.0, 0.0], [0.0, 160.0, 478.0]);
    // r = 250 cos 30° + 160 cos(-30°) + 72 cos(-90°) = 355.070;
    // z = 300 + 125 - 80 - 72 = 273.
    let r = 250.0 * 30f64.to_radians().cos() + 160.0 * 30f64.to_radians().cos();
    assert_at(&c, [0.0, 30.0, -60.0, -60.0, 0.0], [r, 0.0, 273.0]);
    // Waist -45° puts the same arm at (r cos 45°, -r sin 45°).
    let h = r / 2f64.sqrt();
    assert_at(&c, [-45.0, 30.0, -60.0, -60.0, 37.0], [h, -h, 273.0]);
    // Roll does not move the flange centre.
    assert_at(&c, [0.0, 0.0, 0.0, 0.0, 120.0], [482.0, 0.0, 300.0]);
}

#[test]
fn tool_offset_is_in_the_flange_frame() {
    // Flange z is the tool axis: a 100 mm tool pointing down ends 100 mm lower.
    let c = rv_m1().with_tool_offset_mm(Vector3::new(0.0, 0.0, 100.0));
    let r = 250.0 * 30f64.to_radians().cos() + 160.0 * 30f64.to_radians().cos();
    assert_at(&c, [0.0, 30.0, -60.0, -60.0, 0.0], [r, 0.0, 173.0]);
    // Flange x points down at zero roll; roll +90° about the forward tool axis
    // turns it to +y.
    let c = rv_m1().with_tool_offset_mm(Vector3::new(10.0, 0.0, 0.0));
    assert_at(&c, [0.0, 0.0, 0.0, 0.0, 0.0], [482.0, 0.0, 290.0]);
    assert_at(&c, [0.0, 0.0, 0.0, 0.0, 90.0], [482.0, 10.0, 300.0]);
}

#[test]
fn position_target_is_reached_within_limits() {
    let c = rv_m1().with_tool_offset_mm(Vector3::new(0.0, 0.0, 105.0));
    let target = Point3::new(250.0, 120.0, 150.0);
    let IkOutcome::Reachable(s) =
        c.inverse_kinematics(&IkTarget::position_mm(target), &IkOptions::default())
    else {
        panic!("(250, 120, 150) is inside the RV-M1's workspace");
    };
    assert!(c.within_limits(&s.joints));
    assert!((c.tool_position_mm(&s.joints) - target).norm() < 0.01);
    // No lateral offset: the waist points at the target.
    assert!((s.joints[0] - 120f64.atan2(250.0)).abs() < 1e-6);
}

#[test]
fn waist_beyond_its_range_is_named() {
    // At waist 170° the point lies behind the robot, where the arm cannot
    // reach backwards (the shoulder stops 10° past vertical).
    let c = rv_m1();
    let p = c.tool_position_mm(&deg([170.0, 30.0, -60.0, -60.0, 0.0]));
    let IkOutcome::Unreachable(Unreachable::JointLimit { violation, .. }) =
        c.inverse_kinematics(&IkTarget::position_mm(p), &IkOptions::default())
    else {
        panic!("waist 170° is outside ±150°");
    };
    assert_eq!(violation.joint, "waist");
    assert!((violation.needed.to_degrees() - 170.0).abs() < 0.01);
    assert_eq!(
        violation.to_string(),
        "joint `waist` would need 170.0°, limit 150.0°"
    );
}

#[test]
fn elbow_beyond_its_range_is_named() {
    // A full pose fixes the planar arm up to the elbow branch; the other
    // branch needs elbow +130°, further out.
    let c = rv_m1();
    let pose = c.tool_pose_mm(&deg([0.0, 60.0, -130.0, 0.0, 0.0]));
    let IkOutcome::Unreachable(Unreachable::JointLimit { violation, .. }) =
        c.inverse_kinematics(&IkTarget::pose_mm(&pose), &IkOptions::default())
    else {
        panic!("elbow -130° is outside -110..0°");
    };
    assert_eq!(
        violation.to_string(),
        "joint `elbow` would need -130.0°, limit -110.0°"
    );
}

#[test]
fn beyond_reach_is_out_of_workspace() {
    // The farthest point at shoulder height is 482 mm out: 1000 mm is 518 mm short.
    let c = rv_m1();
    let target = IkTarget::position_mm(Point3::new(1000.0, 0.0, 300.0));
    let IkOutcome::Unreachable(Unreachable::OutOfWorkspace {
        position_error_mm, ..
    }) = c.inverse_kinematics(&target, &IkOptions::default())
    else {
        panic!("1000 mm is beyond the RV-M1's reach");
    };
    assert!(
        (position_error_mm - 518.0).abs() < 0.5,
        "{position_error_mm}"
    );
}

#[test]
fn five_axes_drop_the_rotation_out_of_the_arm_plane() {
    // Tool pointing down in the x-z arm plane, then tilted 10° sideways
    // (about base x): the tilt needs the missing sixth axis. The closest
    // reachable orientation is 10° off, about base x; the position is kept.
    let c = rv_m1();
    let q = deg([0.0, 30.0, -60.0, -60.0, 0.0]);
    let pose = c.tool_pose_mm(&q);
    let tilted =
        UnitQuaternion::from_axis_angle(&Vector3::x_axis(), 10f64.to_radians()) * pose.rotation;
    let target = IkTarget {
        position_mm: Point3::from(pose.translation.vector),
        orientation: Some(tilted),
    };
    let IkOutcome::Reachable(s) = c.inverse_kinematics(&target, &IkOptions::default()) else {
        panic!("the position is reachable");
    };
    let reached = c.tool_pose_mm(&s.joints);
    let (dp, _) = pose_error(&pose, &reached);
    assert!(dp < 0.01, "position kept: {dp} mm");
    let dropped = s
        .dropped
        .expect("a 5-axis arm reports the dropped component");
    assert_eq!(dropped.axes_base.len(), 1);
    assert!(
        dropped.axes_base[0].x.abs() > 0.999,
        "{:?}",
        dropped.axes_base
    );
    assert!(
        (dropped.angle_rad.to_degrees() - 10.0).abs() < 0.05,
        "{}",
        dropped.angle_rad.to_degrees()
    );
    // A reachable orientation drops nothing.
    let IkOutcome::Reachable(s) =
        c.inverse_kinematics(&IkTarget::pose_mm(&pose), &IkOptions::default())
    else {
        panic!("FK pose is reachable");
    };
    assert!(s.dropped.expect("still reported").angle_rad < 1e-4);
}

#[test]
fn joint_speeds_for_a_cartesian_speed() {
    let c = rv_m1();
    let q = deg([0.0, 30.0, -60.0, -60.0, 0.0]);
    let r = 250.0 * 30f64.to_radians().cos() + 160.0 * 30f64.to_radians().cos();
    // Sideways at 100 mm/s, r mm from the waist axis: only the waist turns,
    // at 100 / r rad/s.
    let s = c.joint_speeds_for(&q, Vector3::new(0.0, 100.0, 0.0), None);
    assert!((s.speeds[0] - 100.0 / r).abs() < 1e-9, "{:?}", s.speeds);
    assert!(s.speeds[1..].iter().all(|v| v.abs() < 1e-9));
    assert!(s.within_limits());
    // 1000 mm/s needs 161.4°/s of the waist, limit 120°/s.
    let s = c.joint_speeds_for(&q, Vector3::new(0.0, 1000.0, 0.0), None);
    let worst = s.worst.expect("too fast for the waist");
    assert_eq!(
        worst.to_string(),
        format!(
            "joint `waist` would need {:.1}°/s, limit 120.0°/s",
            (1000.0 / r).to_degrees()
        )
    );
    // The fastest sideways speed is 120°/s times r.
    let max = c
        .max_tool_speed_mm_per_s(&q, Vector3::y())
        .expect("limits known");
    assert!((max - 120f64.to_radians() * r).abs() < 1e-6, "{max}");
    // Straight arm, moving up: least-norm speeds share the motion in
    // proportion to each axis' lever arm (482, 232, 72 mm).
    let s = c.joint_speeds_for(&[0.0; 5], Vector3::new(0.0, 0.0, 100.0), None);
    let levers = [482.0, 232.0, 72.0];
    let sum: f64 = levers.iter().map(|l| l * l).sum();
    for (v, l) in s.speeds[1..4].iter().zip(levers) {
        assert!((v - 100.0 * l / sum).abs() < 1e-9, "{:?}", s.speeds);
    }
    // An angular velocity about the dropped axis cannot be made: with the
    // arm straight forward that is a yaw about the vertical (turning the
    // waist would move the tool point).
    let s = c.joint_speeds_for(
        &[0.0; 5],
        Vector3::zeros(),
        Some(Vector3::new(0.0, 0.0, 0.1)),
    );
    assert!(
        s.unattainable_rad_per_s > 0.0999,
        "{}",
        s.unattainable_rad_per_s
    );
    let s = c.joint_speeds_for(
        &deg([0.0, 30.0, -60.0, -60.0, 0.0]),
        Vector3::zeros(),
        Some(Vector3::new(0.1, 0.0, 0.0)),
    );
    assert!(
        (s.unattainable_rad_per_s - 0.1).abs() < 1e-9,
        "a sideways tilt of a downward tool is dropped"
    );
}

#[test]
fn structure_matches_the_real_rv_m2_model() {
    // The RV-M2 URDF (real, from mhar-vell/movemaster_control) has the same
    // axis layout: a vertical waist, three parallel horizontal pitch axes,
    // then a roll axis perpendicular to them.
    let m2 = chain("movemaster_rv_m2.urdf", None, Some("L5"));
    for c in [rv_m1(), m2] {
        let (_, cols) = c.jacobian(&[0.0; 5]);
        let axis = |i: usize| Vector3::new(cols[i][3], cols[i][4], cols[i][5]);
        assert!(axis(0).z.abs() > 0.999, "{}: waist vertical", c.robot_name);
        for i in 1..4 {
            assert!(
                axis(i).z.abs() < 1e-3,
                "{}: axis {i} horizontal",
                c.robot_name
            );
            assert!(
                axis(i).cross(&axis(1)).norm() < 2e-3,
                "{}: axis {i} parallel to shoulder",
                c.robot_name
            );
        }
        assert!(
            axis(4).dot(&axis(3)).abs() < 2e-3,
            "{}: roll perpendicular to pitch",
            c.robot_name
        );
    }
}

#[test]
fn straight_move_fails_where_it_leaves_the_workspace() {
    // Along x at shoulder height, the flange reaches at most 482 mm out:
    // a move from x = 200 to x = 600 fails at (482 - 200) / 400 = 0.705.
    let c = rv_m1();
    let from = Point3::new(200.0, 0.0, 300.0);
    let to = Point3::new(600.0, 0.0, 300.0);
    let Err(failure) = c.straight_move(from, to, None, 1.0, &IkOptions::default()) else {
        panic!("600 mm is out of reach");
    };
    assert!(
        failure.fraction > 0.705 && failure.fraction <= 0.705 + 1.0 / 400.0 + 1e-9,
        "{}",
        failure.fraction
    );
    assert!(matches!(failure.reason, Unreachable::OutOfWorkspace { .. }));

    // Inside the workspace every sample is reached, and neighbours are close.
    let to = Point3::new(400.0, 100.0, 250.0);
    let Ok(sampled) = c.straight_move(from, to, None, 2.0, &IkOptions::default()) else {
        panic!("the move stays inside the workspace");
    };
    assert_eq!(
        sampled.samples.len(),
        116,
        "ceil(229.1 mm / 2 mm) + 1 samples"
    );
    for s in &sampled.samples {
        assert!((c.tool_position_mm(&s.joints) - s.position_mm).norm() < 0.01);
        assert!(c.within_limits(&s.joints));
    }
    assert!(
        sampled.largest_joint_step.1 < 2f64.to_radians(),
        "{:?}",
        sampled.largest_joint_step
    );
}

#[test]
fn a_move_to_the_edge_of_f64_fails_at_once() {
    // A script's `[1e308, 0, 300] mm`: the sample count once overflowed
    // (and would have reserved memory for 2e307 samples); the move fails
    // where it leaves the 482 mm reach, within a few samples of its start.
    let c = rv_m1();
    let from = Point3::new(200.0, 0.0, 300.0);
    let to = Point3::new(1e308, 0.0, 300.0);
    let Err(failure) = c.straight_move(from, to, None, 5.0, &IkOptions::default()) else {
        panic!("1e308 mm is out of reach");
    };
    assert!(matches!(failure.reason, Unreachable::OutOfWorkspace { .. }));
    assert!(failure.position_mm.x.is_finite() && failure.position_mm.x > 482.0);
}

#[test]
fn arbitrary_orientations_keep_the_position_and_drop_at_most_the_given_error() {
    // Position from FK of joints within limits (so reachable); orientation
    // turned by up to 30° about a random axis (in general not reachable by
    // five axes). The answer must reach the position within limits, and say
    // what it drops. Its orientation error should be no worse than that of
    // the sampled joints (a feasible answer), but the solver finds a local
    // optimum: in about 1 % of cases it is worse (measured: 3 of 400 with
    // seed 21). That rate is bounded here, not hidden.
    let c = rv_m1().with_tool_offset_mm(Vector3::new(0.0, 0.0, 50.0));
    let mut rng = common::Rng(21);
    let options = IkOptions::default();
    let mut worse: Vec<(usize, f64, f64)> = Vec::new();
    let cases = 400;
    for case in 0..cases {
        let q = rng.joints_within(&c);
        let pose = c.tool_pose_mm(&q);
        let axis = Vector3::new(rng.unit() - 0.5, rng.unit() - 0.5, rng.unit() - 0.5);
        let turn =
            UnitQuaternion::from_scaled_axis(axis.normalize() * (30f64.to_radians() * rng.unit()));
        let asked = turn * pose.rotation;
        let target = IkTarget {
            position_mm: Point3::from(pose.translation.vector),
            orientation: Some(asked),
        };
        let IkOutcome::Reachable(s) = c.inverse_kinematics(&target, &options) else {
            panic!("case {case}: position of {q:?} is reachable");
        };
        let reached = c.tool_pose_mm(&s.joints);
        assert!(
            (reached.translation.vector - pose.translation.vector).norm() < 0.01,
            "case {case}"
        );
        assert!(c.within_limits(&s.joints));
        let feasible_error = (asked.inverse() * pose.rotation).angle();
        let error = (asked.inverse() * reached.rotation).angle();
        if error > feasible_error + 1e-4 {
            worse.push((case, error.to_degrees(), feasible_error.to_degrees()));
        }
        let dropped = s.dropped.expect("5 axes");
        assert!((dropped.angle_rad - error).abs() < 1e-3, "case {case}");
    }
    eprintln!(
        "worse than the sampled joints: {} of {cases}: {worse:?}",
        worse.len()
    );
    assert!(
        worse.len() * 100 <= 3 * cases,
        "{} of {cases} worse",
        worse.len()
    );
}
