//! The simulated robot: phd-sim's quasi-static compliant robot (thesis
//! App. IV, f = K (x_ref − x) with Coulomb friction against the workpiece)
//! driven by compliance commands, against a world whose workpiece is placed
//! with a random misalignment. Like the executor it does no I/O: `receive`
//! takes command bytes, `step` returns the state to publish.

use nalgebra::{Matrix3, Rotation3, Vector3};
use phd_demo::Misalignment;
use phd_sim::{Compliance, CompliantRobot, World};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

use phd_runtime::executor::command::rotation_of;
use phd_runtime::messages::{channels, ComplianceCommand, Message, Pose, RobotState, Wrench};
use phd_runtime::robot::{CommandGate, Robot};

/// How the simulated robot is set up.
#[derive(Debug, Clone)]
pub struct SimRobotConfig {
    /// Seeds the misalignment (uniform in ± the world's ranges).
    pub seed: u64,
    /// Use this misalignment instead of a random one.
    pub misalignment: Option<Misalignment>,
    /// Where the world's origin lies in the robot base frame: the example
    /// tasks are written in the RV-M1 base frame, the worlds in their own.
    pub world_origin_mm: [f64; 3],
    /// The world's rotation about the base z axis, degrees (applied before
    /// `world_origin_mm`): x_base = Rz · x_world + origin.
    pub world_yaw_deg: f64,
    /// Start of the tool point, base frame; default: the world's task start.
    pub start_mm: Option<[f64; 3]>,
    /// The arm's speed limit: quasi-static settling jumps when a contact
    /// releases, a real arm does not; the reported position follows the
    /// settled one at most this fast.
    pub max_speed_mm_s: f64,
    /// Stiffness held before the first command, N/mm.
    pub idle_stiffness_n_per_mm: f64,
    pub gripper_open_mm: f64,
    pub gripper_speed_mm_s: f64,
    /// Commands silent for longer than this drop the robot to a
    /// zero-force hold where it is (and free it for another executor).
    pub command_timeout_s: f64,
}

impl Default for SimRobotConfig {
    fn default() -> Self {
        SimRobotConfig {
            seed: 0,
            misalignment: None,
            world_origin_mm: [0.0; 3],
            world_yaw_deg: 0.0,
            start_mm: None,
            max_speed_mm_s: 100.0,
            idle_stiffness_n_per_mm: 2.0,
            gripper_open_mm: 30.0,
            gripper_speed_mm_s: 100.0,
            command_timeout_s: 0.1,
        }
    }
}

/// The simulated robot.
#[derive(Debug)]
pub struct SimRobot {
    robot: CompliantRobot,
    origin_mm: Vector3<f64>,
    /// Base from world rotation.
    yaw: Matrix3<f64>,
    misalignment: Misalignment,
    config: SimRobotConfig,
    gate: CommandGate,
    /// The gripper as last commanded: a hold keeps it.
    grip_closed: bool,
    /// Reported tool point, world frame (rate-limited settled position).
    reported_mm: Vector3<f64>,
    sequence: i64,
    gripper_opening_mm: f64,
    /// Commands that could not be decoded.
    pub ignored: u32,
}

impl SimRobot {
    pub fn new(world: &World, config: SimRobotConfig) -> Self {
        let misalignment = config.misalignment.unwrap_or_else(|| {
            let mut rng = ChaCha8Rng::seed_from_u64(config.seed);
            let range = world.spec.workpiece.misalignment;
            let mut symmetric = |r: f64| {
                if r > 0.0 {
                    rng.random_range(-r..=r)
                } else {
                    0.0
                }
            };
            Misalignment {
                translation_mm: range.translation_mm.map(&mut symmetric),
                rotation_deg: range.rotation_deg.map(&mut symmetric),
            }
        });
        let origin_mm = Vector3::from(config.world_origin_mm);
        let yaw =
            *Rotation3::from_axis_angle(&Vector3::z_axis(), config.world_yaw_deg.to_radians())
                .matrix();
        let start_world = match config.start_mm {
            Some(p) => yaw.transpose() * (Vector3::from(p) - origin_mm),
            None => Vector3::from(world.spec.task.start),
        };
        let robot = CompliantRobot::new(world.scene(&misalignment), start_world);
        SimRobot {
            robot,
            origin_mm,
            yaw,
            misalignment,
            gate: CommandGate::new((config.command_timeout_s * 1e6) as i64),
            grip_closed: false,
            reported_mm: start_world,
            sequence: 0,
            gripper_opening_mm: config.gripper_open_mm,
            config,
            ignored: 0,
        }
    }

    /// The workpiece misalignment this robot's world was placed with.
    pub fn misalignment(&self) -> Misalignment {
        self.misalignment
    }

    /// Tool point, base frame.
    pub fn position_mm(&self) -> Vector3<f64> {
        self.yaw * self.reported_mm + self.origin_mm
    }

    /// The robot's half of the control handshake.
    pub fn gate(&self) -> &CommandGate {
        &self.gate
    }

    /// A base-frame point in the world frame.
    pub fn to_world(&self, base_mm: Vector3<f64>) -> Vector3<f64> {
        self.yaw.transpose() * (base_mm - self.origin_mm)
    }
}

impl Robot for SimRobot {
    /// Compliance commands are decoded and offered to the gate (one
    /// executor at a time, its sequence advancing), undecodable ones
    /// counted.
    fn receive(&mut self, channel: &str, data: &[u8]) {
        if channel != channels::COMPLIANCE_COMMAND {
            return;
        }
        match ComplianceCommand::decode(data) {
            Ok(c) => {
                self.gate.offer(c);
            }
            Err(_) => self.ignored += 1,
        }
    }

    fn ignored(&self) -> u32 {
        self.ignored
    }

    fn controller(&self) -> Option<i64> {
        self.gate.last_controller()
    }

    /// Steps the robot `dt_s` on the latest command and returns its state;
    /// without one (none yet, released, timed out) it holds where it is
    /// with no force.
    fn step(&mut self, time_us: i64, dt_s: f64) -> RobotState {
        self.gate.tick(time_us);
        let (reference_world, compliance, close) = match self.gate.command() {
            Some(c) => {
                let r = rotation_of(&c.frame_pose);
                let frame: Matrix3<f64> = self.yaw.transpose() * r.matrix();
                let k = c.stiffness_n_per_mm.map(|k| k.max(1e-6));
                // The robot's law is f = K (x_ref − x) + fⁿ (compliance_command_t):
                // for a pure spring that is a reference shifted by K⁻¹ fⁿ.
                let shift = frame
                    * Vector3::new(
                        c.nominal_force_n[0] / k[0],
                        c.nominal_force_n[1] / k[1],
                        c.nominal_force_n[2] / k[2],
                    );
                let reference = self.to_world(Vector3::from(c.reference.position_mm)) + shift;
                let compliance = Compliance {
                    stiffness_n_per_mm: k,
                    frame,
                };
                (reference, compliance, c.gripper_closed)
            }
            None => (
                self.robot.position_mm(),
                Compliance {
                    stiffness_n_per_mm: [self.config.idle_stiffness_n_per_mm; 3],
                    frame: Matrix3::identity(),
                },
                self.grip_closed,
            ),
        };
        self.grip_closed = close;
        let state = self.robot.step(reference_world, &compliance);
        let max_step = self.config.max_speed_mm_s * dt_s;
        let gap = state.position_mm - self.reported_mm;
        self.reported_mm += if gap.norm() > max_step {
            gap * (max_step / gap.norm())
        } else {
            gap
        };
        let target = if close {
            0.0
        } else {
            self.config.gripper_open_mm
        };
        let g_step = self.config.gripper_speed_mm_s * dt_s;
        self.gripper_opening_mm += (target - self.gripper_opening_mm).clamp(-g_step, g_step);
        self.sequence += 1;
        let p = self.position_mm();
        let f = self.yaw * state.force_n;
        RobotState {
            time_us,
            sequence: self.sequence,
            pose: Pose::at([p.x, p.y, p.z]),
            // A gravity-compensated force sensor: the contact force only.
            wrench: Wrench {
                force_n: [f.x, f.y, f.z],
                torque_n_mm: [0.0; 3],
            },
            gripper_opening_mm: self.gripper_opening_mm,
            gripper_closed: close && self.gripper_opening_mm <= 1e-9,
            controller_id: self.gate.controller_id(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use phd_runtime::messages::ComplianceFrame;

    /// Resting on the top of the obstacles3d block (z = 130, r = 10) with
    /// the reference at the contact point, the robot's law f = K (x_ref −
    /// x) + fⁿ leaves exactly fⁿ: the contact force is the nominal force.
    #[test]
    fn the_nominal_force_is_what_the_robot_presses_with() {
        let world = phd_sim::worlds::builtin("obstacles3d").expect("built-in world");
        // Origins that put the base point (0, 0, 140) over the block's
        // centre (210, −10, 140) in the world: origin = −Rz · (210, −10, 0).
        for (yaw, origin) in [(0.0, [-210.0, 10.0, 0.0]), (90.0, [-10.0, -210.0, 0.0])] {
            let mut robot = SimRobot::new(
                &world,
                SimRobotConfig {
                    start_mm: Some([0.0, 0.0, 140.0]),
                    world_origin_mm: origin,
                    world_yaw_deg: yaw,
                    ..SimRobotConfig::default()
                },
            );
            let over = robot.to_world(Vector3::new(0.0, 0.0, 140.0));
            assert!((over - Vector3::new(210.0, -10.0, 140.0)).norm() < 1e-9);
            let command = ComplianceCommand {
                sequence: 1,
                reference: Pose::at([0.0, 0.0, 140.0]),
                frame: ComplianceFrame::Base,
                stiffness_n_per_mm: [0.5, 0.5, 0.8],
                nominal_force_n: [0.0, 0.0, -6.0],
                ..ComplianceCommand::default()
            };
            robot.receive(channels::COMPLIANCE_COMMAND, &command.encode());
            let mut state = robot.step(1000, 0.001);
            for k in 2..50 {
                state = robot.step(k * 1000, 0.001);
            }
            let f = Vector3::from(state.wrench.force_n);
            assert!(
                (f - Vector3::new(0.0, 0.0, -6.0)).norm() < 1e-6,
                "yaw {yaw}: {f}"
            );
            assert!((state.pose.position_mm[2] - 140.0).abs() < 1e-6);
            assert_eq!(state.sequence, 49);
        }
    }
}
