//! The simulated human demonstrator: follows the world's task phases with
//! human variation (routes, speed, pauses, hesitation and bounces at
//! contact, pushing force), adapts to the workpiece misalignment once
//! contact reveals it (phases in the `workpiece` frame use the true pose),
//! and records what a teaching gripper would: noisy positions, the sensor
//! force including the tool's weight, the gripper state.
//!
//! The arm is a spring (App. IV): the hand reference `h` moves as the human
//! intends and the held sphere settles quasi-statically against the
//! workpiece (contact.rs), so forces and sticking come from the physics, not
//! from a script.

use crate::contact::{Scene, Solver, StepResult};
use crate::geometry::Vec3;
use crate::human::{Chance, Character};
use crate::misalignment::MisalignmentRange;
use crate::task::{Frame, PhaseSpec};
use crate::world::{NoiseKind, Pose, World};
use nalgebra::Matrix3;
use phd_demo::{Demonstration, GroundTruth, Misalignment, Sample};

/// Largest hand-reference motion per physics sub-step, mm.
const SUBSTEP_MM: f64 = 0.5;
/// Normal force above which the human notices a contact, N.
const FEEL_N: f64 = 0.3;
/// A phase longer than this means the human is lost.
pub(crate) const PHASE_TIMEOUT_S: f64 = 60.0;

/// One simulated demonstration with what the simulator knows about it.
#[derive(Debug, Clone)]
pub struct Simulated {
    pub demonstration: Demonstration,
    pub truth: GroundTruth,
    /// Final sphere centre within the goal tolerance of the true goal.
    pub reached_goal: bool,
    /// Distance of the final position to the true goal, mm.
    pub goal_error_mm: f64,
    /// Smallest sphere-surface clearance to any piece over all samples, mm
    /// (negative = penetration).
    pub min_clearance_mm: f64,
    /// Why the demonstration stopped early, if it did.
    pub failure: Option<String>,
    /// Per task phase, the sample at which the human acted on its ending
    /// (the first sample of the next phase): after a new contact, the end
    /// of the reaction time, not the touch the labels change at.
    pub responses: Vec<usize>,
}

/// `count` demonstrations of a world, deterministic for `seed`.
pub fn demonstrate(world: &World, count: usize, seed: u64) -> Vec<(Demonstration, GroundTruth)> {
    (0..count)
        .map(|i| {
            let s = simulate(world, seed, i);
            (s.demonstration, s.truth)
        })
        .collect()
}

/// What moves the held part when the hand moves: phd-sim's quasi-static
/// contact ([`QuasiStatic`]), or another engine behind the same hand (the
/// Drake teacher, whose arm and contacts are Drake's).
pub trait HandPhysics {
    /// A demonstration begins with the workpiece at `misalignment`; the
    /// part starts where this says (world frame), else at the task's start.
    fn begin(
        &mut self,
        _world: &World,
        _misalignment: &Misalignment,
    ) -> Result<Option<Vec3>, String> {
        Ok(None)
    }

    /// One sample: the part starts at `x`, the hand reference goes from
    /// `from` to `to` with `stiffness` (N/mm); `grip`: the gripper holds
    /// the part (once it has opened, the hand has let go). World frame.
    fn step(
        &mut self,
        scene: &Scene,
        x: Vec3,
        from: Vec3,
        to: Vec3,
        stiffness: &Matrix3<f64>,
        grip: bool,
    ) -> StepResult;
}

/// phd-sim's own physics: the sphere settles quasi-statically against the
/// pieces (contact/), the solver carried from sample to sample.
#[derive(Debug, Default)]
pub struct QuasiStatic {
    solver: Solver,
}

impl HandPhysics for QuasiStatic {
    fn step(
        &mut self,
        scene: &Scene,
        x: Vec3,
        from: Vec3,
        to: Vec3,
        stiffness: &Matrix3<f64>,
        _grip: bool,
    ) -> StepResult {
        scene.settle_with(&mut self.solver, x, from, to, stiffness, SUBSTEP_MM)
    }
}

/// The workpiece misalignment of demonstration `index` of the set `seed`
/// (the first draw of its random stream, as [`simulate`] draws it).
pub fn misalignment_of(world: &World, seed: u64, index: usize) -> Misalignment {
    let mut chance = Chance::new(seed, index);
    MisalignmentRange::of_world(world).draw_with(|lo, hi| chance.uniform(lo, hi))
}

/// Demonstration `index` of the set `seed`.
pub fn simulate(world: &World, seed: u64, index: usize) -> Simulated {
    simulate_with(world, seed, index, &mut QuasiStatic::default())
}

/// Demonstration `index` of the set `seed` on `physics`: the same human
/// (the same random stream, so the same intentions) on another engine.
pub fn simulate_with(
    world: &World,
    seed: u64,
    index: usize,
    physics: &mut dyn HandPhysics,
) -> Simulated {
    let mut chance = Chance::new(seed, index);
    let spec = &world.spec;
    let misalignment =
        MisalignmentRange::of_world(world).draw_with(|lo, hi| chance.uniform(lo, hi));
    let begun = physics.begin(world, &misalignment);
    let pose = world.workpiece_pose(&misalignment);
    let scene = Scene {
        pieces: world.placed_pieces(&pose),
        sphere_radius_mm: spec.sphere_radius_mm,
        friction: spec.friction,
    };
    let character = Character::draw(&mut chance, spec.hand_stiffness_n_per_mm);
    let mut run = Run {
        world,
        scene,
        physics,
        pose,
        chance,
        character,
        stiffness: Matrix3::identity() * character.stiffness_n_per_mm,
        dt: 1.0 / spec.sample_rate_hz,
        t: 0.0,
        x: Vec3::from(spec.task.start),
        h: Vec3::from(spec.task.start),
        last: None,
        grip: false,
        samples: Vec::new(),
        labels: Vec::new(),
        counts: Vec::new(),
        truth_x: Vec::new(),
        min_clearance: f64::INFINITY,
        responses: Vec::new(),
    };
    let failure = match begun {
        Ok(start) => {
            if let Some(x) = start {
                (run.x, run.h) = (x, x);
            }
            run.perform()
        }
        Err(why) => Some(why),
    };
    let goal_error_mm = (run.x - world.goal_world_mm(&misalignment)).norm();
    let truth = GroundTruth {
        world: spec.name.clone(),
        seed,
        index,
        sample_rate_hz: spec.sample_rate_hz,
        tool_mass_kg: spec.tool_mass_kg,
        gravity_m_per_s2: spec.gravity_m_per_s2,
        sphere_radius_mm: spec.sphere_radius_mm,
        misalignment,
        contact_states: spec.contact_states.clone(),
        labels: run.labels,
        contact_count: run.counts,
        true_position_mm: run.truth_x,
    };
    Simulated {
        demonstration: Demonstration {
            name: format!("demo_{index:02}"),
            samples: run.samples,
        },
        truth,
        reached_goal: failure.is_none() && goal_error_mm <= spec.task.goal_tolerance_mm,
        goal_error_mm,
        min_clearance_mm: run.min_clearance,
        failure,
        responses: run.responses,
    }
}

/// How a phase ended.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum Ending {
    /// A new contact: its normal, and where the part was when the human
    /// felt it.
    Contact {
        normal: Vec3,
        at: Vec3,
    },
    Other,
}

pub(crate) struct Run<'w> {
    pub(crate) world: &'w World,
    pub(crate) scene: Scene,
    pub(crate) physics: &'w mut dyn HandPhysics,
    pub(crate) pose: Pose,
    pub(crate) chance: Chance,
    pub(crate) character: Character,
    pub(crate) stiffness: Matrix3<f64>,
    pub(crate) dt: f64,
    pub(crate) t: f64,
    /// True sphere centre and hand reference, world frame.
    pub(crate) x: Vec3,
    pub(crate) h: Vec3,
    pub(crate) last: Option<StepResult>,
    pub(crate) grip: bool,
    pub(crate) samples: Vec<Sample>,
    pub(crate) labels: Vec<u8>,
    pub(crate) counts: Vec<u8>,
    pub(crate) truth_x: Vec<[f64; 3]>,
    pub(crate) min_clearance: f64,
    pub(crate) responses: Vec<usize>,
}

impl Run<'_> {
    fn perform(&mut self) -> Option<String> {
        let task = &self.world.spec.task;
        let first_label = task.phases[0].label;
        let last_label = task.phases[task.phases.len() - 1].label;
        // Closing the gripper on the part, standing still.
        for _ in 0..(task.grip_open_s[0] / self.dt).round() as usize {
            self.advance(self.h, first_label);
        }
        self.grip = true;
        let mut ending = Ending::Other;
        for (i, phase) in task.phases.iter().enumerate() {
            let next_label = task.phases.get(i + 1).map_or(phase.label, |p| p.label);
            match self.phase(phase, next_label, ending) {
                Ok(e) => {
                    ending = e;
                    self.responses.push(self.samples.len());
                }
                Err(why) => return Some(format!("phase {i} (label {}): {why}", phase.label)),
            }
        }
        // Hold at the goal, then open the gripper and let go.
        for _ in 0..(0.3 / self.dt).round() as usize {
            self.advance(self.h, last_label);
        }
        self.grip = false;
        let rest = self.x;
        for _ in 0..(task.grip_open_s[1] / self.dt).round() as usize {
            self.advance(rest, last_label);
        }
        None
    }

    /// One sample: move the hand to `h_new`, settle the sphere, record.
    pub(crate) fn advance(&mut self, h_new: Vec3, label: u8) {
        let res = self.physics.step(
            &self.scene,
            self.x,
            self.h,
            h_new,
            &self.stiffness,
            self.grip,
        );
        self.h = h_new;
        self.x = res.position_mm;
        let r = self.scene.sphere_radius_mm;
        for p in &self.scene.pieces {
            self.min_clearance = self.min_clearance.min(p.closest(&self.x).distance - r);
        }
        self.record(&res, label);
        self.last = Some(res);
        // Sample times are index / rate exactly, not an accumulated sum.
        self.t = self.samples.len() as f64 * self.dt;
    }

    fn record(&mut self, res: &StepResult, label: u8) {
        let spec = &self.world.spec;
        let g = Vec3::from(spec.gravity_m_per_s2);
        // The sensor carries the tool: it reads the hand's force on the tool,
        // K (h − x), plus the force holding up the tool's weight.
        let hand = if self.grip || self.samples.is_empty() {
            -res.environment_force_n
        } else {
            Vec3::zeros()
        };
        let force = hand - g * spec.tool_mass_kg;
        let noise = &spec.noise;
        let mut pos = [0.0; 3];
        let mut f = [0.0; 3];
        for k in 0..3 {
            let e = match noise.position_kind {
                NoiseKind::Gaussian => noise.position_mm * self.chance.gaussian(),
                NoiseKind::Uniform => self.chance.symmetric(noise.position_mm),
            };
            // Sensor resolution 0.01 mm and 0.001 N (and shorter files).
            pos[k] = ((self.x[k] + e) * 100.0).round() / 100.0;
            f[k] = ((force[k] + noise.force_n * self.chance.gaussian()) * 1000.0).round() / 1000.0;
        }
        self.samples.push(Sample {
            t_s: self.t,
            position_mm: pos,
            force_n: f,
            grip_closed: self.grip,
        });
        self.labels.push(label);
        self.counts.push(res.contacts.len().min(255) as u8);
        self.truth_x.push([self.x.x, self.x.y, self.x.z]);
    }

    pub(crate) fn frame(&self, phase: &PhaseSpec) -> Pose {
        match phase.frame {
            Frame::Workpiece => self.pose,
            Frame::World => Pose {
                rotation: Matrix3::identity(),
                translation: Vec3::zeros(),
            },
        }
    }

    pub(crate) fn touching(&self, group: Option<&str>) -> Option<Vec3> {
        let last = self.last.as_ref()?;
        last.contacts
            .iter()
            .find(|c| {
                c.normal_force_n > FEEL_N
                    && group.is_none_or(|g| self.world.pieces[c.piece].group == g)
            })
            .map(|c| c.normal)
    }

    pub(crate) fn relabel(&mut self, label: u8) {
        if let Some(l) = self.labels.last_mut() {
            *l = label;
        }
    }
}

/// The `# key: value` lines a demonstration CSV carries, so that a reader
/// without the sidecar still knows the tool's weight and the sample rate.
pub fn csv_metadata(truth: &GroundTruth) -> Vec<(&'static str, String)> {
    let g = truth.gravity_m_per_s2;
    vec![
        ("world", truth.world.clone()),
        ("seed", truth.seed.to_string()),
        ("index", truth.index.to_string()),
        ("sample_rate_hz", truth.sample_rate_hz.to_string()),
        ("tool_mass_kg", truth.tool_mass_kg.to_string()),
        ("gravity_m_per_s2", format!("{},{},{}", g[0], g[1], g[2])),
        ("sphere_radius_mm", truth.sphere_radius_mm.to_string()),
        (
            "force",
            "world frame, as the sensor reads it (tool weight included): force on the workpiece = f + tool_mass_kg * gravity".into(),
        ),
    ]
}
