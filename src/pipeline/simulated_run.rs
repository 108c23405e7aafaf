//! One run of a checked script over LCM against the simulated robot, in
//! lock-step on an in-process `memq://` bus (nothing on the network), with
//! every message recorded as an LCM event log: what `phd demo` shows a new
//! user before any Monte Carlo.

use anyhow::{Context, Result};
use phd_compiler::plan::Plan;
use phd_eval::lockstep::{run_lockstep, Tamper};
use phd_eval::{Cell, Release};
use phd_runtime::bus::Bus;
use phd_runtime::executor::{Executor, ExecutorConfig, Outcome};
use std::path::Path;

/// How the run went.
#[derive(Debug, Clone)]
pub struct SimulatedRun {
    pub outcome: Option<Outcome>,
    pub cycles: u64,
    /// (subtask, cycle it ended).
    pub ended: Vec<(String, u64)>,
    /// Where the part ended, from the goal, mm.
    pub goal_error_mm: f64,
    pub goal_tolerance_mm: f64,
    pub misalignment: phd_demo::Misalignment,
}

impl SimulatedRun {
    /// Done, and the part at the goal.
    pub fn succeeded(&self) -> bool {
        self.outcome == Some(Outcome::Done) && self.goal_error_mm <= self.goal_tolerance_mm
    }
}

/// Runs `plan` in `world` (placed for the plan's robot) on the workpiece
/// misaligned by `seed`, recording to `log`.
pub fn run(world: &phd_sim::World, plan: Plan, seed: u64, log: &Path) -> Result<SimulatedRun> {
    let cell = Cell::for_robot(world.clone(), plan.robot.as_deref());
    let misalignment = cell.misalignment(seed);
    let mut robot = cell.robot(misalignment);
    let mut bus = Bus::new("memq://")?;
    let _ = std::fs::remove_file(log);
    bus.record(log)
        .with_context(|| format!("recording to {}", log.display()))?;
    let mut executor = Executor::new(plan, ExecutorConfig::default());
    let max_cycles = 600_000; // ten minutes at 1 kHz
    let mut release = Release::default();
    let report = run_lockstep(
        &mut bus,
        &mut executor,
        &mut robot,
        max_cycles,
        |_, state| {
            release.observe(state);
            Tamper::Publish
        },
    )?;
    Ok(SimulatedRun {
        outcome: report.outcome,
        cycles: report.cycles,
        ended: executor
            .ended
            .iter()
            .map(|e| (e.name.clone(), e.cycle))
            .collect(),
        goal_error_mm: cell.end(&robot, &release, &misalignment).goal_error_mm,
        goal_tolerance_mm: world.spec.task.goal_tolerance_mm,
        misalignment,
    })
}
