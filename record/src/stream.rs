//! The arm's LCM streams, one message at a time, into tool samples: the
//! pose by forward kinematics of the URDF chain, the wrench from the
//! external joint torques (F = sign · (Jᵀ)⁺ τ_ext, runtime's arm module),
//! the gripper state from the newest `lcmt_schunk_wsg_status`; or the
//! force from a wrench channel (a force/torque sensor's `phd.wrench_t`, or
//! `phd.demo_sample_t`), the newest message before each status; the
//! demonstrations marked by the gripper or a marker channel. Time is the
//! arm's own clock (the status `utime`), never the receive time, so a log
//! and a live stream of the same arm give the same samples.

use phd_kinematics::Chain;
use phd_runtime::arm::kinematics::ToolKinematics;
use phd_runtime::arm::lcmt::SchunkWsgStatus;
use phd_runtime::arm::wrench::tool_wrench;
use phd_runtime::arm::ArmKind;
use phd_runtime::messages::{fingerprint_of, DemoSample, Message, Wrench};

use crate::error::{RecordCode, RecordError};

/// Drake's channel of the WSG gripper's status.
pub const GRIPPER_CHANNEL: &str = "SCHUNK_WSG_STATUS";

/// One status of the arm, as a tool sample in the robot's base frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ArmSample {
    /// The arm's clock, µs.
    pub utime: i64,
    /// Tool point, base frame, mm.
    pub position_mm: [f64; 3],
    /// The force the tool exerts on its surroundings, base frame, N.
    pub force_n: [f64; 3],
    pub grip_closed: bool,
    /// Within a demonstration: the gripper closed, or, with a marker
    /// channel, between a start and a stop message.
    pub teaching: bool,
}

/// What the stream reader needs to know.
#[derive(Debug, Clone)]
pub struct StreamConfig {
    pub arm: ArmKind,
    /// The gripper reads closed when its fingers press with at least this
    /// force, N: a held part, whatever its width.
    pub grip_force_n: f64,
    /// Take the force from this channel's newest message (base frame, N)
    /// instead of estimating it from the joint torques.
    pub wrench_channel: Option<String>,
    /// Each message on this channel (any type) starts a demonstration or,
    /// the next, stops it, instead of the gripper's closing and opening.
    pub marker_channel: Option<String>,
}

/// A status whose newest wrench message is older than this (by the arm's
/// clock, from the status it followed) is a gap in the wrench stream, µs.
pub const MAX_WRENCH_AGE_US: i64 = 50_000;

/// Turns the arm's messages into samples as they arrive.
#[derive(Debug)]
pub struct StreamReader {
    config: StreamConfig,
    chain: Chain,
    grip_closed: bool,
    saw_gripper: bool,
    /// Between a start and a stop message of the marker channel.
    marked: bool,
    first_utime: Option<i64>,
    /// The newest wrench message's force, and the arm's clock of the last
    /// status before it arrived (`i64::MIN` before any status).
    wrench: Option<([f64; 3], i64)>,
    last_status_utime: i64,
    samples: Vec<ArmSample>,
}

impl StreamReader {
    pub fn new(config: StreamConfig, chain: Chain) -> Self {
        StreamReader {
            config,
            chain,
            grip_closed: false,
            saw_gripper: false,
            marked: false,
            first_utime: None,
            wrench: None,
            last_status_utime: i64::MIN,
            samples: Vec::new(),
        }
    }

    pub fn arm(&self) -> ArmKind {
        self.config.arm
    }

    pub fn chain(&self) -> &Chain {
        &self.chain
    }

    pub fn samples(&self) -> &[ArmSample] {
        &self.samples
    }

    /// The channel the force is taken from, if not the joint torques.
    pub fn wrench_channel(&self) -> Option<&str> {
        self.config.wrench_channel.as_deref()
    }

    /// Whether the recording holds events that split it (a gripper's
    /// status, or a marker channel); without, it is one demonstration.
    pub fn splits_on_events(&self) -> bool {
        self.saw_gripper || self.config.marker_channel.is_some()
    }

    /// The marker channel, if demonstrations are marked by messages.
    pub fn marker_channel(&self) -> Option<&str> {
        self.config.marker_channel.as_deref()
    }

    pub fn into_samples(self) -> Vec<ArmSample> {
        self.samples
    }

    /// Takes one message; returns the sample it made, if it was a status.
    /// Messages on other channels are ignored.
    pub fn message(
        &mut self,
        channel: &str,
        data: &[u8],
    ) -> Result<Option<ArmSample>, RecordError> {
        if channel == GRIPPER_CHANNEL {
            let wsg = SchunkWsgStatus::decode(data).map_err(|e| self.bad(channel, e))?;
            self.saw_gripper = true;
            self.grip_closed = wsg.actual_force.abs() >= self.config.grip_force_n;
            return Ok(None);
        }
        if self.config.marker_channel.as_deref() == Some(channel) {
            self.marked = !self.marked;
            return Ok(None);
        }
        if self.config.wrench_channel.as_deref() == Some(channel) {
            let force_n = wrench_force(channel, data).map_err(|e| self.bad(channel, e))?;
            self.wrench = Some((force_n, self.last_status_utime));
            return Ok(None);
        }
        if channel != self.config.arm.status_channel() {
            return Ok(None);
        }
        let status = self
            .config
            .arm
            .decode_status(data)
            .map_err(|e| self.bad(channel, e))?;
        let t_s = self.seconds(status.utime);
        let dof = self.chain.dof();
        if status.position_rad.len() != dof {
            return Err(RecordError::new(
                RecordCode::JointCount,
                format!(
                    "a {} status with {} joints; the chain {} → {} has {dof}",
                    channel,
                    status.position_rad.len(),
                    self.chain.base_link,
                    self.chain.tip_link
                ),
            )
            .at(None, t_s));
        }
        self.last_status_utime = status.utime;
        let kin = ToolKinematics::at(&self.chain, &status.position_rad);
        let force_n = match &self.config.wrench_channel {
            None => tool_wrench(self.config.arm, &kin, &status.external_torque_nm).force_n,
            Some(channel) => match self.measured_force(channel, status.utime, t_s)? {
                Some(f) => f,
                // Statuses before the sensor's first message make no sample.
                None => return Ok(None),
            },
        };
        let p = kin.pose_m.translation.vector * 1e3;
        let sample = ArmSample {
            utime: status.utime,
            position_mm: [p.x, p.y, p.z],
            force_n,
            grip_closed: self.grip_closed,
            teaching: match self.config.marker_channel {
                Some(_) => self.marked,
                None => self.grip_closed,
            },
        };
        if let Some(last) = self.samples.last() {
            if sample.utime <= last.utime {
                return Err(RecordError::new(
                    RecordCode::BadLog,
                    format!(
                        "the arm's clock does not advance ({} µs after {} µs)",
                        sample.utime, last.utime
                    ),
                )
                .at(None, t_s));
            }
        }
        self.samples.push(sample);
        Ok(Some(sample))
    }

    /// The wrench channel's newest force for the status at `utime`; D0010
    /// when it is older than [`MAX_WRENCH_AGE_US`].
    fn measured_force(
        &self,
        channel: &str,
        utime: i64,
        t_s: f64,
    ) -> Result<Option<[f64; 3]>, RecordError> {
        let Some((force_n, after_utime)) = self.wrench else {
            return Ok(None);
        };
        // One that came before any status counts from the first status.
        let since = match after_utime {
            i64::MIN => self.first_utime.unwrap_or(utime),
            t => t,
        };
        if utime - since > MAX_WRENCH_AGE_US {
            return Err(RecordError::new(
                RecordCode::StreamGap,
                format!(
                    "no message on {channel} for {:.0} ms (at most {} ms)",
                    (utime - since) as f64 * 1e-3,
                    MAX_WRENCH_AGE_US / 1000
                ),
            )
            .at(None, t_s));
        }
        Ok(Some(force_n))
    }

    /// Seconds since the first status (the first one sets the origin).
    fn seconds(&mut self, utime: i64) -> f64 {
        let first = *self.first_utime.get_or_insert(utime);
        (utime - first) as f64 * 1e-6
    }

    fn bad(&self, channel: &str, e: impl std::fmt::Display) -> RecordError {
        let t_s = match (self.first_utime, self.samples.last()) {
            (Some(first), Some(last)) => (last.utime - first) as f64 * 1e-6,
            _ => 0.0,
        };
        RecordError::new(
            RecordCode::BadLog,
            format!("a message on {channel} does not decode: {e}"),
        )
        .at(None, t_s)
    }
}

/// The force of a wrench channel's message: `phd.wrench_t` or
/// `phd.demo_sample_t`, told apart by their fingerprints.
fn wrench_force(channel: &str, data: &[u8]) -> Result<[f64; 3], String> {
    match fingerprint_of(data) {
        Some(f) if f == Wrench::FINGERPRINT => Wrench::decode(data)
            .map(|w| w.force_n)
            .map_err(|e| e.to_string()),
        Some(f) if f == DemoSample::FINGERPRINT => DemoSample::decode(data)
            .map(|d| d.force_n)
            .map_err(|e| e.to_string()),
        _ => Err(format!(
            "{channel} carries neither phd.wrench_t nor phd.demo_sample_t"
        )),
    }
}
