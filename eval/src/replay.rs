//! The replay baseline: what walk-through programming does (thesis §1.2:
//! "the robot can only play back the specified trajectory"). The single best
//! demonstration — the shortest successful one — is played back by position:
//! a stiff position-controlled robot follows the recorded sphere positions
//! (world frame, placed in the base frame by the cell's placement) at the
//! recorded times, against the trial's misaligned workpiece. It adapts to
//! nothing: a workpiece moved by the misalignment is pushed into with the
//! stiffness times the penetration.

use nalgebra::Vector3;
use phd_analysis::contact::GravityLoad;
use phd_analysis::segmentation::{segment, SegmentationError, SegmentationOptions};
use phd_compiler::plan::Supervision;
use phd_demo::{Demonstration, Misalignment};

use crate::cell::Cell;
use crate::measures::{ForcePeaks, Release, StateForces};
use crate::trial::{Criteria, TrialConfig, TrialRecord};
use phd_runtime::messages::{channels, ComplianceCommand, ComplianceFrame, Message, Pose};
use phd_runtime::robot::Robot;
use phd_runtime::safety::check_envelope;

/// How the demonstration is played back.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ReplayConfig {
    /// Isotropic stiffness of the position-controlled robot, N/mm: an order
    /// of magnitude above the task's compliance (≈ 1 N/mm) and the RV-M1's
    /// passive wrist (1.5 N/mm); a bare industrial arm is stiffer still.
    pub stiffness_n_per_mm: f64,
    /// Centred moving average over this many samples (odd): the recorded
    /// positions carry sensor noise (±2 mm in the obstacle worlds) that a
    /// stiff robot would otherwise press into the surfaces.
    pub smoothing_samples: usize,
    /// Time the last position is held after the playback, s (the simulated
    /// arm's reported position follows at ≤ 100 mm/s).
    pub hold_s: f64,
}

impl Default for ReplayConfig {
    fn default() -> Self {
        ReplayConfig {
            stiffness_n_per_mm: 20.0,
            smoothing_samples: 5,
            hold_s: 1.0,
        }
    }
}

/// A demonstration prepared for playback.
#[derive(Debug, Clone, PartialEq)]
pub struct Replay {
    pub name: String,
    /// Length of the smoothed path, mm.
    pub path_length_mm: f64,
    pub duration_s: f64,
    times_s: Vec<f64>,
    /// Smoothed sphere positions, world frame.
    positions_mm: Vec<Vector3<f64>>,
    grip_closed: Vec<bool>,
    /// Start times of the demonstration's contact states after its start,
    /// s (its segmentation; empty: one state), so the replay's constraint
    /// force is measured per state as the task's is per subtask.
    pub state_starts_s: Vec<f64>,
}

impl Replay {
    /// Smooths a demonstration for playback; None for fewer than 2 samples.
    pub fn of(demo: &Demonstration, smoothing_samples: usize) -> Option<Replay> {
        let n = demo.samples.len();
        if n < 2 {
            return None;
        }
        let raw: Vec<Vector3<f64>> = demo
            .samples
            .iter()
            .map(|s| Vector3::from(s.position_mm))
            .collect();
        let half = smoothing_samples / 2;
        // The window shrinks at the ends so the end points stay centred.
        let positions_mm: Vec<Vector3<f64>> = (0..n)
            .map(|i| {
                let h = half.min(i).min(n - 1 - i);
                let window = &raw[i - h..=i + h];
                window.iter().sum::<Vector3<f64>>() / window.len() as f64
            })
            .collect();
        let path_length_mm = positions_mm.windows(2).map(|w| (w[1] - w[0]).norm()).sum();
        let t0 = demo.samples[0].t_s;
        let times_s: Vec<f64> = demo.samples.iter().map(|s| s.t_s - t0).collect();
        Some(Replay {
            name: demo.name.clone(),
            path_length_mm,
            duration_s: times_s[n - 1],
            times_s,
            positions_mm,
            grip_closed: demo.samples.iter().map(|s| s.grip_closed).collect(),
            state_starts_s: Vec::new(),
        })
    }

    /// The demonstration's contact state at `t_s` after its start.
    pub fn state_at(&self, t_s: f64) -> usize {
        self.state_starts_s.partition_point(|&s| s <= t_s)
    }

    /// The command of control cycle `cycle` (at `t_s` after the start,
    /// stamped `time_us`): the reference then, in the base frame of `cell`,
    /// held by the replay's stiffness on every axis.
    pub fn command(
        &self,
        replay_config: &ReplayConfig,
        cell: &Cell,
        cycle: u64,
        time_us: i64,
        t_s: f64,
    ) -> ComplianceCommand {
        let (reference_world, grip) = self.at(t_s);
        ComplianceCommand {
            time_us,
            sequence: cycle as i64,
            reference: Pose::at(cell.placement.to_base(reference_world.into())),
            frame: ComplianceFrame::Base,
            stiffness_n_per_mm: [replay_config.stiffness_n_per_mm; 3],
            gripper_closed: grip,
            ..ComplianceCommand::default()
        }
    }

    /// The world-frame reference and gripper at time `t_s` after the start
    /// (linear between samples, the last one held after the end).
    pub fn at(&self, t_s: f64) -> (Vector3<f64>, bool) {
        let i = self.times_s.partition_point(|&t| t <= t_s);
        if i == 0 {
            return (self.positions_mm[0], self.grip_closed[0]);
        }
        if i >= self.times_s.len() {
            let last = self.times_s.len() - 1;
            return (self.positions_mm[last], self.grip_closed[last]);
        }
        let (t_a, t_b) = (self.times_s[i - 1], self.times_s[i]);
        let u = if t_b > t_a {
            (t_s - t_a) / (t_b - t_a)
        } else {
            1.0
        };
        let (a, b) = (self.positions_mm[i - 1], self.positions_mm[i]);
        (a + (b - a) * u, self.grip_closed[i - 1])
    }

    /// The final position, world frame.
    pub fn end_mm(&self) -> Vector3<f64> {
        self.positions_mm[self.positions_mm.len() - 1]
    }
}

/// The demonstration chosen for the baseline, and how it was chosen.
#[derive(Debug, Clone, PartialEq)]
pub struct Choice {
    pub replay: Replay,
    /// Demonstrations that ended within the goal tolerance.
    pub successful: usize,
    pub candidates: usize,
}

/// No demonstration can be the baseline: none ends at the goal.
#[derive(Debug, Clone, PartialEq)]
pub struct NoReplay {
    pub demonstrations: usize,
    /// Demonstrations without ground truth, judged against the nominal
    /// workpiece.
    pub without_truth: usize,
    pub tolerance_mm: f64,
    pub world: String,
}

impl std::fmt::Display for NoReplay {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "none of the {} demonstrations ends within {} mm of the goal of world `{}`",
            self.demonstrations, self.tolerance_mm, self.world
        )?;
        if self.without_truth > 0 {
            write!(
                f,
                " ({} have no ground-truth sidecar and were judged against the nominal workpiece)",
                self.without_truth
            )?;
        }
        Ok(())
    }
}

impl std::error::Error for NoReplay {}

/// The best demonstration, split at the contact states the analysis finds
/// in the whole set (`phd analyze`'s segmentation), so that the replay's
/// constraint force is measured per state as the analysis measured f_max.
/// When the set does not segment the replay is measured as one state, and
/// the second value says why.
pub fn choose(
    demos: &[(Demonstration, Option<Misalignment>)],
    gravity: GravityLoad,
    cell: &Cell,
    config: &ReplayConfig,
) -> Result<(Choice, Option<SegmentationError>), NoReplay> {
    let mut choice = best_demonstration(demos, cell, config)?;
    let only: Vec<Demonstration> = demos.iter().map(|(d, _)| d.clone()).collect();
    let options = SegmentationOptions {
        gravity,
        ..Default::default()
    };
    match segment(&only, &options) {
        Ok(s) => {
            let i = s.demos.iter().position(|n| *n == choice.replay.name);
            let demo = only.iter().find(|d| d.name == choice.replay.name);
            if let (Some(i), Some(demo)) = (i, demo) {
                let t0 = demo.samples.first().map_or(0.0, |s| s.t_s);
                choice.replay.state_starts_s = s.segments[i]
                    .iter()
                    .skip(1)
                    .filter_map(|seg| demo.samples.get(seg.start).map(|s| s.t_s - t0))
                    .collect();
            }
            Ok((choice, None))
        }
        Err(e) => Ok((choice, Some(e))),
    }
}

/// The shortest (smoothed path length) demonstration whose smoothed end
/// lies within the world's goal tolerance of the goal for that
/// demonstration's misalignment (None: a real demonstration without ground
/// truth, judged against the nominal workpiece).
pub fn best_demonstration(
    demos: &[(Demonstration, Option<Misalignment>)],
    cell: &Cell,
    config: &ReplayConfig,
) -> Result<Choice, NoReplay> {
    let tolerance_mm = cell.world.spec.task.goal_tolerance_mm;
    let successful: Vec<Replay> = demos
        .iter()
        .filter_map(|(demo, misalignment)| {
            let replay = Replay::of(demo, config.smoothing_samples)?;
            let goal = cell.world.goal_world_mm(&misalignment.unwrap_or_default());
            ((replay.end_mm() - goal).norm() <= tolerance_mm).then_some(replay)
        })
        .collect();
    let count = successful.len();
    let best = successful
        .into_iter()
        .min_by(|a, b| a.path_length_mm.total_cmp(&b.path_length_mm))
        .ok_or_else(|| NoReplay {
            demonstrations: demos.len(),
            without_truth: demos.iter().filter(|(_, m)| m.is_none()).count(),
            tolerance_mm,
            world: cell.world.spec.name.clone(),
        })?;
    Ok(Choice {
        replay: best,
        successful: count,
        candidates: demos.len(),
    })
}

/// Plays the replay back once in the cell on a workpiece with
/// `misalignment`. `supervision`'s force limit stops it (a safe stop).
#[allow(clippy::too_many_arguments)]
pub fn replay_trial(
    replay: &Replay,
    replay_config: &ReplayConfig,
    supervision: &Supervision,
    cell: &Cell,
    criteria: &Criteria,
    config: &TrialConfig,
    index: usize,
    misalignment: Misalignment,
) -> TrialRecord {
    let force_only = Supervision {
        max_force_n: supervision.max_force_n,
        max_speed_mm_s: None,
        workspace: None,
    };
    let mut robot = cell.robot(misalignment);
    let dt_s = 1.0 / config.rate_hz;
    let end_s = replay.duration_s + replay_config.hold_s;
    let max_cycles = (end_s * config.rate_hz).ceil() as u64;
    let mut peaks = ForcePeaks::default();
    let mut states = StateForces::new(cell.world.spec.sample_rate_hz);
    let mut release = Release::default();
    let mut stop = None;
    let mut cycles = 0;
    while cycles < max_cycles {
        cycles += 1;
        let time_us = (cycles as f64 * dt_s * 1e6).round() as i64;
        let t_s = cycles as f64 * dt_s;
        let command = replay.command(replay_config, cell, cycles, time_us, t_s);
        robot.receive(channels::COMPLIANCE_COMMAND, &command.encode());
        let state = robot.step(time_us, dt_s);
        let force_n = Vector3::from(state.wrench.force_n).norm();
        peaks.observe(&state, dt_s);
        states.observe(replay.state_at(t_s), t_s, &state);
        release.observe(&state);
        if let Some(reason) = check_envelope(&force_only, force_n, 0.0) {
            stop = Some(reason);
            break;
        }
    }
    let end = cell.end(&robot, &release, &misalignment);
    let outcome = match &stop {
        Some(reason) => format!("safe stop: {reason}"),
        None => "done".to_string(),
    };
    let mut record = TrialRecord::judged(
        index,
        config.seed.wrapping_add(index as u64),
        misalignment,
        stop.is_none(),
        outcome,
        end.goal_error_mm,
        &peaks,
        states.peak().0,
        cycles,
        config.rate_hz,
        criteria,
    );
    record.end_mm = end.in_goal_frame_mm;
    // The hold after the playback is the simulation's, not the task's.
    record.time_s = record.time_s.min(replay.duration_s);
    record
}
