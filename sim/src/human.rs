//! Per-demonstration character of the simulated human: how this
//! demonstration differs from the others (speed, force, stiffness of the
//! arm, where the via points fall) and the random source for the small
//! things (pauses, bounces, hesitation). Deterministic for a seed.

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// Range of the reaction to a new contact, s (see [`Chance::reaction_s`]).
pub const REACTION_S: [f64; 2] = [0.15, 0.25];

/// Random source of one demonstration.
#[derive(Debug, Clone)]
pub struct Chance {
    rng: ChaCha8Rng,
}

impl Chance {
    /// Independent streams per (seed, demonstration index).
    pub fn new(seed: u64, index: usize) -> Chance {
        let mixed = seed.wrapping_mul(0x9E37_79B9_7F4A_7C15).rotate_left(17)
            ^ (index as u64).wrapping_mul(0xD1B5_4A32_D192_ED03);
        Chance {
            rng: ChaCha8Rng::seed_from_u64(mixed),
        }
    }

    /// Uniform in [lo, hi] (lo == hi allowed).
    pub fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.rng.random::<f64>()
    }

    /// Uniform in ±half.
    pub fn symmetric(&mut self, half: f64) -> f64 {
        self.uniform(-half, half)
    }

    pub fn chance(&mut self, p: f64) -> bool {
        self.rng.random::<f64>() < p
    }

    /// Integer uniform in lo..=hi.
    pub fn int(&mut self, lo: usize, hi: usize) -> usize {
        lo + (self.rng.random::<f64>() * (hi - lo + 1) as f64) as usize % (hi - lo + 1)
    }

    /// The time from feeling a new contact to acting on it, s. Until then
    /// the hand goes on as it moved, so the force into the contact grows as
    /// K v_ref t: the model of thesis §5.3 (eq. 5.2, 5.3), whose
    /// termination region runs from the touch to this response. Simple
    /// reaction times of adults to a touch or a sound are 0.15–0.22 s
    /// (sensory and neural transmission ~0.03 s, central processing
    /// 0.07–0.09 s, muscle 0.03–0.04 s; Laming 1968: ~0.22 s); a blindfolded
    /// demonstrator who must also choose the next motion is no faster.
    pub fn reaction_s(&mut self) -> f64 {
        self.uniform(REACTION_S[0], REACTION_S[1])
    }

    /// Standard normal (Box–Muller).
    pub fn gaussian(&mut self) -> f64 {
        let u1 = self.rng.random::<f64>().max(1e-300);
        let u2 = self.rng.random::<f64>();
        (-2.0 * u1.ln()).sqrt() * (std::f64::consts::TAU * u2).cos()
    }
}

/// How this demonstration's human differs from the nominal one.
#[derive(Debug, Clone, Copy)]
pub struct Character {
    /// Arm stiffness, N/mm (thesis App. IV models the hand as a spring too).
    pub stiffness_n_per_mm: f64,
    pub speed_factor: f64,
    pub force_factor: f64,
    /// Amplitude and period of slow speed changes (fraction, seconds).
    pub speed_wobble: f64,
    pub speed_period_s: f64,
    pub speed_phase: f64,
    /// Slow variation of the pushing force (fraction).
    pub force_wobble: f64,
}

impl Character {
    pub fn draw(chance: &mut Chance, nominal_stiffness: f64) -> Character {
        Character {
            stiffness_n_per_mm: nominal_stiffness * chance.uniform(0.85, 1.15),
            speed_factor: chance.uniform(0.8, 1.2),
            force_factor: chance.uniform(0.85, 1.2),
            speed_wobble: chance.uniform(0.05, 0.2),
            speed_period_s: chance.uniform(1.2, 3.0),
            speed_phase: chance.uniform(0.0, std::f64::consts::TAU),
            force_wobble: chance.uniform(0.03, 0.12),
        }
    }

    /// Speed multiplier at time t.
    pub fn speed_at(&self, t_s: f64) -> f64 {
        let w = std::f64::consts::TAU * t_s / self.speed_period_s + self.speed_phase;
        self.speed_factor * (1.0 + self.speed_wobble * w.sin())
    }

    /// Force multiplier at time t.
    pub fn force_at(&self, t_s: f64) -> f64 {
        let w = std::f64::consts::TAU * t_s / (1.7 * self.speed_period_s) + 2.0 * self.speed_phase;
        self.force_factor * (1.0 + self.force_wobble * w.sin())
    }
}
