//! One task phase of the simulated human: a free `path` through via points
//! (minimum-jerk, wiggles, an occasional pause) or a `move` at constant
//! speed (a possible bounce off the contact that started it, hesitation
//! while the push builds up, pauses, steering through via points), ended by
//! the phase's termination: new contact (thesis type 1), distance (type 2),
//! loss of contact, or the last via point.
//!
//! As the thesis models the demonstrator at the end of a subtask (§5.3,
//! eq. 5.2–5.3), the hand goes on at its reference speed for a reaction
//! time after it feels a new contact (human.rs), pressing into it, and
//! slows into a distance it knows. The labels change at the touch (the
//! contact state); the next phase starts at the response.

use crate::demonstrator::{Ending, Run, PHASE_TIMEOUT_S};
use crate::geometry::{rotation_xyz_deg, Vec3};
use crate::human::Chance;
use crate::path::{minimum_jerk, Polyline};
use crate::task::{PhaseKind, PhaseSpec, Until};
use crate::world::Pose;

/// A phase that did not end within [`PHASE_TIMEOUT_S`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) struct TimedOut;

impl std::fmt::Display for TimedOut {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str("timed out")
    }
}

impl Run<'_> {
    /// The spread of phase `p`'s via points before its last: a free path's
    /// scaled by the world's variability, a `move`'s as written (contact
    /// routes are bound by the workpiece).
    fn route_spread(&self, p: &PhaseSpec) -> [f64; 3] {
        let v = match p.kind {
            PhaseKind::Path => self.world.spec.variability,
            PhaseKind::Move => 1.0,
        };
        p.via_spread_mm.map(|s| s * v)
    }

    /// Performs phase `p` after a phase that ended `before`; `next_label`
    /// labels the samples from a new contact that ends it on.
    pub(crate) fn phase(
        &mut self,
        p: &PhaseSpec,
        next_label: u8,
        before: Ending,
    ) -> Result<Ending, TimedOut> {
        let frame = self.frame(p);
        let route = self.route_spread(p);
        let last = p.via.len().saturating_sub(1);
        let via: Vec<Vec3> = p
            .via
            .iter()
            .enumerate()
            .map(|(k, v)| {
                // Where the path ends the human aims as before; the route
                // to it varies with the world's variability.
                let spread = if k == last { p.via_spread_mm } else { route };
                let jitter = Vec3::new(
                    self.chance.symmetric(spread[0]),
                    self.chance.symmetric(spread[1]),
                    self.chance.symmetric(spread[2]),
                );
                frame.apply(&Vec3::from(*v)) + jitter
            })
            .collect();
        let start_t = self.t;
        let mut end = Termination::draw(&mut self.chance, p, next_label);
        match p.kind {
            PhaseKind::Path => self.follow_path(p, &via, &mut end, start_t),
            PhaseKind::Move => self.push_move(p, &frame, via, before, &mut end, start_t),
        }
    }

    /// A free `path` through `via`: minimum jerk along the polyline, a
    /// wiggle across it and an occasional pause.
    fn follow_path(
        &mut self,
        p: &PhaseSpec,
        via: &[Vec3],
        end: &mut Termination,
        start_t: f64,
    ) -> Result<Ending, TimedOut> {
        let mut pts = vec![self.x];
        pts.extend(via.iter().copied());
        let line = Polyline::through(&pts);
        let length = line.length_mm();
        let peak = p.speed_mm_per_s * self.character.speed_factor;
        let duration = (1.875 * length / peak).max(self.dt);
        let wiggle = Wiggle::draw(&mut self.chance, p.wiggle_mm * self.world.spec.variability);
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
            let before_x = self.x;
            self.advance(point + wiggle.across(s, length, &tangent), p.label);
            if let Some(e) = self.end_of_sample(end, before_x, start_t)? {
                return Ok(e);
            }
        }
        Ok(Ending::Other)
    }

    /// A `move`: optional bounce, hesitation while the push builds up,
    /// then constant-speed motion of the hand reference along the
    /// direction or through `via`, slowing into a known distance.
    fn push_move(
        &mut self,
        p: &PhaseSpec,
        frame: &Pose,
        via: Vec<Vec3>,
        before: Ending,
        end: &mut Termination,
        start_t: f64,
    ) -> Result<Ending, TimedOut> {
        let k = self.character.stiffness_n_per_mm;
        let aim = Aim::draw(&mut self.chance, p, frame);
        self.bounce(p, before);
        let pace = Pace::draw(&mut self.chance, p);
        // After a new contact the hand eases back from its press to where
        // the contact was felt while the new push builds up: pressing on for
        // the reaction time may have slid the part along a surface (down
        // the ramp into the obtuse corner it slides along the floor, off
        // the ramp), and the demonstrator means to move on from the contact.
        let mut base = match before {
            Ending::Contact { at, .. } => at,
            Ending::Other => self.x,
        };
        let offset0 = self.h - base;
        let mut steering = Steering {
            via,
            next: 0,
            from: self.x,
            heading: aim.direction.unwrap_or_else(Vec3::zeros),
            push_axis: aim.push_axis,
        };
        let mut moving_t = 0.0;
        let mut progress = 0.0;
        loop {
            let since = self.t - start_t;
            let ramp = (since / pace.hesitate_s).min(1.0);
            let push_t = aim
                .sweep
                .as_ref()
                .map_or(aim.push, |w| w.at(since) * aim.push);
            let push_now = push_t * self.character.force_at(self.t) / k;
            let offset = offset0 * (1.0 - ramp) + push_now * ramp;
            if ramp >= 1.0 {
                let cruise = p.speed_mm_per_s * self.character.speed_at(self.t);
                let speed = pace.speed_mm_s(cruise, moving_t, end.distance_mm - progress);
                moving_t += self.dt;
                if steering.steer(self.x) && p.until == Until::End {
                    return Ok(Ending::Other);
                }
                base += steering.heading * speed * self.dt;
            }
            let before_x = self.x;
            self.advance(base + offset, p.label);
            progress += (self.x - before_x).norm();
            if let Some(e) = self.end_of_sample(end, before_x, start_t)? {
                return Ok(e);
            }
        }
    }

    /// After a contact that ended the previous phase the part may bounce:
    /// lift off and land again within 0.3 s (§4.4).
    fn bounce(&mut self, p: &PhaseSpec, before: Ending) {
        if let (true, Ending::Contact { normal, .. }) = (p.bounce, before) {
            if self.chance.chance(0.5) {
                let lift = self.chance.uniform(1.5, 3.0);
                let n = self.chance.int(2, 4);
                let top = self.x + normal * lift;
                for _ in 0..n {
                    self.advance(top, p.label);
                }
            }
        }
    }

    /// After a sample from `before_x`: the phase's ending if its
    /// termination holds (the sample relabelled), or the timeout.
    fn end_of_sample(
        &mut self,
        end: &mut Termination,
        before_x: Vec3,
        start_t: f64,
    ) -> Result<Option<Ending>, TimedOut> {
        if let Some(e) = end.check(self, (self.x - before_x).norm()) {
            self.relabel(end.label_for(&e));
            return Ok(Some(e));
        }
        if self.t - start_t > PHASE_TIMEOUT_S {
            return Err(TimedOut);
        }
        Ok(None)
    }
}

/// A phase's termination test and what it remembers between samples.
struct Termination<'p> {
    until: Until,
    group: Option<&'p str>,
    label: u8,
    next_label: u8,
    /// How far a `distance` phase goes in this demonstration, mm.
    distance_mm: f64,
    travelled_mm: f64,
    /// Samples without the contact since it was last held (`release`).
    released: u32,
    seen_contact: bool,
    /// The new contact, once felt: when its reaction is over (s).
    felt: Option<(f64, Ending)>,
}

impl<'p> Termination<'p> {
    fn draw(chance: &mut Chance, p: &'p PhaseSpec, next_label: u8) -> Termination<'p> {
        Termination {
            until: p.until,
            group: p.until_group.as_deref(),
            label: p.label,
            next_label,
            distance_mm: p.distance_mm + chance.symmetric(p.distance_spread_mm),
            travelled_mm: 0.0,
            released: 0,
            seen_contact: false,
            felt: None,
        }
    }

    /// Some(ending) when the termination holds after a sample that moved
    /// the part `moved_mm`.
    fn check(&mut self, run: &mut Run, moved_mm: f64) -> Option<Ending> {
        self.travelled_mm += moved_mm;
        match self.until {
            Until::Contact => {
                // The human goes on as before for a reaction time after
                // the touch (human.rs), pressing into what it met; the
                // part is in the new contact state from the touch on.
                if self.felt.is_none() {
                    self.felt = run.touching(self.group).map(|normal| {
                        let at = run.x;
                        (
                            run.t + run.chance.reaction_s(),
                            Ending::Contact { normal, at },
                        )
                    });
                }
                let (over_t, ending) = self.felt?;
                run.relabel(self.next_label);
                (run.t >= over_t - 1e-9).then_some(ending)
            }
            Until::Distance => (self.travelled_mm >= self.distance_mm).then_some(Ending::Other),
            Until::Release => {
                // Only a contact held in this phase can be lost.
                let touching = run.touching(self.group).is_some();
                self.seen_contact |= touching;
                self.released = if touching || !self.seen_contact {
                    0
                } else {
                    self.released + 1
                };
                (self.released >= 2).then_some(Ending::Other)
            }
            Until::End => None,
        }
    }

    /// The label of the phase's last sample: a new contact that ends the
    /// phase is already the next state.
    fn label_for(&self, e: &Ending) -> u8 {
        match e {
            Ending::Contact { .. } if self.until == Until::Contact => self.next_label,
            _ => self.label,
        }
    }
}

/// The side-to-side wiggle of a free path, zero at both ends.
struct Wiggle {
    amplitude_mm: f64,
    wavelength_mm: f64,
    phase: f64,
}

impl Wiggle {
    fn draw(chance: &mut Chance, max_mm: f64) -> Wiggle {
        Wiggle {
            amplitude_mm: max_mm * chance.uniform(0.3, 1.0),
            wavelength_mm: chance.uniform(60.0, 160.0),
            phase: chance.uniform(0.0, std::f64::consts::TAU),
        }
    }

    /// The offset at arc length `s` of a path `length` long.
    fn across(&self, s: f64, length: f64, tangent: &Vec3) -> Vec3 {
        let side = side_of(tangent);
        let envelope = (std::f64::consts::PI * s / length.max(1e-9)).sin();
        let w = self.amplitude_mm
            * envelope
            * (std::f64::consts::TAU * s / self.wavelength_mm + self.phase).sin();
        side * w
    }
}

/// Where a `move` goes and pushes, with this demonstration's errors.
struct Aim {
    push: Vec3,
    /// The intended push direction: the hand moves across it, not across
    /// the jittered one (the human keeps the force up, so the reference
    /// does not drift off the surface).
    push_axis: Option<Vec3>,
    direction: Option<Vec3>,
    sweep: Option<Sweep>,
}

impl Aim {
    fn draw(chance: &mut Chance, p: &PhaseSpec, frame: &Pose) -> Aim {
        let push_dir_jitter = rotation_xyz_deg([
            chance.symmetric(3.0),
            chance.symmetric(3.0),
            chance.symmetric(3.0),
        ]);
        let push = frame.rotation * (push_dir_jitter * Vec3::from(p.push_n));
        let push_axis = (frame.rotation * Vec3::from(p.push_n)).try_normalize(1e-9);
        let mut direction = p
            .direction
            .map(|d| frame.rotation * Vec3::from(d).normalize());
        let sweep = direction
            .filter(|_| p.push_sweep_deg > 0.0)
            .map(|axis| Sweep::draw(chance, axis, p.push_sweep_deg));
        if let (Some(d), Some(n)) = (direction, push_axis) {
            // A small turn of the intended direction about the push axis:
            // inconsistency that no misalignment explains.
            let turn = nalgebra::Rotation3::from_axis_angle(
                &nalgebra::Unit::new_normalize(n),
                chance.symmetric(1.0).to_radians(),
            );
            direction = Some(turn * d);
        }
        Aim {
            push,
            push_axis,
            direction,
            sweep,
        }
    }
}

/// The timing of a `move`: hesitation, an occasional pause, braking.
struct Pace {
    hesitate_s: f64,
    pause_at_s: Option<f64>,
    pause_s: f64,
    /// A demonstrator who stops at a distance it knows slows down into it
    /// (thesis §5.3: for a type 2 termination "the speed of the
    /// demonstrator's reference trajectory will drop"): constant
    /// deceleration over the last `brake_s`, v² ∝ the distance left.
    brake_s: Option<f64>,
}

impl Pace {
    fn draw(chance: &mut Chance, p: &PhaseSpec) -> Pace {
        let hesitate_s = chance.uniform(p.hesitate_s[0], p.hesitate_s[1]).max(0.15);
        let pause_at_s = chance.chance(0.25).then(|| chance.uniform(0.5, 2.5));
        let pause_s = chance.uniform(0.3, 0.7);
        let brake_s = (p.until == Until::Distance).then(|| chance.uniform(0.2, 0.4));
        Pace {
            hesitate_s,
            pause_at_s,
            pause_s,
            brake_s,
        }
    }

    /// The hand's speed at `cruise` after moving `moving_t` s with
    /// `left_mm` of a known distance to go.
    fn speed_mm_s(&self, cruise: f64, moving_t: f64, left_mm: f64) -> f64 {
        let paused = self
            .pause_at_s
            .is_some_and(|a| moving_t >= a && moving_t < a + self.pause_s);
        let braking = self.brake_s.map_or(1.0, |t_b| {
            let left = left_mm.max(0.0);
            (left / (0.5 * cruise * t_b)).sqrt().clamp(0.1, 1.0)
        });
        if paused {
            0.0
        } else {
            cruise * braking
        }
    }
}

/// The heading of a `move` through via points: towards the next one not
/// yet passed, across the push axis; past the last, the last heading.
struct Steering {
    via: Vec<Vec3>,
    next: usize,
    from: Vec3,
    heading: Vec3,
    push_axis: Option<Vec3>,
}

impl Steering {
    /// Updates the heading from the part at `x`; true when this step
    /// passed the last via point.
    fn steer(&mut self, x: Vec3) -> bool {
        if self.next >= self.via.len() {
            return false;
        }
        let mut d = self.heading;
        while self.next < self.via.len() {
            let target = self.via[self.next];
            let mut to = target - x;
            if let Some(n) = self.push_axis {
                to -= n * n.dot(&to);
            }
            // Passed when close, or beyond it along the leg.
            let leg = target - self.from;
            if to.norm() >= 3.0 && leg.dot(&to) > 0.0 {
                d = to.normalize();
                break;
            }
            self.from = target;
            self.next += 1;
            if let Some(n) = self.push_axis {
                let l = leg - n * n.dot(&leg);
                d = l.try_normalize(1e-9).unwrap_or(d);
            }
        }
        self.heading = d;
        self.next >= self.via.len()
    }
}

/// The swing of the push direction inside an edge's constraint cone (thesis
/// Fig. 3.13): the constraint holds the motion on the edge whatever the
/// push, so the demonstrator's force direction wanders while v̂ stays
/// constant, which is what tells two constraints from one (§3.4.2).
struct Sweep {
    axis: nalgebra::Unit<Vec3>,
    amplitude_rad: f64,
    period_s: f64,
    phase: f64,
}

impl Sweep {
    fn draw(chance: &mut Chance, axis: Vec3, max_deg: f64) -> Sweep {
        Sweep {
            axis: nalgebra::Unit::new_normalize(axis),
            amplitude_rad: (max_deg * chance.uniform(0.75, 1.0)).to_radians(),
            // Shorter than the shortest edge state (about 1.3 s), so every
            // demonstration swings through most of its range.
            period_s: chance.uniform(0.8, 1.5),
            phase: chance.uniform(0.0, std::f64::consts::TAU),
        }
    }

    /// The rotation of the push `since_s` into the phase.
    fn at(&self, since_s: f64) -> nalgebra::Rotation3<f64> {
        let w = std::f64::consts::TAU * since_s / self.period_s + self.phase;
        nalgebra::Rotation3::from_axis_angle(&self.axis, self.amplitude_rad * w.sin())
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
