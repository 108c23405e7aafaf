//! The arm drivers without Drake physics, on the real iiwa and Panda URDFs
//! (targets/robots): the law against closed forms (a critically damped
//! point mass; the static offset K⁻¹ fⁿ on a simulated arm), the wrench
//! estimate against a wrench put in through τ = Jᵀ F, freshness (no
//! command from a stale status), the limits, and the commands' form.

use nalgebra::{
    DMatrix, DVector, Isometry3, Rotation3, Translation3, UnitQuaternion, Vector3, Vector6,
};
use phd_kinematics::{Chain, RobotModel};

use super::kinematics::ToolKinematics;
use super::law::{cartesian_wrench, ArmGains, Setpoint};
use super::lcmt::{IiwaCommand, IiwaStatus, PandaCommand, PandaStatus};
use super::limits::{clamp, ArmFault, SPEED_MARGIN};
use super::vendor::ArmKind;
use super::wrench::tool_wrench;
use super::{ArmConfig, ArmDriver};
use crate::messages::{channels, ComplianceCommand, ComplianceFrame, Message, Pose};
use crate::node::utime_now;
use crate::robot::Robot;

const IIWA: &str = include_str!("../../../targets/robots/kuka_iiwa_pybullet.urdf");
const PANDA: &str = include_str!("../../../targets/robots/franka_panda_pybullet.urdf");

fn iiwa() -> Chain {
    RobotModel::from_urdf_str(IIWA, None, None)
        .expect("iiwa URDF")
        .with_tool_offset_mm(Vector3::new(0.0, 0.0, 100.0))
}

fn panda() -> Chain {
    RobotModel::from_urdf_str(PANDA, None, Some("panda_grasptarget"))
        .expect("Panda URDF")
        .with_tool_offset_mm(Vector3::new(0.0, 0.0, 20.0))
}

/// A bent, well-conditioned configuration inside both arms' limits.
const BENT: [f64; 7] = [0.3, 0.6, -0.2, -1.4, 0.4, 1.2, -0.5];

fn chain_of(arm: ArmKind) -> Chain {
    match arm {
        ArmKind::Iiwa => iiwa(),
        ArmKind::Panda => panda(),
    }
}

/// The status message of `arm`, as its driver publishes it.
fn status_bytes(arm: ArmKind, utime: i64, q: &[f64], qd: &[f64], tau_ext: &[f64]) -> Vec<u8> {
    match arm {
        ArmKind::Iiwa => IiwaStatus {
            utime,
            joint_position_measured: q.to_vec(),
            joint_velocity_estimated: qd.to_vec(),
            joint_position_commanded: q.to_vec(),
            joint_position_ipo: q.to_vec(),
            joint_torque_measured: vec![0.0; q.len()],
            joint_torque_commanded: vec![0.0; q.len()],
            joint_torque_external: tau_ext.to_vec(),
        }
        .encode(),
        ArmKind::Panda => PandaStatus {
            utime,
            joint_position: q.to_vec(),
            joint_velocity: qd.to_vec(),
            joint_position_desired: q.to_vec(),
            joint_velocity_desired: vec![0.0; q.len()],
            joint_acceleration_desired: vec![0.0; q.len()],
            joint_torque: vec![0.0; q.len()],
            joint_torque_desired: vec![0.0; q.len()],
            joint_torque_external: tau_ext.to_vec(),
            control_mode: 4,
            ..PandaStatus::default()
        }
        .encode(),
    }
}

/// The torques of a command the driver published.
fn torques(arm: ArmKind, bytes: &[u8]) -> Vec<f64> {
    match arm {
        ArmKind::Iiwa => {
            IiwaCommand::decode(bytes)
                .expect("iiwa command")
                .joint_torque
        }
        ArmKind::Panda => {
            PandaCommand::decode(bytes)
                .expect("Panda command")
                .joint_torque
        }
    }
}

fn command_to(
    reference_mm: Vector3<f64>,
    k_n_per_mm: f64,
    nominal_n: [f64; 3],
) -> ComplianceCommand {
    ComplianceCommand {
        sequence: 1,
        reference: Pose::at([reference_mm.x, reference_mm.y, reference_mm.z]),
        frame: ComplianceFrame::Base,
        stiffness_n_per_mm: [k_n_per_mm; 3],
        rotational_stiffness_n_mm_per_rad: [5.0e4; 3],
        nominal_force_n: nominal_n,
        ..ComplianceCommand::default()
    }
}

#[test]
fn the_law_on_a_point_mass_is_critically_damped_along_each_frame_axis() {
    // m ẍ = F(x, ẋ) with the law's F: along each axis of the compliance
    // frame e(t) = e₀ (1 + ωt) e^(−ωt), ω = √(k/m), about x_ref + fⁿ/k.
    let gains = ArmGains::default();
    let m = gains.effective_mass_kg;
    let frame = Rotation3::from_axis_angle(&Vector3::z_axis(), 0.7);
    let k = [400.0, 1500.0, 100.0];
    let f_n = [0.0, 3.0, -2.0];
    let s = Setpoint {
        reference_m: Vector3::new(0.5, 0.1, 0.3),
        orientation: UnitQuaternion::identity(),
        frame,
        stiffness_n_per_m: k,
        rotational_stiffness_nm_per_rad: [0.0; 3],
        nominal_force_n: f_n,
    };
    let rest = s.reference_m + frame * Vector3::new(f_n[0] / k[0], f_n[1] / k[1], f_n[2] / k[2]);
    let e0_frame = Vector3::new(0.02, -0.01, 0.015);
    let mut x = rest + frame * e0_frame;
    let mut v = Vector3::zeros();
    let dt = 1e-5;
    let mut worst: f64 = 0.0;
    for step in 1..=60_000 {
        let kin = ToolKinematics {
            pose_m: Isometry3::from_parts(Translation3::from(x), UnitQuaternion::identity()),
            jacobian: DMatrix::zeros(6, 1),
        };
        let twist = Vector6::new(v.x, v.y, v.z, 0.0, 0.0, 0.0);
        let f = cartesian_wrench(&kin, &twist, &s, &gains)
            .fixed_rows::<3>(0)
            .into_owned();
        v += f / m * dt;
        x += v * dt;
        if step % 1000 == 0 {
            let t = step as f64 * dt;
            let e = frame.inverse() * (x - rest);
            for axis in 0..3 {
                let w = (k[axis] / m).sqrt();
                let closed = e0_frame[axis] * (1.0 + w * t) * (-w * t).exp();
                worst = worst.max((e[axis] - closed).abs() / e0_frame[axis].abs());
            }
        }
    }
    // Semi-implicit Euler at dt = 10 µs is within 1e-3 of the closed form.
    assert!(
        worst < 1e-3,
        "largest deviation from the closed form: {worst}"
    );
}

/// A simulated arm: joint inertia M = Jᵀ diag(m, m, m, I, I, I) J + r·1
/// (the tool's mass carried by the Jacobian, and rotors), gravity
/// compensated, integrated at 1 kHz from the driver's own commands.
fn simulate(
    arm: ArmKind,
    command: &ComplianceCommand,
    seconds: f64,
) -> (Chain, Vec<f64>, ArmDriver) {
    let chain = chain_of(arm);
    let gains = ArmGains::default();
    let mut driver = ArmDriver::new(arm, chain.clone(), ArmConfig::default());
    let mut q = BENT.to_vec();
    let mut qd = vec![0.0; 7];
    let dt = 1e-3;
    let lambda = DMatrix::from_diagonal(&DVector::from_vec(vec![
        gains.effective_mass_kg,
        gains.effective_mass_kg,
        gains.effective_mass_kg,
        gains.effective_inertia_kg_m2,
        gains.effective_inertia_kg_m2,
        gains.effective_inertia_kg_m2,
    ]));
    for step in 0..(seconds / dt) as i64 {
        driver.receive(
            arm.status_channel(),
            &status_bytes(arm, step * 1000, &q, &qd, &[0.0; 7]),
        );
        // The executor's command every cycle, its sequence advancing.
        let c = ComplianceCommand {
            sequence: step + 1,
            ..*command
        };
        driver.receive(channels::COMPLIANCE_COMMAND, &c.encode());
        driver.step(step * 1000, dt);
        let out = driver.outgoing();
        assert_eq!(out.len(), 1, "one command per fresh status");
        let tau = DVector::from_vec(torques(arm, &out[0].1));
        let j = ToolKinematics::at(&chain, &q).jacobian;
        let m = j.transpose() * &lambda * &j + DMatrix::identity(7, 7) * 0.05;
        let qdd = m.lu().solve(&tau).expect("invertible inertia");
        for i in 0..7 {
            qd[i] += qdd[i] * dt;
            q[i] += qd[i] * dt;
        }
    }
    (chain, q, driver)
}

#[test]
fn an_arm_settles_at_the_reference_shifted_by_the_nominal_force_over_stiffness() {
    // Pressing against nothing, f = K (x_ref − x) + fⁿ = 0 at rest: the tool
    // settles at x_ref + K⁻¹ fⁿ, orientation and posture held.
    for arm in [ArmKind::Iiwa, ArmKind::Panda] {
        let chain = chain_of(arm);
        let start = chain.tool_pose_mm(&BENT);
        let reference = start.translation.vector + Vector3::new(20.0, -10.0, 30.0);
        let k = 0.5; // N/mm
        let f_n = [0.0, 1.0, -2.0];
        let (chain, q, driver) = simulate(arm, &command_to(reference, k, f_n), 4.0);
        let end = chain.tool_pose_mm(&q);
        let expected = reference + Vector3::from(f_n) / k;
        let miss = (end.translation.vector - expected).norm();
        let turn = (end.rotation * start.rotation.inverse())
            .angle()
            .to_degrees();
        assert!(miss < 0.5, "{arm}: settled {miss:.3} mm from x_ref + fⁿ/k");
        assert!(turn < 0.5, "{arm}: orientation drifted {turn:.3}°");
        assert!(driver.fault().is_none(), "{arm}: {:?}", driver.fault());
    }
}

#[test]
fn the_wrench_estimate_recovers_a_wrench_put_in_through_the_jacobian() {
    // A wrench F_env applied to the tool gives τ = Jᵀ F_env in Drake's
    // convention: the iiwa reports that, the Panda its negative. Either
    // way the tool's wrench on its surroundings is −F_env.
    let applied = Vector6::new(3.0, -12.5, 40.0, 0.8, -0.3, 0.15); // N, N·m
    for arm in [ArmKind::Iiwa, ArmKind::Panda] {
        let chain = chain_of(arm);
        let kin = ToolKinematics::at(&chain, &BENT);
        let tau = kin.jacobian.transpose() * DVector::from_column_slice(applied.as_slice());
        let reported: Vec<f64> = match arm {
            ArmKind::Iiwa => tau.iter().copied().collect(),
            ArmKind::Panda => tau.iter().map(|t| -t).collect(),
        };
        let w = tool_wrench(arm, &kin, &reported);
        for i in 0..3 {
            assert!(
                (w.force_n[i] + applied[i]).abs() < 1e-6,
                "{arm} force {i}: {w:?}"
            );
            assert!(
                (w.torque_n_mm[i] + applied[i + 3] * 1e3).abs() < 1e-3,
                "{arm} torque {i}: {w:?}"
            );
        }
    }
}

#[test]
fn no_command_comes_from_a_stale_status() {
    let arm = ArmKind::Iiwa;
    let config = ArmConfig {
        stale_after_cycles: 3,
        ..ArmConfig::default()
    };
    let mut driver = ArmDriver::new(arm, iiwa(), config);
    let still = [0.0; 7];
    // Before any status: nothing to publish, no state.
    driver.step(0, 1e-3);
    assert!(driver.outgoing().is_empty() && !driver.has_state());
    driver.receive(
        arm.status_channel(),
        &status_bytes(arm, 5000, &BENT, &still, &still),
    );
    let first = driver.step(0, 1e-3);
    assert_eq!((driver.outgoing().len(), first.sequence), (1, 1));
    // No new status: no command, the same sequence.
    assert_eq!(driver.step(0, 1e-3).sequence, 1);
    assert!(driver.outgoing().is_empty());
    // The same utime again, and an older one: both stale.
    for utime in [5000, 4000] {
        driver.receive(
            arm.status_channel(),
            &status_bytes(arm, utime, &BENT, &still, &still),
        );
        assert_eq!(driver.step(0, 1e-3).sequence, 1);
        assert!(driver.outgoing().is_empty());
    }
    assert_eq!(driver.stale_statuses, 2);
    // Three cycles without a fresh status are tolerated, the fourth is not.
    assert!(driver.fault().is_none());
    driver.step(0, 1e-3);
    assert!(matches!(
        driver.fault(),
        Some(ArmFault::StaleStatus {
            cycles: 4,
            last_utime: Some(5000)
        })
    ));
    // Once faulted, the state's sequence stays stuck (the executor's
    // watchdog stops the run) even when statuses resume.
    driver.receive(
        arm.status_channel(),
        &status_bytes(arm, 6000, &BENT, &still, &still),
    );
    assert_eq!(driver.step(0, 1e-3).sequence, 1);
}

#[test]
fn torques_are_clamped_to_the_urdf_efforts_and_speed_limits() {
    let chain = panda();
    // 87 N·m on joints 1–4, 12 N·m on 5–7 (the URDF's <limit effort>).
    let huge = DVector::from_vec(vec![500.0, -500.0, 50.0, -50.0, 30.0, -30.0, 5.0]);
    let clamped = clamp(&chain, &[0.0; 7], &huge);
    assert_eq!(clamped, vec![87.0, -87.0, 50.0, -50.0, 12.0, -12.0, 5.0]);
    // Near its 2.175 rad/s limit a joint gets no torque that speeds it up,
    // but keeps the torque that slows it down.
    let v = SPEED_MARGIN * 2.175 + 0.01;
    let qd = [v, -v, v, 0.0, 0.0, 0.0, 0.0];
    let t = DVector::from_vec(vec![1.0, -1.0, -1.0, 1.0, 0.0, 0.0, 0.0]);
    assert_eq!(
        clamp(&chain, &qd, &t),
        vec![0.0, 0.0, -1.0, 1.0, 0.0, 0.0, 0.0]
    );
}

#[test]
fn over_joint_speed_faults_and_brakes() {
    let arm = ArmKind::Panda;
    let mut driver = ArmDriver::new(arm, panda(), ArmConfig::default());
    let qd = [0.0, 0.0, 0.0, -2.2, 0.0, 0.0, 0.0]; // joint 4 over 2.175 rad/s
    driver.receive(
        arm.status_channel(),
        &status_bytes(arm, 1, &BENT, &qd, &[0.0; 7]),
    );
    driver.step(0, 1e-3);
    let Some(ArmFault::OverJointSpeed { joint, .. }) = driver.fault() else {
        panic!("expected over joint speed, got {:?}", driver.fault());
    };
    assert_eq!(joint, "panda_joint4");
    let out = driver.outgoing();
    let tau = torques(arm, &out[0].1);
    let brake = ArmGains::default().brake_damping_nm_s_per_rad * 2.2;
    assert_eq!(tau, vec![0.0, 0.0, 0.0, brake, 0.0, 0.0, 0.0]);
}

#[test]
fn commands_have_each_drivers_form() {
    let still = [0.0; 7];
    let mut iiwa_driver = ArmDriver::new(ArmKind::Iiwa, iiwa(), ArmConfig::default());
    iiwa_driver.receive(
        "IIWA_STATUS",
        &status_bytes(ArmKind::Iiwa, 777, &BENT, &still, &still),
    );
    iiwa_driver.step(0, 1e-3);
    let out = iiwa_driver.outgoing();
    assert_eq!(out[0].0, "IIWA_COMMAND");
    let c = IiwaCommand::decode(&out[0].1).expect("iiwa command");
    // Torque-only: no positions; the status's time.
    assert_eq!(
        (c.joint_position.len(), c.joint_torque.len(), c.utime),
        (0, 7, 777)
    );

    let mut panda_driver = ArmDriver::new(ArmKind::Panda, panda(), ArmConfig::default());
    panda_driver.receive(
        "PANDA_STATUS",
        &status_bytes(ArmKind::Panda, 777, &BENT, &still, &still),
    );
    panda_driver.step(0, 1e-3);
    let out = panda_driver.outgoing();
    assert_eq!(out[0].0, "PANDA_COMMAND");
    let c = PandaCommand::decode(&out[0].1).expect("Panda command");
    assert_eq!((c.joint_position.len(), c.joint_velocity.len()), (0, 0));
    assert_eq!((c.joint_torque.len(), c.control_mode_expected), (7, 4));
    // Wall-clock utime: drake-franka-driver rejects one 0.1 s off.
    assert!((c.utime - utime_now()).abs() < 100_000, "utime {}", c.utime);
}

#[test]
fn the_state_is_forward_kinematics_of_the_status() {
    let arm = ArmKind::Iiwa;
    let chain = iiwa();
    let mut driver = ArmDriver::new(arm, chain.clone(), ArmConfig::default());
    driver.receive(
        arm.status_channel(),
        &status_bytes(arm, 42, &BENT, &[0.0; 7], &[0.0; 7]),
    );
    let state = driver.step(0, 1e-3);
    let fk = chain.tool_pose_mm(&BENT);
    let p = Vector3::from(state.pose.position_mm);
    assert!((p - fk.translation.vector).norm() < 1e-9);
    let [w, x, y, z] = state.pose.orientation_wxyz;
    let r = UnitQuaternion::from_quaternion(nalgebra::Quaternion::new(w, x, y, z));
    assert!(r.angle_to(&fk.rotation) < 1e-9);
    assert_eq!(state.time_us, 42);
}
