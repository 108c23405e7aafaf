//! The driver of one arm: a [`Robot`] whose state comes from the arm's
//! status (tool pose by forward kinematics through the URDF chain, wrench
//! from the external joint torques) and whose steps publish the arm's
//! torque command (the `comply` law, [`super::law`], within the URDF's
//! limits).
//!
//! Freshness: a status counts only if its `utime` is above every earlier
//! one, and each fresh status is used for at most one command; a step
//! without a fresh status commands nothing and repeats the last state's
//! sequence (so the executor's watchdog sees it stale). After
//! `stale_after_cycles` steps without one, or a joint over its velocity
//! limit, the driver faults: it stops reporting fresh states (the executor
//! stops safely), and brakes the joints (τ = −d q̇) as long as fresh
//! statuses come.

use nalgebra::{DVector, UnitQuaternion};
use phd_kinematics::Chain;

use super::kinematics::ToolKinematics;
use super::law::{joint_torque, ArmGains, Setpoint};
use super::limits::{check_speed, clamp, ArmFault};
use super::vendor::{ArmKind, JointStatus};
use super::wrench::tool_wrench;
use crate::messages::{channels, ComplianceCommand, Message, Pose, RobotState};
use crate::node::utime_now;
use crate::robot::{CommandGate, Robot};

/// How a driver is set up.
#[derive(Debug, Clone)]
pub struct ArmConfig {
    pub gains: ArmGains,
    /// Steps without a fresh status before the driver faults.
    pub stale_after_cycles: u64,
    /// Steps allowed before the first status.
    pub startup_cycles: u64,
    /// A lease whose executor is silent this long lapses (the arm then
    /// holds where it is with no force), µs.
    pub command_timeout_us: i64,
    /// Gripper opening reported while open, mm (the arms drive no gripper:
    /// the state echoes the commanded one).
    pub gripper_open_mm: f64,
}

impl Default for ArmConfig {
    fn default() -> Self {
        ArmConfig {
            gains: ArmGains::default(),
            stale_after_cycles: 20,
            startup_cycles: 5000,
            command_timeout_us: 100_000,
            gripper_open_mm: 30.0,
        }
    }
}

/// What the driver latched from the arm's first status.
#[derive(Debug, Clone)]
struct Start {
    orientation: UnitQuaternion<f64>,
    posture_rad: Vec<f64>,
}

/// One arm behind its Drake driver.
#[derive(Debug)]
pub struct ArmDriver {
    arm: ArmKind,
    chain: Chain,
    config: ArmConfig,
    /// A fresh status not yet used for a command.
    pending: Option<JointStatus>,
    newest_utime: Option<i64>,
    start: Option<Start>,
    gate: CommandGate,
    /// Where the arm holds without a command (latched when it loses one).
    hold: Option<Setpoint>,
    state: Option<RobotState>,
    sequence: i64,
    cycles_without_status: u64,
    fault: Option<ArmFault>,
    outbox: Vec<(&'static str, Vec<u8>)>,
    /// Messages that did not decode, and statuses not newer than the newest.
    pub ignored: u32,
    pub stale_statuses: u32,
    /// Commands published.
    pub commands: u64,
}

impl ArmDriver {
    /// The driver of `arm` for the chain from the URDF (with the script's
    /// tool offset set).
    pub fn new(arm: ArmKind, chain: Chain, config: ArmConfig) -> Self {
        ArmDriver {
            gate: CommandGate::new(config.command_timeout_us),
            arm,
            chain,
            config,
            pending: None,
            newest_utime: None,
            start: None,
            hold: None,
            state: None,
            sequence: 0,
            cycles_without_status: 0,
            fault: None,
            outbox: Vec::new(),
            ignored: 0,
            stale_statuses: 0,
            commands: 0,
        }
    }

    /// The driver for the chain `base`..`tip` of a URDF's text, with the
    /// script's tool point (flange frame, mm).
    pub fn from_urdf(
        arm: ArmKind,
        urdf: &str,
        base: Option<&str>,
        tip: Option<&str>,
        tool_offset_mm: nalgebra::Vector3<f64>,
        config: ArmConfig,
    ) -> Result<Self, phd_kinematics::ModelError> {
        let chain = phd_kinematics::RobotModel::from_urdf_str(urdf, base, tip)?
            .with_tool_offset_mm(tool_offset_mm);
        Ok(ArmDriver::new(arm, chain, config))
    }

    pub fn arm(&self) -> ArmKind {
        self.arm
    }

    /// Why the driver stopped commanding the arm, if it did.
    pub fn fault(&self) -> Option<&ArmFault> {
        self.fault.as_ref()
    }

    /// True when a status has arrived that no command has answered yet.
    pub fn has_fresh_status(&self) -> bool {
        self.pending.is_some()
    }

    /// The utime of the unanswered status, else of the newest one.
    pub fn fresh_utime(&self) -> Option<i64> {
        self.pending.as_ref().map(|s| s.utime).or(self.newest_utime)
    }

    /// The arm has gone quiet (a lock-step peer's timeout): a fault.
    pub fn expire(&mut self) {
        self.fault.get_or_insert(ArmFault::StaleStatus {
            cycles: self.cycles_without_status,
            last_utime: self.newest_utime,
        });
    }

    fn take_status(&mut self, data: &[u8]) {
        let Ok(status) = self.arm.decode_status(data) else {
            self.ignored += 1;
            return;
        };
        if self.newest_utime.is_some_and(|t| status.utime <= t) {
            self.stale_statuses += 1;
            return;
        }
        self.newest_utime = Some(status.utime);
        self.pending = Some(status);
    }

    /// Commands go through the gate (one executor at a time, its
    /// sequence advancing), as for every robot.
    fn take_command(&mut self, data: &[u8]) {
        match ComplianceCommand::decode(data) {
            Ok(c) => {
                self.gate.offer(c);
            }
            Err(_) => self.ignored += 1,
        }
    }

    /// The law's torque for a fresh status, within the limits (or the
    /// brake once faulted).
    fn torque_for(&mut self, status: &JointStatus, kin: &ToolKinematics) -> Vec<f64> {
        let q = &status.position_rad;
        let qd = &status.velocity_rad_s;
        if self.fault.is_none() {
            self.fault = check_speed(&self.chain, qd);
        }
        let gains = self.config.gains;
        if self.fault.is_some() {
            let brake = DVector::from_iterator(
                qd.len(),
                qd.iter().map(|v| -gains.brake_damping_nm_s_per_rad * v),
            );
            return clamp(&self.chain, &vec![0.0; qd.len()], &brake);
        }
        let start = self.start.get_or_insert_with(|| Start {
            orientation: kin.pose_m.rotation,
            posture_rad: q.clone(),
        });
        let setpoint = match self.gate.command() {
            Some(c) => {
                self.hold = None;
                Setpoint::of_command(c, start.orientation)
            }
            None => *self.hold.get_or_insert_with(|| Setpoint::hold(kin, &gains)),
        };
        let tau = joint_torque(kin, q, qd, &start.posture_rad, &setpoint, &gains);
        clamp(&self.chain, qd, &tau)
    }

    fn state_of(&self, status: &JointStatus, kin: &ToolKinematics) -> RobotState {
        let p = kin.pose_m.translation.vector * 1e3;
        let r = kin.pose_m.rotation;
        let closed = self.gate.command().is_some_and(|c| c.gripper_closed);
        RobotState {
            time_us: status.utime,
            sequence: self.sequence,
            pose: Pose {
                position_mm: [p.x, p.y, p.z],
                orientation_wxyz: [r.w, r.i, r.j, r.k],
            },
            wrench: tool_wrench(self.arm, kin, &status.external_torque_nm),
            gripper_opening_mm: if closed {
                0.0
            } else {
                self.config.gripper_open_mm
            },
            gripper_closed: closed,
            controller_id: self.gate.controller_id(),
        }
    }

    /// Uses a fresh status: the next state and one command.
    fn answer(&mut self, status: JointStatus) {
        let n = self.chain.dof();
        let lengths = [
            status.position_rad.len(),
            status.velocity_rad_s.len(),
            status.external_torque_nm.len(),
        ];
        if let Some(&found) = lengths.iter().find(|&&l| l != n) {
            self.fault
                .get_or_insert(ArmFault::WrongJointCount { expected: n, found });
            return;
        }
        let kin = ToolKinematics::at(&self.chain, &status.position_rad);
        let torque = self.torque_for(&status, &kin);
        if self.fault.is_none() {
            self.sequence += 1;
        }
        self.state = Some(self.state_of(&status, &kin));
        let bytes = self.arm.command_bytes(status.utime, utime_now(), torque);
        self.outbox.push((self.arm.command_channel(), bytes));
        self.commands += 1;
    }
}

impl Robot for ArmDriver {
    fn receive(&mut self, channel: &str, data: &[u8]) {
        if channel == self.arm.status_channel() {
            self.take_status(data);
        } else if channel == channels::COMPLIANCE_COMMAND {
            self.take_command(data);
        }
    }

    fn step(&mut self, time_us: i64, _dt_s: f64) -> RobotState {
        self.gate.tick(time_us);
        match self.pending.take() {
            Some(status) => {
                self.cycles_without_status = 0;
                self.answer(status);
            }
            None => {
                self.cycles_without_status += 1;
                let limit = match self.newest_utime {
                    Some(_) => self.config.stale_after_cycles,
                    None => self.config.startup_cycles,
                };
                if self.cycles_without_status > limit {
                    self.fault.get_or_insert(ArmFault::StaleStatus {
                        cycles: self.cycles_without_status,
                        last_utime: self.newest_utime,
                    });
                }
            }
        }
        self.state.unwrap_or_default()
    }

    fn ignored(&self) -> u32 {
        self.ignored
    }

    fn controller(&self) -> Option<i64> {
        self.gate.last_controller()
    }

    fn inputs(&self) -> Vec<&'static str> {
        vec![self.arm.status_channel()]
    }

    fn outgoing(&mut self) -> Vec<(&'static str, Vec<u8>)> {
        std::mem::take(&mut self.outbox)
    }

    fn has_state(&self) -> bool {
        self.state.is_some()
    }
}
