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

use crate::contact::{Scene, StepResult};
use crate::geometry::{rotation_xyz_deg, Vec3};
use crate::human::{Chance, Character};
use crate::path::{minimum_jerk, Polyline};
use crate::task::PhaseSpec;
use crate::world::{Pose, World};
use nalgebra::Matrix3;
use phd_demo::{Demonstration, GroundTruth, Misalignment, Sample};

/// Largest hand-reference motion per physics sub-step, mm.
const SUBSTEP_MM: f64 = 0.5;
/// Normal force above which the human notices a contact, N.
const FEEL_N: f64 = 0.3;
/// A phase longer than this means the human is lost.
const PHASE_TIMEOUT_S: f64 = 60.0;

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

/// Demonstration `index` of the set `seed`.
pub fn simulate(world: &World, seed: u64, index: usize) -> Simulated {
    let mut chance = Chance::new(seed, index);
    let spec = &world.spec;
    let range = spec.workpiece.misalignment;
    let misalignment = Misalignment {
        translation_mm: range.translation_mm.map(|r| chance.symmetric(r)),
        rotation_deg: range.rotation_deg.map(|r| chance.symmetric(r)),
    };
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
    };
    let failure = run.perform();
    let goal = Vec3::from(spec.task.goal);
    let goal = if spec.task.goal_frame == "workpiece" {
        pose.apply(&goal)
    } else {
        goal
    };
    let goal_error_mm = (run.x - goal).norm();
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
    }
}

/// How a phase ended.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Ending {
    Contact(Vec3),
    Other,
}

struct Run<'w> {
    world: &'w World,
    scene: Scene,
    pose: Pose,
    chance: Chance,
    character: Character,
    stiffness: Matrix3<f64>,
    dt: f64,
    t: f64,
    /// True sphere centre and hand reference, world frame.
    x: Vec3,
    h: Vec3,
    last: Option<StepResult>,
    grip: bool,
    samples: Vec<Sample>,
    labels: Vec<u8>,
    counts: Vec<u8>,
    truth_x: Vec<[f64; 3]>,
    min_clearance: f64,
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
                Ok(e) => ending = e,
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
    fn advance(&mut self, h_new: Vec3, label: u8) {
        let res = self
            .scene
            .settle(self.x, self.h, h_new, &self.stiffness, SUBSTEP_MM);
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
            let e = if noise.position_kind == "gaussian" {
                noise.position_mm * self.chance.gaussian()
            } else {
                self.chance.symmetric(noise.position_mm)
            };
            pos[k] = self.x[k] + e;
            f[k] = force[k] + noise.force_n * self.chance.gaussian();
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

    fn frame(&self, phase: &PhaseSpec) -> Pose {
        if phase.frame == "workpiece" {
            self.pose
        } else {
            Pose {
                rotation: Matrix3::identity(),
                translation: Vec3::zeros(),
            }
        }
    }

    fn touching(&self, group: Option<&str>) -> Option<Vec3> {
        let last = self.last.as_ref()?;
        last.contacts
            .iter()
            .find(|c| {
                c.normal_force_n > FEEL_N
                    && group.is_none_or(|g| self.world.pieces[c.piece].group == g)
            })
            .map(|c| c.normal)
    }

    fn phase(&mut self, p: &PhaseSpec, next_label: u8, before: Ending) -> Result<Ending, String> {
        let frame = self.frame(p);
        let spread = p.via_spread_mm;
        let via: Vec<Vec3> = p
            .via
            .iter()
            .map(|v| {
                let jitter = Vec3::new(
                    self.chance.symmetric(spread[0]),
                    self.chance.symmetric(spread[1]),
                    self.chance.symmetric(spread[2]),
                );
                frame.apply(&Vec3::from(*v)) + jitter
            })
            .collect();
        let group = p.until_group.as_deref();
        let contact_ends = p.until == "contact";
        let start_t = self.t;
        let mut travelled = 0.0;
        let distance = p.distance_mm + self.chance.symmetric(p.distance_spread_mm);
        let mut released = 0;
        let mut seen_contact = false;
        // Returns Some(ending) when the phase's termination holds now.
        let mut check = |run: &mut Run, moved: f64| -> Option<Ending> {
            travelled += moved;
            match p.until.as_str() {
                "contact" => run.touching(group).map(Ending::Contact),
                "distance" => (travelled >= distance).then_some(Ending::Other),
                "release" => {
                    // Only a contact held in this phase can be lost.
                    let touching = run.touching(group).is_some();
                    seen_contact |= touching;
                    released = if touching || !seen_contact {
                        0
                    } else {
                        released + 1
                    };
                    (released >= 2).then_some(Ending::Other)
                }
                _ => None,
            }
        };
        let label_for = |e: &Option<Ending>| match e {
            Some(Ending::Contact(_)) if contact_ends => next_label,
            _ => p.label,
        };

        if p.kind == "path" {
            let mut pts = vec![self.x];
            pts.extend(via.iter().copied());
            let line = Polyline::through(&pts);
            let length = line.length_mm();
            let peak = p.speed_mm_per_s * self.character.speed_factor;
            let duration = (1.875 * length / peak).max(self.dt);
            let wiggle = p.wiggle_mm * self.chance.uniform(0.3, 1.0);
            let wavelength = self.chance.uniform(60.0, 160.0);
            let wphase = self.chance.uniform(0.0, std::f64::consts::TAU);
            let pause_at = self
                .chance
                .chance(0.3)
                .then(|| self.chance.uniform(0.25, 0.75));
            let mut pause_left = self.chance.uniform(0.2, 0.5);
            let mut u = 0.0;
            while u < 1.0 {
                let wob = self.character.speed_at(self.t) / self.character.speed_factor;
                if pause_at.is_some_and(|a| u >= a) && pause_left > 0.0 {
                    pause_left -= self.dt;
                } else {
                    u = (u + wob * self.dt / duration).min(1.0);
                }
                let s = length * minimum_jerk(u);
                let (point, tangent) = line.at(s);
                let side = side_of(&tangent);
                let envelope = (std::f64::consts::PI * s / length.max(1e-9)).sin();
                let w = wiggle * envelope * (std::f64::consts::TAU * s / wavelength + wphase).sin();
                let before_x = self.x;
                let end = {
                    self.advance(point + side * w, p.label);
                    check(self, (self.x - before_x).norm())
                };
                if let Some(e) = end {
                    self.relabel(label_for(&Some(e)));
                    return Ok(e);
                }
                if self.t - start_t > PHASE_TIMEOUT_S {
                    return Err("timed out".into());
                }
            }
            return Ok(Ending::Other);
        }

        // A `move`: optional bounce, hesitation while the push builds up,
        // then constant-speed motion of the hand reference.
        let k = self.character.stiffness_n_per_mm;
        let push_dir_jitter = rotation_xyz_deg([
            self.chance.symmetric(3.0),
            self.chance.symmetric(3.0),
            self.chance.symmetric(3.0),
        ]);
        let push = frame.rotation * (push_dir_jitter * Vec3::from(p.push_n));
        // The hand moves across the intended push direction (the surface
        // normal, or between the normals of an edge), not across the
        // jittered one: the human keeps the force up, so the reference
        // does not drift off the surface.
        let push_axis = (frame.rotation * Vec3::from(p.push_n)).try_normalize(1e-9);
        let mut direction = p
            .direction
            .map(|d| frame.rotation * Vec3::from(d).normalize());
        if let (Some(d), Some(n)) = (direction, push_axis) {
            // A small turn of the intended direction about the push axis:
            // inconsistency that no misalignment explains.
            let turn = nalgebra::Rotation3::from_axis_angle(
                &nalgebra::Unit::new_normalize(n),
                self.chance.symmetric(1.0).to_radians(),
            );
            direction = Some(turn * d);
        }
        if let (true, Ending::Contact(normal)) = (p.bounce, before) {
            if self.chance.chance(0.5) {
                let lift = self.chance.uniform(1.5, 3.0);
                let n = self.chance.int(2, 4);
                let top = self.x + normal * lift;
                for _ in 0..n {
                    self.advance(top, p.label);
                }
            }
        }
        let hesitate = self
            .chance
            .uniform(p.hesitate_s[0], p.hesitate_s[1])
            .max(0.15);
        let pause_at = self
            .chance
            .chance(0.25)
            .then(|| self.chance.uniform(0.5, 2.5));
        let pause_len = self.chance.uniform(0.3, 0.7);
        let offset0 = self.h - self.x;
        let mut base = self.x;
        let mut via_index = 0;
        let mut via_from = self.x;
        // Heading: the phase direction, or towards the next via point, or
        // past the last via point the last heading.
        let mut last_d = direction.unwrap_or_else(Vec3::zeros);
        let mut moving_t = 0.0;
        loop {
            let since = self.t - start_t;
            let ramp = (since / hesitate).min(1.0);
            let push_now = push * self.character.force_at(self.t) / k;
            let offset = offset0 * (1.0 - ramp) + push_now * ramp;
            if ramp >= 1.0 {
                let paused = pause_at.is_some_and(|a| moving_t >= a && moving_t < a + pause_len);
                let speed = if paused {
                    0.0
                } else {
                    p.speed_mm_per_s * self.character.speed_at(self.t)
                };
                moving_t += self.dt;
                let mut d = last_d;
                if via_index < via.len() {
                    while via_index < via.len() {
                        let target = via[via_index];
                        let mut to = target - self.x;
                        if let Some(n) = push_axis {
                            to -= n * n.dot(&to);
                        }
                        // Passed when close, or beyond it along the leg.
                        let leg = target - via_from;
                        if to.norm() >= 3.0 && leg.dot(&to) > 0.0 {
                            d = to.normalize();
                            break;
                        }
                        via_from = target;
                        via_index += 1;
                        if let Some(n) = push_axis {
                            let l = leg - n * n.dot(&leg);
                            d = l.try_normalize(1e-9).unwrap_or(d);
                        }
                    }
                    if via_index >= via.len() && p.until == "end" {
                        return Ok(Ending::Other);
                    }
                }
                last_d = d;
                base += d * speed * self.dt;
            }
            let before_x = self.x;
            self.advance(base + offset, p.label);
            let end = check(self, (self.x - before_x).norm());
            if let Some(e) = end {
                self.relabel(label_for(&Some(e)));
                return Ok(e);
            }
            if self.t - start_t > PHASE_TIMEOUT_S {
                return Err("timed out".into());
            }
        }
    }

    fn relabel(&mut self, label: u8) {
        if let Some(l) = self.labels.last_mut() {
            *l = label;
        }
    }
}

/// A unit vector across the direction of travel for wiggles: horizontal
/// when the path is not vertical.
fn side_of(tangent: &Vec3) -> Vec3 {
    tangent
        .cross(&Vec3::z())
        .try_normalize(0.1)
        .unwrap_or_else(|| tangent.cross(&Vec3::x()).normalize())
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
