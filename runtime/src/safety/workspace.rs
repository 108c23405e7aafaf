//! The workspace envelope of a run: the arm's reach (a sphere about its
//! first joint, from the URDF) intersected with a box, declared for the run
//! or derived from the plan (every world point of it and the start, grown
//! by the relative moves the plan makes and a margin). No commanded pose
//! leaves it; reaching its wall is a safe stop, so an approach that meets
//! no workpiece ends there rather than extending without bound.

use nalgebra::Vector3;
use phd_compiler::plan::{Comparison, Motion, Plan, PointFrame, Step, Subtask, Termination};

use super::state::InvalidState;

/// Where the arm can be at all: within `radius_mm` of `center_mm` (its
/// first joint's origin, base frame).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Reach {
    pub center_mm: Vector3<f64>,
    pub radius_mm: f64,
}

/// An axis-aligned box in the base frame, mm.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Bounds {
    pub min_mm: Vector3<f64>,
    pub max_mm: Vector3<f64>,
}

impl Bounds {
    pub fn contains(&self, p: &Vector3<f64>) -> bool {
        (0..3).all(|i| p[i] >= self.min_mm[i] && p[i] <= self.max_mm[i])
    }

    fn around(p: Vector3<f64>) -> Self {
        Bounds {
            min_mm: p,
            max_mm: p,
        }
    }

    fn include(&mut self, p: &Vector3<f64>, radius_mm: f64) {
        let r = Vector3::repeat(radius_mm);
        self.min_mm = self.min_mm.inf(&(p - r));
        self.max_mm = self.max_mm.sup(&(p + r));
    }

    /// The box inside both (empty, min above max, when they are apart:
    /// then no pose is admitted).
    pub fn intersect(&self, other: &Bounds) -> Bounds {
        Bounds {
            min_mm: self.min_mm.sup(&other.min_mm),
            max_mm: self.max_mm.inf(&other.max_mm),
        }
    }

    /// The script's `supervise { workspace … }` box, if it declares one.
    pub fn declared(plan: &Plan) -> Option<Bounds> {
        plan.supervision.workspace.map(|w| Bounds {
            min_mm: w.min_mm,
            max_mm: w.max_mm,
        })
    }

    fn grow(&mut self, by_mm: f64) {
        let r = Vector3::repeat(by_mm);
        self.min_mm -= r;
        self.max_mm += r;
    }
}

/// The envelope; `None` parts do not restrict.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Workspace {
    pub bounds: Option<Bounds>,
    pub reach: Option<Reach>,
}

impl Workspace {
    pub fn unbounded() -> Self {
        Workspace::default()
    }

    /// The box a plan needs when it starts at `start_mm`: its world points
    /// (path points, `move to` targets, `within` regions), grown by the
    /// sum of its relative moves (constraint-frame points, `distance`
    /// thresholds) and by `margin_mm`. Measured states must stay in it.
    pub fn derived_bounds(plan: &Plan, start_mm: Vector3<f64>, margin_mm: f64) -> Bounds {
        let mut bounds = Bounds::around(start_mm);
        let mut relative_mm = 0.0;
        for step in &plan.steps {
            if let Step::Subtask(s) = step {
                relative_mm += include_subtask(&mut bounds, s);
            }
        }
        bounds.grow(relative_mm + margin_mm);
        bounds
    }

    /// The run's box: the one given for the run (`--workspace-mm`) or
    /// derived from the plan, inside the script's declared workspace.
    pub fn run_bounds(
        plan: &Plan,
        given: Option<Bounds>,
        start_mm: Vector3<f64>,
        margin_mm: f64,
    ) -> Bounds {
        let run = given.unwrap_or_else(|| Self::derived_bounds(plan, start_mm, margin_mm));
        match Bounds::declared(plan) {
            Some(d) => run.intersect(&d),
            None => run,
        }
    }

    /// The tighter box of one subtask that starts at `start_mm`: its own
    /// world points and relative moves, grown by `margin_mm`. Its
    /// references stay in it, so a motion that meets no workpiece ends
    /// `margin_mm` past where the script expected the contact.
    pub fn subtask_bounds(subtask: &Subtask, start_mm: Vector3<f64>, margin_mm: f64) -> Bounds {
        let mut bounds = Bounds::around(start_mm);
        let relative_mm = include_subtask(&mut bounds, subtask);
        bounds.grow(relative_mm + margin_mm);
        bounds
    }

    fn in_reach(&self, p: &Vector3<f64>) -> Result<(), InvalidState> {
        match self.reach {
            Some(r) if (p - r.center_mm).norm() > r.radius_mm => Err(InvalidState::OutOfReach {
                distance_mm: (p - r.center_mm).norm(),
                reach_mm: r.radius_mm,
            }),
            _ => Ok(()),
        }
    }

    /// A measured position: inside the reach and the box.
    pub fn admits_state(&self, p: &Vector3<f64>) -> Result<(), InvalidState> {
        self.in_reach(p)?;
        match self.bounds {
            Some(b) if !b.contains(p) => Err(InvalidState::OutsideWorkspace {
                position_mm: [p.x, p.y, p.z],
            }),
            _ => Ok(()),
        }
    }

    /// A commanded position: finite, inside the reach and the box.
    pub fn admits(&self, p: &Vector3<f64>) -> bool {
        p.iter().all(|c| c.is_finite()) && self.admits_state(p).is_ok()
    }

    /// The box for the status, `[min] – [max]` mm.
    pub fn describe(&self) -> String {
        let mut parts = Vec::new();
        if let Some(b) = self.bounds {
            let (a, z) = (b.min_mm, b.max_mm);
            parts.push(format!(
                "box [{:.0}, {:.0}, {:.0}]–[{:.0}, {:.0}, {:.0}] mm",
                a.x, a.y, a.z, z.x, z.y, z.z
            ));
        }
        if let Some(r) = self.reach {
            parts.push(format!("reach {:.0} mm", r.radius_mm));
        }
        match parts.is_empty() {
            true => "unbounded".into(),
            false => parts.join(" ∩ "),
        }
    }
}

/// Adds a subtask's world points to `bounds`; returns how far its relative
/// moves may take the tool from where it starts (NaN-free: the plan is
/// checked, its values finite).
fn include_subtask(bounds: &mut Bounds, s: &Subtask) -> f64 {
    // The distance the demonstrations moved (evidence `d`, mm), when the
    // analysis recorded it: a move along a direction until a force goes
    // about that far.
    let mut relative_mm = s.evidence.get("d").copied().unwrap_or(0.0).max(0.0);
    match &s.motion {
        Motion::Hold | Motion::Along { .. } => {}
        Motion::Path {
            frame: PointFrame::World,
            points_mm,
            ..
        } => points_mm.iter().for_each(|p| bounds.include(p, 0.0)),
        Motion::Path { points_mm, .. } => {
            relative_mm += points_mm.iter().map(|p| p.norm()).fold(0.0, f64::max)
        }
        Motion::To {
            frame: PointFrame::World,
            point_mm,
        } => bounds.include(point_mm, 0.0),
        Motion::To { point_mm, .. } => relative_mm += point_mm.norm(),
    }
    for t in &s.until {
        match t {
            Termination::Within {
                center_mm,
                radius_mm,
            } => bounds.include(center_mm, *radius_mm),
            Termination::Distance {
                comparison: Comparison::Above | Comparison::AtLeast,
                threshold_mm,
            } => relative_mm += threshold_mm,
            _ => {}
        }
    }
    relative_mm
}

#[cfg(test)]
mod tests {
    use super::*;

    fn plan(src: &str) -> Plan {
        let parsed = phd_compiler::parse(src);
        phd_compiler::plan::lower(&parsed.file, src).expect("lowers")
    }

    #[test]
    fn the_derived_box_spans_world_points_and_grows_by_relative_moves() {
        let p = plan(
            "task t {
  guarded a {
    path [[0, 0, 100], [100, 50, 100]] mm buffer 5 mm
  }
  guarded b {
    move along [0, 0, -1]
    until distance >= 30 mm
  }
}",
        );
        let b = Workspace::derived_bounds(&p, Vector3::new(-20.0, 0.0, 120.0), 10.0);
        // Points span x −20..100, y 0..50, z 100..120; grown by 30 + 10.
        assert_eq!(b.min_mm, Vector3::new(-60.0, -40.0, 60.0));
        assert_eq!(b.max_mm, Vector3::new(140.0, 90.0, 160.0));
        let w = Workspace {
            bounds: Some(b),
            reach: Some(Reach {
                center_mm: Vector3::zeros(),
                radius_mm: 150.0,
            }),
        };
        assert!(w.admits(&Vector3::new(100.0, 50.0, 100.0)));
        // Inside the box, beyond the reach (|(140, 0, 100)| = 172 mm).
        assert!(!w.admits(&Vector3::new(140.0, 0.0, 100.0)));
        assert!(!w.admits(&Vector3::new(0.0, 0.0, 161.0)));
        assert!(!w.admits(&Vector3::new(f64::NAN, 0.0, 100.0)));
        // Subtask b alone, from (100, 50, 100): 30 mm of travel plus 10.
        let Step::Subtask(b) = &p.steps[1] else {
            panic!("a subtask")
        };
        let sb = Workspace::subtask_bounds(b, Vector3::new(100.0, 50.0, 100.0), 10.0);
        assert_eq!(sb.min_mm, Vector3::new(60.0, 10.0, 60.0));
        assert_eq!(sb.max_mm, Vector3::new(140.0, 90.0, 140.0));
    }
}
