//! `phd sim --engine drake`: the Monte Carlo of [`super::evaluate`] on the
//! Drake peer instead of phd-sim. Each trial draws its workpiece as `phd
//! sim` draws it (the same cell, range and seeds), exports that scene
//! ([`super::scene::scene_at`]), starts a peer on it in lock-step over a
//! pipe ([`PipePeer`]) and runs the runtime's arm driver and the executor
//! against it ([`phd_eval::arm_trial`]); the replay baseline is replayed on
//! the same arm through the same driver. Success is phd-eval's definition,
//! judged on the driver's states: the goal distance of the tool point by
//! forward kinematics of the arm's measured joints, and the peak
//! constraint force of the wrench the driver estimates from the arm's
//! external joint torques, sampled at the world's sensor rate per contact
//! state. Drake's own ContactResults peaks (every 1 ms step) are recorded
//! beside it in each trial's `engine`.

use anyhow::{Context, Result};
use phd_compiler::plan::Plan;
use phd_demo::Misalignment;
use phd_eval::arm_trial::{arm_replay_trial, arm_task_trial, ArmLinkError};
use phd_eval::{evaluate_with, Criteria, EngineRecord, Evaluation, Method, TrialRecord};
use phd_kinematics::RobotModel;
use phd_runtime::arm::{ArmConfig, ArmDriver, ArmKind};
use std::path::{Path, PathBuf};
use std::process::Stdio;

use super::coded::{bad_argument, bad_robot_model, fail, read_robot_model, unreadable, Coded};
use super::drake_peer::{failed, PeerArm, PeerRun, PipePeer};
use super::evaluate::{prepare, Evaluated, SimOptions};
use super::scene::{scene_at, ArmModel};
use phd_compiler::diagnostics::Code;

/// The arm and how to reach its peer.
#[derive(Debug, Clone)]
pub struct DrakeOptions {
    pub arm: PeerArm,
    /// The venv's Python ([`super::drake_peer::python`]).
    pub python: PathBuf,
    /// The URDF the driver's kinematics come from (the script was checked
    /// against it): the peer's own model unless given.
    pub urdf: Option<PathBuf>,
}

/// The one rate the peer steps at: one 1 ms step per command.
pub const PEER_RATE_HZ: f64 = 1000.0;

/// What one trial needs besides its index and misalignment.
struct TrialSetup<'a> {
    plan: &'a Plan,
    drake: &'a DrakeOptions,
    urdf_text: String,
    model: RobotModel,
    urdf: PathBuf,
    scratch: &'a Path,
}

impl TrialSetup<'_> {
    fn kind(&self) -> ArmKind {
        match self.drake.arm {
            PeerArm::Iiwa => ArmKind::Iiwa,
            PeerArm::Panda => ArmKind::Panda,
        }
    }

    fn driver(&self) -> Result<ArmDriver> {
        ArmDriver::from_urdf(
            self.kind(),
            &self.urdf_text,
            None,
            None,
            self.plan.tool_offset_mm,
            ArmConfig::default(),
        )
        .with_context(|| format!("the chain of {}", self.urdf.display()))
    }

    /// Runs `trial` against a peer started on the scene of `misalignment`,
    /// and records what the peer measured beside it.
    fn on_peer(
        &self,
        cell: &phd_eval::Cell,
        tag: &str,
        index: usize,
        misalignment: &Misalignment,
        trial: impl FnOnce(&mut ArmDriver, &mut PipePeer) -> Result<TrialRecord, ArmLinkError>,
    ) -> Result<TrialRecord> {
        let urdf = self.drake.arm.model();
        let peer_model = read_robot_model(&urdf)?;
        let robot = ArmModel {
            urdf: &urdf,
            model: &peer_model,
            base: None,
            tip: None,
        };
        let scene = scene_at(&cell.world, misalignment, &cell.placement, &robot)?;
        let scene_path = self.scratch.join(format!("{tag}-{index}.scene.json"));
        std::fs::write(&scene_path, serde_json::to_string(&scene)?)?;
        let err_path = self.scratch.join(format!("{tag}-{index}.peer.err"));
        let run = PeerRun {
            scene: &scene_path,
            arm: self.drake.arm,
            lock_step: true,
            max_steps: None,
            q0_rad: None,
            contact_log: None,
        };
        let mut peer = PipePeer::start(
            &self.drake.python,
            &run,
            Stdio::from(std::fs::File::create(&err_path)?),
        )?;
        let mut driver = self.driver()?;
        let peer_stderr = || std::fs::read_to_string(&err_path).unwrap_or_default();
        // The link to the peer broke, or it ended badly: P0002 with its
        // error output.
        let mut record = trial(&mut driver, &mut peer)
            .map_err(|e| failed(format!("{tag} trial {index}: {e}\n{}", peer_stderr())))?;
        let summary = peer.finish().map_err(|e| {
            let why = e
                .downcast_ref::<Coded>()
                .map_or_else(|| format!("{e:#}"), |c| c.message.clone());
            failed(format!("{tag} trial {index}: {why}\n{}", peer_stderr()))
        })?;
        record.engine = Some(EngineRecord {
            peak_contact_force_n: summary.peak_contact_force_n,
            peak_constraint_force_n: summary.peak_constraint_force_n,
            goal_error_mm: summary.goal_error_mm,
            steps: summary.steps,
        });
        Ok(record)
    }
}

fn validate(opts: &SimOptions, model: &RobotModel, plan: &Plan) -> Result<()> {
    if opts.config.rate_hz != PEER_RATE_HZ {
        return Err(bad_argument(
            "--rate-hz",
            format!(
                "the Drake peer steps 1 ms per command: run it at {PEER_RATE_HZ} Hz, not {}",
                opts.config.rate_hz
            ),
        ));
    }
    if let Some(robot) = &plan.robot {
        if robot != model.name() {
            return fail(
                Code::RobotMismatch,
                "",
                format!(
                    "the script is for robot `{robot}`, the Drake arm's model is `{}`",
                    model.name()
                ),
            );
        }
    }
    Ok(())
}

/// Runs the evaluation of `plan` on the Drake peer; `progress` is called
/// once per trial.
pub fn run(
    opts: &SimOptions,
    drake: &DrakeOptions,
    plan: &Plan,
    progress: &(dyn Fn(Method) + Sync),
) -> Result<Evaluated> {
    let urdf = drake.urdf.clone().unwrap_or_else(|| drake.arm.model());
    // The text too: the arm driver is made from it for every trial.
    let urdf_text = std::fs::read_to_string(&urdf).map_err(|e| unreadable(&urdf, &e))?;
    let model = RobotModel::parse(&urdf_text).map_err(|e| bad_robot_model(&urdf, e))?;
    validate(opts, &model, plan)?;
    let prepared = prepare(opts, plan)?;
    let scratch = tempfile::tempdir().context("a scratch directory for the scenes")?;
    let setup = TrialSetup {
        plan,
        drake,
        urdf_text,
        model,
        urdf,
        scratch: scratch.path(),
    };
    let cell = &prepared.cell;
    let criteria = Criteria::of(plan, cell);
    let config = opts.config;
    let task = |i: usize, m: Misalignment| {
        setup.on_peer(cell, "task", i, &m, |driver, peer| {
            arm_task_trial(plan, cell, &criteria, &config, driver, peer, i, m)
        })
    };
    let baseline = prepared.choice.as_ref().zip(opts.replay);
    let replay = baseline.map(|(choice, replay_config)| {
        let (setup, criteria) = (&setup, &criteria);
        move |i: usize, m: Misalignment| {
            setup.on_peer(cell, "replay", i, &m, |driver, peer| {
                arm_replay_trial(
                    &choice.replay,
                    &replay_config,
                    &plan.supervision,
                    cell,
                    criteria,
                    &config,
                    driver,
                    peer,
                    i,
                    m,
                )
            })
        }
    });
    let evaluation = Evaluation {
        script: &opts.script,
        plan,
        cell,
        trials: opts.trials,
        config,
        threads: opts.threads,
        baseline,
        shard: opts.shard,
    };
    let replay_fn = replay
        .as_ref()
        .map(|f| f as &phd_eval::TrialFn<'_, anyhow::Error>);
    let (mut report, timing) = evaluate_with(&evaluation, &task, replay_fn, progress)?;
    report.engine = Some(format!(
        "drake {} (runtime/peers/drake_iiwa.py, lock-step over a pipe, one peer per trial; driver model {}); the forces judged are the driver's wrench estimate from joint_torque_external at the world's sensor rate, Drake's ContactResults on the tool (every 1 ms step) are each trial's `engine`",
        drake.arm.name(),
        setup.model.name()
    ));
    Ok(Evaluated {
        report,
        timing,
        warnings: prepared.warnings,
        no_replay: prepared.no_replay,
    })
}
