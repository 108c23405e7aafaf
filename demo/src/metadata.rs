//! The `# key: value` lines before a demonstration CSV's header, parsed
//! once into types when the file is read. A known key with a value of the
//! wrong kind is an error (D0009) naming the file and line, never a silent
//! default; a key the file leaves out has the documented meaning below.

use crate::error::ErrorCode;
use std::collections::BTreeMap;

/// Gravity in the world frame when a file does not say, m/s².
pub const STANDARD_GRAVITY_M_PER_S2: [f64; 3] = [0.0, 0.0, -9.81];

/// A demonstration file's metadata.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Metadata {
    /// Every entry as written, in key order (unknown keys too: the
    /// simulator's `force` note, a recorder's own).
    pub entries: BTreeMap<String, String>,
    /// The world it was recorded in (`corner`, …).
    pub world: Option<String>,
    /// The simulator's seed of the set and index of this demonstration.
    pub seed: Option<u64>,
    pub index: Option<usize>,
    pub sample_rate_hz: Option<f64>,
    /// Mass of the tool below the force sensor, kg.
    pub tool_mass_kg: Option<f64>,
    /// Gravity, world frame, m/s².
    pub gravity_m_per_s2: Option<[f64; 3]>,
    pub sphere_radius_mm: Option<f64>,
    /// The force sensor's bias at rest before and after the demonstration
    /// (world frame, N), as `phd record` measures them.
    pub bias_n: Option<[f64; 3]>,
    pub bias_after_n: Option<[f64; 3]>,
}

impl Metadata {
    /// The value of `key` as written.
    pub fn get(&self, key: &str) -> Option<&str> {
        self.entries.get(key).map(String::as_str)
    }

    /// The tool mass the recorded forces include, kg: 0 when the file does
    /// not say (there is no tool weight to remove).
    pub fn tool_mass_or_zero_kg(&self) -> f64 {
        self.tool_mass_kg.unwrap_or(0.0)
    }

    /// Gravity, world frame: [`STANDARD_GRAVITY_M_PER_S2`] when the file
    /// does not say.
    pub fn gravity_or_standard_m_per_s2(&self) -> [f64; 3] {
        self.gravity_m_per_s2.unwrap_or(STANDARD_GRAVITY_M_PER_S2)
    }

    /// How far the bias at rest moved over the demonstration, N (`None`
    /// unless both rests were measured).
    pub fn bias_drift_n(&self) -> Option<f64> {
        let (a, b) = (self.bias_n?, self.bias_after_n?);
        Some(((b[0] - a[0]).powi(2) + (b[1] - a[1]).powi(2) + (b[2] - a[2]).powi(2)).sqrt())
    }

    /// Adds one `key: value` line; the error is the message for D0009.
    pub(crate) fn insert(&mut self, key: &str, value: &str) -> Result<(), (ErrorCode, String)> {
        let bad = |what: &str| {
            (
                ErrorCode::BadMetadata,
                format!("metadata `{key}: {value}` is not {what}"),
            )
        };
        if self.entries.contains_key(key) {
            return Err((
                ErrorCode::BadMetadata,
                format!("metadata `{key}` is given twice"),
            ));
        }
        let number = |v: &str| v.trim().parse::<f64>().ok().filter(|x| x.is_finite());
        match key {
            "world" => self.world = Some(value.to_string()),
            "seed" => self.seed = Some(value.parse().map_err(|_| bad("a whole number"))?),
            "index" => self.index = Some(value.parse().map_err(|_| bad("a whole number"))?),
            "sample_rate_hz" => {
                let hz = number(value).filter(|&x| x > 0.0);
                self.sample_rate_hz = Some(hz.ok_or_else(|| bad("a positive number"))?);
            }
            "tool_mass_kg" => {
                let kg = number(value).filter(|&x| x >= 0.0);
                self.tool_mass_kg = Some(kg.ok_or_else(|| bad("a mass (a number >= 0)"))?);
            }
            "sphere_radius_mm" => {
                let mm = number(value).filter(|&x| x > 0.0);
                self.sphere_radius_mm = Some(mm.ok_or_else(|| bad("a positive number"))?);
            }
            "gravity_m_per_s2" | "bias_n" | "bias_after_n" => {
                let v: Option<Vec<f64>> = value.split(',').map(number).collect();
                let xyz = match v.as_deref() {
                    Some(&[x, y, z]) => [x, y, z],
                    _ => return Err(bad("three numbers `x,y,z`")),
                };
                *match key {
                    "bias_n" => &mut self.bias_n,
                    "bias_after_n" => &mut self.bias_after_n,
                    _ => &mut self.gravity_m_per_s2,
                } = Some(xyz);
            }
            _ => {}
        }
        self.entries.insert(key.to_string(), value.to_string());
        Ok(())
    }
}
