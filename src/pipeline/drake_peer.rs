//! The Drake peer (runtime/peers/drake_iiwa.py) as a process: where its
//! Python is, the command line that starts it on a scene from
//! [`super::scene`], and the summary it prints when it ends (what a trial
//! on it is judged by).

use super::coded::Coded;
use anyhow::{Context, Result};
use phd_compiler::diagnostics::Code;
use phd_eval::arm_trial::{ArmLinkError, LockStepArm};
use serde::{Deserialize, Serialize};
use std::io::{BufReader, BufWriter, Read, Write};
use std::path::{Path, PathBuf};
use std::process::{Child, ChildStdin, ChildStdout, Command, Stdio};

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

/// Names a Python with Drake to use instead of the checkout's venv.
pub const PYTHON_VARIABLE: &str = "PHD_DRAKE_PYTHON";

/// The Python that runs the peer: `PHD_DRAKE_PYTHON`, else the venv
/// runtime/peers/setup_drake.sh makes; `None` if it does not exist.
pub fn python() -> Option<PathBuf> {
    let python = std::env::var_os(PYTHON_VARIABLE)
        .map(PathBuf::from)
        .unwrap_or_else(|| repository().join("target/drake-venv/bin/python"));
    python.exists().then_some(python)
}

/// What to tell a user without the venv.
pub const INSTALL_HINT: &str =
    "the Drake peer needs its venv: run runtime/peers/setup_drake.sh (scripts/bootstrap does)";

/// [`python`], or P0001 with `hint` (what needs the peer, how to get it).
pub fn require_python(hint: &str) -> Result<PathBuf> {
    python().ok_or_else(|| {
        let named = std::env::var_os(PYTHON_VARIABLE)
            .map(|p| {
                format!(
                    " ({PYTHON_VARIABLE}={} does not exist)",
                    Path::new(&p).display()
                )
            })
            .unwrap_or_default();
        Coded::new(Code::PeerMissing, "", format!("{hint}{named}")).into()
    })
}

/// P0002: the peer failed; `message` says how, its error output after.
pub fn failed(message: impl std::fmt::Display) -> anyhow::Error {
    Coded::new(Code::PeerFailed, "", message.to_string()).into()
}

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
    /// The peer's CPU time for the run, s (absent from older peers).
    #[serde(default)]
    pub cpu_s: Option<f64>,
}

/// The channel of the pipe's last frame: the peer's summary (JSON).
const SUMMARY_CHANNEL: &str = "PEER_SUMMARY";

/// The peer in lock-step over its standard input and output (`--pipe`):
/// each frame is a u32 (big-endian) channel length, the channel, a u32
/// data length and the data, an LCM message as the arm's driver sends or
/// receives it. No network, so no namespace, and nobody else's messages.
#[derive(Debug)]
pub struct PipePeer {
    child: Child,
    stdin: Option<BufWriter<ChildStdin>>,
    stdout: BufReader<ChildStdout>,
    status_channel: &'static str,
}

impl PipePeer {
    /// Starts the peer of `run` (lock-step implied); its stderr goes to
    /// `stderr`.
    pub fn start(python: &Path, run: &PeerRun, stderr: Stdio) -> Result<PipePeer> {
        let mut cmd = command(python, run);
        cmd.arg("--pipe")
            .stdin(Stdio::piped())
            .stdout(Stdio::piped())
            .stderr(stderr);
        let mut child = cmd.spawn().map_err(|e| {
            failed(format!(
                "starting the Drake peer with {}: {e}",
                python.display()
            ))
        })?;
        let (Some(stdin), Some(stdout)) = (child.stdin.take(), child.stdout.take()) else {
            return Err(failed("the Drake peer's pipes did not open"));
        };
        Ok(PipePeer {
            child,
            stdin: Some(BufWriter::new(stdin)),
            stdout: BufReader::new(stdout),
            status_channel: match run.arm {
                PeerArm::Iiwa => "IIWA_STATUS",
                PeerArm::Panda => "PANDA_STATUS",
            },
        })
    }

    fn read_frame(&mut self) -> std::io::Result<(String, Vec<u8>)> {
        let mut read_block = |out: &mut Vec<u8>| -> std::io::Result<()> {
            let mut len = [0u8; 4];
            self.stdout.read_exact(&mut len)?;
            out.resize(u32::from_be_bytes(len) as usize, 0);
            self.stdout.read_exact(out)
        };
        let (mut channel, mut data) = (Vec::new(), Vec::new());
        read_block(&mut channel)?;
        read_block(&mut data)?;
        Ok((String::from_utf8_lossy(&channel).into_owned(), data))
    }

    /// Ends the run (the end of the peer's input) and returns its summary.
    pub fn finish(mut self) -> Result<PeerSummary> {
        drop(self.stdin.take());
        loop {
            let (channel, data) = self.read_frame().map_err(|e| {
                failed(format!(
                    "the Drake peer ended without its summary: {}",
                    ended(&e)
                ))
            })?;
            if channel == SUMMARY_CHANNEL {
                let status = self.child.wait().context("waiting for the Drake peer")?;
                if !status.success() {
                    return Err(failed(format!("the Drake peer exited with {status}")));
                }
                return serde_json::from_slice(&data)
                    .map_err(|e| failed(format!("the Drake peer's summary: {e}")));
            }
        }
    }
}

/// A read error in words: a pipe that ends is the peer's exit.
fn ended(e: &std::io::Error) -> String {
    if e.kind() == std::io::ErrorKind::UnexpectedEof {
        "its output ended (the process exited)".to_string()
    } else {
        e.to_string()
    }
}

impl LockStepArm for PipePeer {
    fn next_status(&mut self) -> Result<Vec<u8>, ArmLinkError> {
        loop {
            let (channel, data) = self.read_frame().map_err(|e| {
                ArmLinkError(format!("reading the Drake peer's status: {}", ended(&e)))
            })?;
            if channel == self.status_channel {
                return Ok(data);
            }
        }
    }

    fn send(&mut self, channel: &str, bytes: &[u8]) -> Result<(), ArmLinkError> {
        let Some(stdin) = self.stdin.as_mut() else {
            return Err(ArmLinkError("the Drake peer's input is closed".into()));
        };
        let frame = |w: &mut BufWriter<ChildStdin>| -> std::io::Result<()> {
            w.write_all(&(channel.len() as u32).to_be_bytes())?;
            w.write_all(channel.as_bytes())?;
            w.write_all(&(bytes.len() as u32).to_be_bytes())?;
            w.write_all(bytes)?;
            w.flush()
        };
        frame(stdin).map_err(|e| ArmLinkError(format!("commanding the Drake peer: {e}")))
    }
}

impl Drop for PipePeer {
    /// A peer left behind by an error is stopped (it is this process's child).
    fn drop(&mut self) {
        if self.stdin.is_some() {
            let _ = self.child.kill();
        }
        let _ = self.child.wait();
    }
}
