//! The Drake peer (runtime/peers/drake_iiwa.py) as a process: where its
//! Python is, the command line that starts it on a scene from
//! [`super::scene`], and the summary it prints when it ends (what a trial
//! on it is judged by).

use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};
use std::process::Command;

/// The arm the peer simulates.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PeerArm {
    Iiwa,
    Panda,
}

impl PeerArm {
    pub fn name(self) -> &'static str {
        match self {
            PeerArm::Iiwa => "iiwa",
            PeerArm::Panda => "panda",
        }
    }

    /// The generated model the peer simulates (runtime/peers/models/).
    pub fn model(self) -> PathBuf {
        let file = match self {
            PeerArm::Iiwa => "kuka_iiwa_primitive.urdf",
            PeerArm::Panda => "franka_panda_primitive.urdf",
        };
        repository().join("runtime/peers/models").join(file)
    }
}

/// The checkout this binary was built from: the peer and its venv live
/// there (runtime/peers/setup_drake.sh makes target/drake-venv).
fn repository() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// The venv's Python, if runtime/peers/setup_drake.sh has made it.
pub fn python() -> Option<PathBuf> {
    let python = repository().join("target/drake-venv/bin/python");
    python.exists().then_some(python)
}

/// What to tell a user without the venv.
pub const INSTALL_HINT: &str =
    "the Drake peer needs its venv: run runtime/peers/setup_drake.sh (scripts/bootstrap does)";

/// One run of the peer.
#[derive(Debug, Clone)]
pub struct PeerRun<'a> {
    pub scene: &'a Path,
    pub arm: PeerArm,
    /// One step per command (deterministic) instead of real time.
    pub lock_step: bool,
    pub max_steps: Option<u64>,
    /// Start joint positions instead of the scene's.
    pub q0_rad: Option<&'a [f64]>,
    pub contact_log: Option<&'a Path>,
}

/// The peer's command line (run it with the LCM URL in LCM_DEFAULT_URL).
pub fn command(python: &Path, run: &PeerRun) -> Command {
    let mut cmd = Command::new(python);
    cmd.arg(repository().join("runtime/peers/drake_iiwa.py"))
        .arg("--scene")
        .arg(run.scene)
        .args(["--arm", run.arm.name()]);
    if run.lock_step {
        cmd.arg("--lock-step");
    }
    if let Some(n) = run.max_steps {
        cmd.arg(format!("--max-steps={n}"));
    }
    if let Some(q) = run.q0_rad {
        let q: Vec<String> = q.iter().map(|v| format!("{v:.17e}")).collect();
        // `=`: the first value may start with a minus sign.
        cmd.arg(format!("--q0={}", q.join(",")));
    }
    if let Some(log) = run.contact_log {
        cmd.arg("--contact-log").arg(log);
    }
    cmd
}

/// What the peer prints (JSON) when it ends.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PeerSummary {
    pub steps: u64,
    pub wall_s: f64,
    pub steps_per_s: Option<f64>,
    pub commands: u64,
    /// Panda commands dropped in real time for a utime over 0.1 s off.
    pub rejected_stale: u64,
    /// The sphere centre at the end, base frame, mm.
    pub final_tool_mm: [f64; 3],
    /// Its distance from the scene's goal, mm.
    pub goal_error_mm: f64,
    /// From Drake's contact results on the tool, N.
    pub peak_contact_force_n: f64,
    /// Less the component along the motion (eq. 3.5-3.6), N.
    pub peak_constraint_force_n: f64,
}
