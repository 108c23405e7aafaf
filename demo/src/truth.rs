//! The ground truth the simulator knows about a demonstration and a real
//! teaching gripper would not: the workpiece misalignment used, the contact
//! state of every sample, the noise-free positions. Written beside each CSV
//! as `<name>.truth.json` so analysis results can be checked against it.

use serde::{Deserialize, Serialize};

/// Workpiece misalignment of one demonstration, relative to the world's
/// nominal workpiece pose: a rotation about the workpiece origin (applied
/// first, about x then y then z, i.e. `R = Rz·Ry·Rx`) then a translation.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct Misalignment {
    /// Translation, world frame, millimetres.
    pub translation_mm: [f64; 3],
    /// Rotation angles about x, y, z, degrees.
    pub rotation_deg: [f64; 3],
}

/// Everything the simulator knows about one demonstration.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct GroundTruth {
    /// Name of the world (`corner`, `obstacles2d`, …).
    pub world: String,
    /// Seed of the whole demonstration set and this demonstration's index.
    pub seed: u64,
    pub index: usize,
    /// Sampling frequency, hertz.
    pub sample_rate_hz: f64,
    /// Mass of the tool below the force sensor, kilograms. The recorded force
    /// is what the sensor measures: it includes the tool's weight, so the
    /// force the tool exerts on the world is `f + tool_mass_kg * gravity`.
    pub tool_mass_kg: f64,
    /// Gravity, world frame, m/s² (so `tool_mass_kg * gravity` is in N).
    pub gravity_m_per_s2: [f64; 3],
    /// Radius of the held sphere, millimetres.
    pub sphere_radius_mm: f64,
    pub misalignment: Misalignment,
    /// Names of the world's contact states; `labels` index into this list.
    pub contact_states: Vec<String>,
    /// Task contact state of every sample (index into `contact_states`).
    /// Bounces shorter than 0.3 s keep the state of the contact they bounce
    /// on, as the thesis merges them (§4.4).
    pub labels: Vec<u8>,
    /// Number of workpiece faces actually touched at every sample.
    #[serde(default)]
    pub contact_count: Vec<u8>,
    /// Noise-free sphere-centre positions, world frame, millimetres.
    #[serde(default)]
    pub true_position_mm: Vec<[f64; 3]>,
}

impl GroundTruth {
    /// The sidecar JSON text.
    pub fn to_json(&self) -> String {
        // Serialising plain numbers, strings and vectors cannot fail.
        serde_json::to_string(self).unwrap_or_default()
    }

    /// Parses a sidecar; `file` names it in the error.
    pub fn from_json(text: &str, file: &str) -> Result<GroundTruth, crate::DemoError> {
        serde_json::from_str(text).map_err(|e| crate::DemoError {
            code: crate::ErrorCode::Unreadable,
            file: file.to_string(),
            line: e.line(),
            message: format!("bad ground-truth sidecar: {e}"),
        })
    }
}
