//! The targets a script can be checked and built for, each from its
//! profile: the Movemaster (a [`Profile`] of the controller, its wrist and
//! its contact inputs) and a robot driven by the phd runtime over LCM
//! ([`LcmProfile`]: what its robot-state messages report).

use crate::profile::{parse_toml, Profile, ProfileError, Senses};
use phd_compiler::check::robot::Capabilities;
use serde::Deserialize;

/// The LCM profile shipped with phd (`targets/profiles/lcm.toml`).
pub const LCM_TOML: &str = include_str!("../profiles/lcm.toml");

/// A robot the runtime's executor drives over LCM: it has no backend of
/// its own (the executor runs the plan), only what the robot reports.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LcmProfile {
    pub name: String,
    pub senses: Senses,
}

impl LcmProfile {
    /// The shipped LCM profile.
    pub fn shipped() -> LcmProfile {
        // The shipped file is tested to parse (tests/profile.rs).
        LcmProfile::from_toml_str(LCM_TOML, "targets/profiles/lcm.toml")
            .unwrap_or_else(|e| panic!("shipped profile is broken: {e}"))
    }

    pub fn from_toml_str(text: &str, file: &str) -> Result<LcmProfile, ProfileError> {
        parse_toml(text, file)
    }
}

/// A target and its profile.
// One target per command: boxing the larger profile would save nothing.
#[allow(clippy::large_enum_variant)]
#[derive(Debug, Clone, PartialEq)]
pub enum Target {
    /// Line-numbered command files for the RV-M1 family's controller.
    Movemaster(Profile),
    /// The phd runtime's executor, talking LCM to the robot.
    Lcm(LcmProfile),
}

impl Target {
    /// The Movemaster with the shipped RV-M1 profile.
    pub fn movemaster() -> Target {
        Target::Movemaster(Profile::rv_m1())
    }

    /// The LCM runtime with the shipped profile.
    pub fn lcm() -> Target {
        Target::Lcm(LcmProfile::shipped())
    }

    /// What the checker may assume the robot senses, from the profile.
    pub fn capabilities(&self) -> Capabilities {
        match self {
            Target::Movemaster(p) => p.capabilities(),
            Target::Lcm(p) => p.senses.capabilities(&p.name, false),
        }
    }
}
