//! Target profiles: what a position-controlled robot and its controller can
//! do (serial settings, memory, speed levels, grip, the passive compliant
//! wrist and the contact inputs wired to it). Parsed from TOML text that the
//! caller reads; errors name the file and line.

use nalgebra::Vector3;
use phd_compiler::check::robot::Capabilities;
use serde::Deserialize;

/// The RV-M1 profile shipped with phd (`targets/profiles/rv_m1.toml`).
pub const RV_M1_TOML: &str = include_str!("../profiles/rv_m1.toml");

#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Profile {
    pub name: String,
    /// The robot name a script must declare (`robot rv_m1`).
    pub robot: String,
    pub senses: Senses,
    pub serial: Serial,
    pub memory: Memory,
    pub coordinates: Coordinates,
    pub speed: Speed,
    pub grip: Grip,
    pub wrist: Wrist,
    #[serde(default)]
    pub contact_inputs: Vec<ContactInput>,
    pub guarded: Guarded,
    pub commands: Commands,
}

/// What the robot itself measures and reports. Contact inputs are listed
/// apart (`[[contact_inputs]]`): a profile with any can stand them for a
/// force predicate along their direction.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Senses {
    /// The force at the tool (a wrist force/torque sensor, joint torques).
    pub force: bool,
    /// The tool's velocity (or a pose fast enough to differentiate).
    pub velocity: bool,
}

impl Senses {
    /// The checker's view of a profile `name` with these senses.
    pub fn capabilities(self, name: &str, contact_input: bool) -> Capabilities {
        Capabilities {
            name: name.to_string(),
            senses_force: self.force,
            contact_input,
            senses_velocity: self.velocity,
        }
    }
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Parity {
    None,
    Even,
    Odd,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum FlowControl {
    None,
    RtsCts,
    XonXoff,
}

#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Serial {
    pub baud: u32,
    pub data_bits: u8,
    pub parity: Parity,
    pub stop_bits: u8,
    pub flow_control: FlowControl,
    pub line_end: String,
    pub write_delay_ms: u64,
}

#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Memory {
    /// Position numbers run 1..=positions.
    pub positions: u32,
    /// Most program lines the controller stores.
    pub program_lines: u32,
    /// Program line numbers run 1..=max_line_number.
    pub max_line_number: u32,
}

#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Coordinates {
    pub x_mm: [f64; 2],
    pub y_mm: [f64; 2],
    pub z_mm: [f64; 2],
    pub pitch_deg: [f64; 2],
    pub roll_deg: [f64; 2],
    pub tool_pitch_deg: f64,
    pub tool_roll_deg: f64,
    /// Largest relative move (`DW`) in one command, per axis.
    pub max_step_mm: f64,
}

#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Speed {
    /// Tool speed of `SP 0` … `SP 9`, increasing.
    pub levels_mm_s: Vec<f64>,
}

#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Grip {
    pub start_force: u8,
    pub retained_force: u8,
    pub start_time: u8,
}

#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Wrist {
    /// Diagonal stiffness along the world x, y, z (tool pointing down).
    pub stiffness_n_per_mm: [f64; 3],
}

#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ContactInput {
    pub bit: u8,
    /// World unit vector: the bit is on while the robot pushes along it
    /// harder than `trip_force_n`.
    pub direction: [f64; 3],
    pub trip_force_n: f64,
}

#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Guarded {
    pub step_mm: f64,
    pub max_travel_mm: f64,
    /// How far the tool moves on along the press direction after a pressed
    /// contact gives way.
    pub follow_through_mm: f64,
    /// How the steps of a guarded move are written: one line per step, or
    /// a loop of the controller's commands (absent: unrolled).
    #[serde(default)]
    pub lowering: StepLowering,
    /// The largest count `RC` and `SC` take; longer moves chain loops.
    #[serde(default = "default_max_repeat")]
    pub max_repeat: u32,
}

/// How a guarded move's steps (`DW`, then a `TB` per contact test) are
/// written. Every form moves through the same points and tests the same
/// bits after each step, so they differ only in program lines and in the
/// commands they need the profile to enable.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum StepLowering {
    /// Every step on its own lines: needs nothing past `DW`/`TB`/`GT`.
    #[default]
    Unrolled,
    /// `RC n` … `NX` around one step (U commands).
    Repeat,
    /// A counter: `SC c, n` … `DC c` / `CP c` / `NE 0, body` (U commands).
    Counter,
}

fn default_max_repeat() -> u32 {
    32767
}

#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Commands {
    /// Unverified commands that generated files may use.
    #[serde(default)]
    pub unverified: Vec<String>,
}

/// A profile that does not parse or does not make sense, with its place.
#[derive(Debug, Clone, PartialEq)]
pub struct ProfileError {
    pub file: String,
    /// 1-based line, when known.
    pub line: Option<usize>,
    pub message: String,
}

impl std::fmt::Display for ProfileError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self.line {
            Some(line) => write!(f, "{}:{line}: {}", self.file, self.message),
            None => write!(f, "{}: {}", self.file, self.message),
        }
    }
}

impl std::error::Error for ProfileError {}

fn line_of(text: &str, offset: usize) -> usize {
    text[..offset.min(text.len())].matches('\n').count() + 1
}

/// Parses TOML text into `T`; errors name `file` and the line.
pub(crate) fn parse_toml<T: serde::de::DeserializeOwned>(
    text: &str,
    file: &str,
) -> Result<T, ProfileError> {
    toml::from_str(text).map_err(|e| ProfileError {
        file: file.to_string(),
        line: e.span().map(|s| line_of(text, s.start)),
        message: e.message().to_string(),
    })
}

impl Profile {
    /// The shipped RV-M1 profile.
    pub fn rv_m1() -> Profile {
        // The shipped file is tested to parse (tests/profile.rs).
        Profile::from_toml_str(RV_M1_TOML, "targets/profiles/rv_m1.toml")
            .unwrap_or_else(|e| panic!("shipped profile is broken: {e}"))
    }

    /// Parses and validates a profile; `file` names it in errors.
    pub fn from_toml_str(text: &str, file: &str) -> Result<Profile, ProfileError> {
        let profile: Profile = parse_toml(text, file)?;
        profile.validate().map_err(|(key, message)| ProfileError {
            file: file.to_string(),
            line: find_key_line(text, key),
            message,
        })?;
        Ok(profile)
    }

    fn validate(&self) -> Result<(), (&'static str, String)> {
        let levels = &self.speed.levels_mm_s;
        if levels.is_empty() || levels.len() > 10 {
            return Err((
                "levels_mm_s",
                "`levels_mm_s` needs 1 to 10 levels (SP 0 … SP 9)".into(),
            ));
        }
        if levels.iter().any(|v| !(v.is_finite() && *v > 0.0))
            || levels.windows(2).any(|w| w[0] >= w[1])
        {
            return Err((
                "levels_mm_s",
                "`levels_mm_s` must be positive and increasing".into(),
            ));
        }
        if self
            .wrist
            .stiffness_n_per_mm
            .iter()
            .any(|k| !(k.is_finite() && *k > 0.0))
        {
            return Err((
                "stiffness_n_per_mm",
                "wrist stiffness must be positive".into(),
            ));
        }
        if self.grip.start_force > 15 || self.grip.retained_force > 15 || self.grip.start_time > 99
        {
            return Err((
                "start_force",
                "grip forces are 0..15 and the start time 0..99 (GP)".into(),
            ));
        }
        for (i, c) in self.contact_inputs.iter().enumerate() {
            let d = Vector3::from(c.direction);
            if (d.norm() - 1.0).abs() > 1e-6 {
                return Err((
                    "direction",
                    format!(
                        "contact input {} (bit {}): direction is not a unit vector",
                        i + 1,
                        c.bit
                    ),
                ));
            }
            if !(c.trip_force_n.is_finite() && c.trip_force_n > 0.0) {
                return Err((
                    "trip_force_n",
                    format!("contact input bit {}: trip force must be positive", c.bit),
                ));
            }
            if self.contact_inputs[..i].iter().any(|o| o.bit == c.bit) {
                return Err(("bit", format!("input bit {} is mapped twice", c.bit)));
            }
        }
        if !(self.guarded.step_mm > 0.0 && self.guarded.step_mm <= self.coordinates.max_step_mm) {
            return Err((
                "step_mm",
                "guarded `step_mm` must be positive and at most `max_step_mm`".into(),
            ));
        }
        if self.guarded.max_repeat == 0 || self.guarded.max_repeat > 32767 {
            return Err((
                "max_repeat",
                "`max_repeat` must be 1..32767 (the counters' range)".into(),
            ));
        }
        if self.memory.program_lines == 0 || self.memory.positions == 0 {
            return Err(("positions", "memory sizes must be positive".into()));
        }
        Ok(())
    }

    /// What the checker may assume the robot senses.
    pub fn capabilities(&self) -> Capabilities {
        self.senses
            .capabilities(&self.name, !self.contact_inputs.is_empty())
    }

    /// Whether generated files may use this unverified command.
    pub fn allows(&self, command: &str) -> bool {
        self.commands.unverified.iter().any(|c| c == command)
    }

    /// The wrist stiffness along a world unit direction, N/mm: dᵀ K d.
    pub fn wrist_stiffness_along(&self, d: &Vector3<f64>) -> f64 {
        let k = self.wrist.stiffness_n_per_mm;
        k[0] * d.x * d.x + k[1] * d.y * d.y + k[2] * d.z * d.z
    }

    /// The contact inputs whose direction is within `max_angle_rad` of `d`.
    pub fn contact_inputs_along(&self, d: &Vector3<f64>, max_angle_rad: f64) -> Vec<&ContactInput> {
        self.contact_inputs
            .iter()
            .filter(|c| Vector3::from(c.direction).dot(d) >= max_angle_rad.cos() * d.norm())
            .collect()
    }

    /// Of those, the most sensitive (lowest trip force).
    pub fn contact_input_along(
        &self,
        d: &Vector3<f64>,
        max_angle_rad: f64,
    ) -> Option<&ContactInput> {
        self.contact_inputs_along(d, max_angle_rad)
            .into_iter()
            .min_by(|a, b| a.trip_force_n.total_cmp(&b.trip_force_n))
    }

    /// The fastest level not faster than `speed_mm_s` (the slowest if all are).
    pub fn speed_level(&self, speed_mm_s: f64) -> u8 {
        let levels = &self.speed.levels_mm_s;
        levels
            .iter()
            .rposition(|v| *v <= speed_mm_s + 1e-9)
            .unwrap_or(0) as u8
    }
}

fn find_key_line(text: &str, key: &str) -> Option<usize> {
    text.lines()
        .position(|l| l.trim_start().starts_with(key))
        .map(|i| i + 1)
}
