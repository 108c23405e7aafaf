//! The task intent the simulated human follows: a sequence of phases, each
//! labelled with a contact state. A phase is a free `path` through via
//! points, or a `move` along a direction (or towards via points) pushing
//! with a force, ended by a new contact (thesis termination type 1), a
//! distance travelled (type 2), the loss of a contact, or its last via point.

use crate::world::World;
use serde::Deserialize;

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TaskSpec {
    /// Start of the sphere centre, world frame, mm.
    pub start: [f64; 3],
    /// Goal of the sphere centre, mm, in `goal_frame`.
    pub goal: [f64; 3],
    #[serde(default = "world_frame")]
    pub goal_frame: String,
    #[serde(default = "default_goal_tolerance")]
    pub goal_tolerance_mm: f64,
    /// Stationary time with the gripper open before closing on the part,
    /// and after opening it at the end, seconds.
    #[serde(default)]
    pub grip_open_s: [f64; 2],
    #[serde(rename = "phase")]
    pub phases: Vec<PhaseSpec>,
}

fn world_frame() -> String {
    "world".into()
}

fn default_goal_tolerance() -> f64 {
    5.0
}

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PhaseSpec {
    /// Index into the world's `contact_states`: the label of its samples.
    pub label: u8,
    /// `path` (free motion through `via`) or `move` (constant-speed motion,
    /// optionally pushing).
    pub kind: String,
    /// Frame of `via`, `direction` and `push_n`: `world` (the nominal frame
    /// the human assumes before contact) or `workpiece` (the true, misaligned
    /// workpiece frame, known once contact has revealed it).
    #[serde(default = "world_frame")]
    pub frame: String,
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
    /// `contact`, `distance`, `release` or `end`.
    pub until: String,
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
    pub(crate) fn validate(&self, world: &World) -> Result<(), String> {
        if self.phases.is_empty() {
            return Err("the task has no `[[task.phase]]`".into());
        }
        check_frame(&self.goal_frame, "task.goal_frame")?;
        let states = world.spec.contact_states.len();
        for (i, p) in self.phases.iter().enumerate() {
            let at = format!("task.phase[{i}]");
            if usize::from(p.label) >= states {
                return Err(format!(
                    "{at}: label {} but only {states} contact_states",
                    p.label
                ));
            }
            check_frame(&p.frame, &at)?;
            match p.kind.as_str() {
                "path" if p.via.is_empty() => {
                    return Err(format!("{at}: a `path` needs `via` points"))
                }
                "move" if p.via.is_empty() && p.direction.is_none() => {
                    return Err(format!("{at}: a `move` needs `via` or `direction`"))
                }
                "path" | "move" => {}
                other => return Err(format!("{at}: kind must be path or move, not `{other}`")),
            }
            if !(0.0..90.0).contains(&p.push_sweep_deg) {
                return Err(format!("{at}: push_sweep_deg must be in [0, 90)"));
            }
            if p.push_sweep_deg > 0.0 && (p.kind != "move" || p.direction.is_none()) {
                return Err(format!(
                    "{at}: push_sweep_deg swings the push about a `move`'s `direction`: give one"
                ));
            }
            if p.speed_mm_per_s.is_nan() || p.speed_mm_per_s <= 0.0 {
                return Err(format!("{at}: speed_mm_per_s must be positive"));
            }
            match p.until.as_str() {
                "contact" | "release" => {
                    if let Some(g) = &p.until_group {
                        if !world.has_group(g) {
                            return Err(format!("{at}: no piece has group `{g}`"));
                        }
                    }
                }
                "distance" if p.distance_mm <= 0.0 => {
                    return Err(format!("{at}: until = distance needs distance_mm > 0"))
                }
                "distance" => {}
                "end" if p.kind == "move" && p.via.is_empty() => {
                    return Err(format!("{at}: a `move` without via points never ends"))
                }
                "end" => {}
                other => {
                    return Err(format!(
                        "{at}: until must be contact, distance, release or end, not `{other}`"
                    ))
                }
            }
        }
        Ok(())
    }
}

fn check_frame(frame: &str, at: &str) -> Result<(), String> {
    match frame {
        "world" | "workpiece" => Ok(()),
        other => Err(format!(
            "{at}: frame must be world or workpiece, not `{other}`"
        )),
    }
}
