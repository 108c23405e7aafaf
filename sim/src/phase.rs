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
use crate::path::{minimum_jerk, Polyline};
use crate::task::PhaseSpec;

impl Run<'_> {
    pub(crate) fn phase(
        &mut self,
        p: &PhaseSpec,
        next_label: u8,
        before: Ending,
    ) -> Result<Ending, String> {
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
        // The new contact, once felt: when its reaction is over (s).
        let mut felt: Option<(f64, Ending)> = None;
        // Returns Some(ending) when the phase's termination holds now.
        let mut check = |run: &mut Run, moved: f64| -> Option<Ending> {
            travelled += moved;
            match p.until.as_str() {
                "contact" => {
                    // The human goes on as before for a reaction time after
                    // the touch (human.rs), pressing into what it met; the
                    // part is in the new contact state from the touch on.
                    if felt.is_none() {
                        felt = run.touching(group).map(|normal| {
                            let at = run.x;
                            (
                                run.t + run.chance.reaction_s(),
                                Ending::Contact { normal, at },
                            )
                        });
                    }
                    let (over_t, ending) = felt?;
                    run.relabel(next_label);
                    (run.t >= over_t - 1e-9).then_some(ending)
                }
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
            Some(Ending::Contact { .. }) if contact_ends => next_label,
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
        let sweep = direction
            .filter(|_| p.push_sweep_deg > 0.0)
            .map(|axis| Sweep::draw(&mut self.chance, axis, p.push_sweep_deg));
        if let (Some(d), Some(n)) = (direction, push_axis) {
            // A small turn of the intended direction about the push axis:
            // inconsistency that no misalignment explains.
            let turn = nalgebra::Rotation3::from_axis_angle(
                &nalgebra::Unit::new_normalize(n),
                self.chance.symmetric(1.0).to_radians(),
            );
            direction = Some(turn * d);
        }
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
        let hesitate = self
            .chance
            .uniform(p.hesitate_s[0], p.hesitate_s[1])
            .max(0.15);
        let pause_at = self
            .chance
            .chance(0.25)
            .then(|| self.chance.uniform(0.5, 2.5));
        let pause_len = self.chance.uniform(0.3, 0.7);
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
        let mut via_index = 0;
        let mut via_from = self.x;
        // Heading: the phase direction, or towards the next via point, or
        // past the last via point the last heading.
        let mut last_d = direction.unwrap_or_else(Vec3::zeros);
        let mut moving_t = 0.0;
        // A demonstrator who stops at a distance it knows slows down into it
        // (thesis §5.3: for a type 2 termination "the speed of the
        // demonstrator's reference trajectory will drop"): constant
        // deceleration over the last `brake_s`, v² ∝ the distance left.
        let brake_s = (p.until == "distance").then(|| self.chance.uniform(0.2, 0.4));
        let mut progress = 0.0;
        loop {
            let since = self.t - start_t;
            let ramp = (since / hesitate).min(1.0);
            let push_t = sweep.as_ref().map_or(push, |w| w.at(since) * push);
            let push_now = push_t * self.character.force_at(self.t) / k;
            let offset = offset0 * (1.0 - ramp) + push_now * ramp;
            if ramp >= 1.0 {
                let paused = pause_at.is_some_and(|a| moving_t >= a && moving_t < a + pause_len);
                let cruise = p.speed_mm_per_s * self.character.speed_at(self.t);
                let braking = brake_s.map_or(1.0, |t_b| {
                    let left = (distance - progress).max(0.0);
                    (left / (0.5 * cruise * t_b)).sqrt().clamp(0.1, 1.0)
                });
                let speed = if paused { 0.0 } else { cruise * braking };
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
            progress += (self.x - before_x).norm();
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
    fn draw(chance: &mut crate::human::Chance, axis: Vec3, max_deg: f64) -> Sweep {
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
