//! The task intent the simulated human follows: a sequence of phases, each
//! labelled with a contact state. A phase is a free `path` through via
//! points, or a `move` along a direction (or towards via points) pushing
//! with a force, ended by a new contact (thesis termination type 1), a
//! distance travelled (type 2), the loss of a contact, or its last via point.

use crate::world::World;
use serde::Deserialize;

/// The frame a goal, via point, direction or push is written in.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Frame {
    /// The nominal frame the human assumes before contact.
    #[default]
    World,
    /// The true, misaligned workpiece frame, known once contact has
    /// revealed it.
    Workpiece,
}

/// What a phase does.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum PhaseKind {
    /// Free motion through `via` (minimum jerk).
    Path,
    /// Constant-speed motion along `direction` or towards `via`, optionally
    /// pushing.
    Move,
}

/// What ends a phase.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Until {
    /// A new contact (with `until_group`, if given): thesis type 1.
    Contact,
    /// `distance_mm` travelled: thesis type 2.
    Distance,
    /// The loss of a contact held in the phase.
    Release,
    /// The last via point.
    End,
}

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TaskSpec {
    /// Start of the sphere centre, world frame, mm.
    pub start: [f64; 3],
    /// Goal of the sphere centre, mm, in `goal_frame`.
    pub goal: [f64; 3],
    #[serde(default)]
    pub goal_frame: Frame,
    #[serde(default = "default_goal_tolerance")]
    pub goal_tolerance_mm: f64,
    /// Stationary time with the gripper open before closing on the part,
    /// and after opening it at the end, seconds.
    #[serde(default)]
    pub grip_open_s: [f64; 2],
    #[serde(rename = "phase")]
    pub phases: Vec<PhaseSpec>,
}

fn default_goal_tolerance() -> f64 {
    5.0
}

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PhaseSpec {
    /// Index into the world's `contact_states`: the label of its samples.
    pub label: u8,
    pub kind: PhaseKind,
    /// Frame of `via`, `direction` and `push_n`.
    #[serde(default)]
    pub frame: Frame,
    #[serde(default)]
    pub via: Vec<[f64; 3]>,
    /// Each via point varies per demonstration uniformly within ±this, mm.
    #[serde(default)]
    pub via_spread_mm: [f64; 3],
    /// Direction of a `move` (after its via points, if any).
    #[serde(default)]
    pub direction: Option<[f64; 3]>,
    /// Force the hand pushes with during a `move`, N.
    #[serde(default)]
    pub push_n: [f64; 3],
    /// In a two-constraint state the demonstrator's force direction wanders
    /// inside the constraint cone while the motion stays on the edge (thesis
    /// Fig. 3.13, §3.4.2): the push swings about `direction` by up to ± this,
    /// degrees. 0 keeps the push direction fixed (a one-constraint state).
    #[serde(default)]
    pub push_sweep_deg: f64,
    /// Peak (path) or nominal (move) speed, mm/s.
    pub speed_mm_per_s: f64,
    pub until: Until,
    /// Group of pieces whose contact (`contact`) or loss (`release`) ends it.
    #[serde(default)]
    pub until_group: Option<String>,
    #[serde(default)]
    pub distance_mm: f64,
    #[serde(default)]
    pub distance_spread_mm: f64,
    /// Side-to-side wiggle amplitude of free paths, mm.
    #[serde(default)]
    pub wiggle_mm: f64,
    /// The first contact may bounce (lift off and land again within 0.3 s).
    #[serde(default)]
    pub bounce: bool,
    /// Range of the hesitation at the start of the phase, seconds.
    #[serde(default)]
    pub hesitate_s: [f64; 2],
}

impl TaskSpec {
    /// What the types cannot say: labels in range, the fields each kind
    /// and ending need; the error names the phase (`task.phase[2]`).
    pub(crate) fn validate(&self, world: &World) -> Result<(), (String, String)> {
        if self.phases.is_empty() {
            return Err(("task".into(), "the task has no `[[task.phase]]`".into()));
        }
        for (i, p) in self.phases.iter().enumerate() {
            p.validate(world)
                .map_err(|e| (format!("task.phase[{i}]"), e))?;
        }
        Ok(())
    }
}

impl PhaseSpec {
    fn validate(&self, world: &World) -> Result<(), String> {
        let states = world.spec.contact_states.len();
        if usize::from(self.label) >= states {
            return Err(format!(
                "label {} but only {states} contact_states",
                self.label
            ));
        }
        let is_move = self.kind == PhaseKind::Move;
        if self.via.is_empty() && (!is_move || self.direction.is_none()) {
            return Err(match self.kind {
                PhaseKind::Path => "a `path` needs `via` points".into(),
                PhaseKind::Move => "a `move` needs `via` or `direction`".into(),
            });
        }
        if !(0.0..90.0).contains(&self.push_sweep_deg) {
            return Err("push_sweep_deg must be in [0, 90)".into());
        }
        if self.push_sweep_deg > 0.0 && (!is_move || self.direction.is_none()) {
            return Err(
                "push_sweep_deg swings the push about a `move`'s `direction`: give one".into(),
            );
        }
        if self.speed_mm_per_s.is_nan() || self.speed_mm_per_s <= 0.0 {
            return Err("speed_mm_per_s must be positive".into());
        }
        match self.until {
            Until::Contact | Until::Release => match &self.until_group {
                Some(g) if !world.has_group(g) => Err(format!("no piece has group `{g}`")),
                _ => Ok(()),
            },
            Until::Distance if self.distance_mm <= 0.0 => {
                Err("until = distance needs distance_mm > 0".into())
            }
            Until::End if is_move && self.via.is_empty() => {
                Err("a `move` without via points never ends".into())
            }
            Until::Distance | Until::End => Ok(()),
        }
    }
}
