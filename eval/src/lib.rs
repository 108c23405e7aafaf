//! Monte Carlo evaluation of a task (`phd sim`): the lowered plan runs
//! through the executor against the simulated robot once per trial, each
//! trial on a workpiece misaligned uniformly within the world's ranges from
//! seed `S + trial index`, beside a baseline that replays the best
//! demonstration by position against the same misaligned workpieces
//! ([`replay`]). No I/O: the caller reads the script, world and demos.
//!
//! **Success of a trial** (task and baseline alike) means all three of:
//! 1. the run ends normally: the executor reports `done` (no safe stop, no
//!    failed subtask); the replay plays to its end without tripping the
//!    script's `supervise` force limit (its speed limit is the script's,
//!    not the human's, so the replay is not held to it);
//! 2. the sphere centre ends within the world's `goal_tolerance_mm` of the
//!    world's `goal` (a `goal_frame = "workpiece"` goal moves with the
//!    trial's misalignment). Where the gripper last let go of the part
//!    (closed, then open) the part stays, so that is where it ends, not
//!    where the tool retreats to afterwards;
//! 3. the peak constraint force over the run stays ≤ f_max: the largest
//!    `f_max` evidence of the script, else its `supervise` force limit,
//!    else unbounded. The thesis's f_max is the largest *constraint* force
//!    of the demonstrations (§3.6: 12 N, beside a largest total force of
//!    16 N, the `supervise` limit), as the analysis measures it: eq.
//!    3.5–3.6 (friction f_f = (fᵀv̂)v̂ along the motion, constraint
//!    f_c = f − f_f) on the moving samples inside each contact state. The
//!    robot's run is measured by that same estimator ([`StateForces`]:
//!    sampled at the world's sensor rate, split at the subtasks), not by a
//!    stricter one than the humans were. The total force of every cycle is
//!    bounded by the `supervise` limit through condition 1. Both cycle
//!    peaks (total, and constraint with all of f counted at rest) are
//!    recorded beside it.
//!
//! The executor and robot are called in lock step exactly as
//! [`lockstep::run_lockstep`] calls them over a memq bus (robot steps,
//! its encoded state goes to the executor, the executor's encoded command
//! goes to the robot), without the bus: the codecs stay in the loop, and
//! trials run on several threads (a bus is one per thread).

pub mod arm_trial;
pub mod cell;
pub mod evaluation;
pub mod lockstep;
pub mod measures;
pub mod replay;
pub mod report;
pub mod sets;
pub mod shard;
pub mod sim_robot;
pub mod statistics;
pub mod trial;

pub use cell::Cell;
pub use evaluation::{evaluate, evaluate_with, Evaluation, Timing, TrialFn};
pub use measures::{ForcePeaks, Release, StateForces};
pub use phd_sim::MisalignmentRange;
pub use report::{Method, SimReport};
pub use trial::{
    f_max_evidence_n, f_max_n, run_trials, run_trials_at, task_trial, try_run_trials_at, Criteria,
    EngineRecord, TrialConfig, TrialRecord, EVALUATION_RATE_HZ,
};
