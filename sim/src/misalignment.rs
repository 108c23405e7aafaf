//! Where a workpiece lies: per-axis intervals of misalignment about the
//! world's nominal workpiece pose, and the one draw from them that the
//! demonstrator, the simulated robot and the evaluation's trials share.

use crate::world::{PoseSpec, World};
use phd_demo::Misalignment;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// Per-axis intervals of misalignment, relative to the world's nominal
/// workpiece pose.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MisalignmentRange {
    pub low: Misalignment,
    pub high: Misalignment,
}

impl MisalignmentRange {
    /// ± `range` on every axis.
    pub fn symmetric(range: &PoseSpec) -> MisalignmentRange {
        // 0 − v rather than −v: an axis that does not vary draws +0, never
        // a `-0` in the reports.
        let negated = |v: f64| 0.0 - v;
        MisalignmentRange {
            low: Misalignment {
                translation_mm: range.translation_mm.map(negated),
                rotation_deg: range.rotation_deg.map(negated),
            },
            high: Misalignment {
                translation_mm: range.translation_mm,
                rotation_deg: range.rotation_deg,
            },
        }
    }

    /// ± the world's misalignment ranges (`[workpiece.misalignment]`).
    pub fn of_world(world: &World) -> MisalignmentRange {
        MisalignmentRange::symmetric(&world.spec.workpiece.misalignment)
    }

    /// The smallest per-axis intervals holding every misalignment (None
    /// for none). The thesis's analysis holds for misalignment no larger
    /// than the demonstrations saw, measured from their mean (§3.4): a
    /// symmetric ± of the largest would reach beyond what was shown.
    pub fn spanned(ms: &[Misalignment]) -> Option<MisalignmentRange> {
        let first = *ms.first()?;
        let mut r = MisalignmentRange {
            low: first,
            high: first,
        };
        for m in ms {
            for i in 0..3 {
                r.low.translation_mm[i] = r.low.translation_mm[i].min(m.translation_mm[i]);
                r.high.translation_mm[i] = r.high.translation_mm[i].max(m.translation_mm[i]);
                r.low.rotation_deg[i] = r.low.rotation_deg[i].min(m.rotation_deg[i]);
                r.high.rotation_deg[i] = r.high.rotation_deg[i].max(m.rotation_deg[i]);
            }
        }
        Some(r)
    }

    /// A misalignment uniform in the intervals, from `seed` (the trials'
    /// and the simulated robot's draw).
    pub fn draw(&self, seed: u64) -> Misalignment {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        self.draw_with(|lo, hi| {
            if hi > lo {
                rng.random_range(lo..=hi)
            } else {
                lo
            }
        })
    }

    /// A misalignment whose every axis is `pick(low, high)`, in the order
    /// translation x, y, z then rotation x, y, z: for a caller that draws
    /// from a stream of its own (the demonstrator's).
    pub fn draw_with(&self, mut pick: impl FnMut(f64, f64) -> f64) -> Misalignment {
        let mut m = Misalignment::default();
        for i in 0..3 {
            m.translation_mm[i] = pick(self.low.translation_mm[i], self.high.translation_mm[i]);
        }
        for i in 0..3 {
            m.rotation_deg[i] = pick(self.low.rotation_deg[i], self.high.rotation_deg[i]);
        }
        m
    }

    /// Whether `m` lies in the intervals.
    pub fn contains(&self, m: &Misalignment) -> bool {
        (0..3).all(|i| {
            (self.low.translation_mm[i]..=self.high.translation_mm[i])
                .contains(&m.translation_mm[i])
                && (self.low.rotation_deg[i]..=self.high.rotation_deg[i])
                    .contains(&m.rotation_deg[i])
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn range() -> MisalignmentRange {
        MisalignmentRange {
            low: Misalignment {
                translation_mm: [-3.0, 1.0, 0.0],
                rotation_deg: [-10.0, 0.0, 2.0],
            },
            high: Misalignment {
                translation_mm: [5.0, 2.0, 0.0],
                rotation_deg: [10.0, 0.0, 2.5],
            },
        }
    }

    /// Deterministic per seed; each axis stays in its interval and is
    /// uniform there: over 4000 seeds every tenth of an interval holds
    /// 400 ± 4.5σ draws (σ = √(4000 · 0.1 · 0.9) ≈ 19), and the mean and
    /// variance are the uniform law's (lo + hi)/2 and (hi − lo)²/12.
    #[test]
    fn the_draw_is_uniform_in_its_bounds_and_deterministic_per_seed() {
        let r = range();
        assert_eq!(r.draw(7), r.draw(7));
        assert_ne!(r.draw(7), r.draw(8));
        let n = 4000;
        let draws: Vec<Misalignment> = (0..n).map(|s| r.draw(s as u64)).collect();
        assert!(draws.iter().all(|m| r.contains(m)));
        let axis = |m: &Misalignment, i: usize| {
            if i < 3 {
                m.translation_mm[i]
            } else {
                m.rotation_deg[i - 3]
            }
        };
        for i in 0..6 {
            let (lo, hi) = (axis(&r.low, i), axis(&r.high, i));
            let xs: Vec<f64> = draws.iter().map(|m| axis(m, i)).collect();
            if hi == lo {
                assert!(xs
                    .iter()
                    .all(|&x| x == lo && x.is_sign_positive() == lo.is_sign_positive()));
                continue;
            }
            let mut bins = [0usize; 10];
            for &x in &xs {
                bins[(((x - lo) / (hi - lo) * 10.0) as usize).min(9)] += 1;
            }
            assert!(
                bins.iter().all(|&b| (b as f64 - 400.0).abs() < 4.5 * 19.0),
                "{i}: {bins:?}"
            );
            let mean = xs.iter().sum::<f64>() / n as f64;
            let var = xs.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / n as f64;
            let width = hi - lo;
            assert!((mean - (lo + hi) / 2.0).abs() < 5.0 * width / (12.0 * n as f64).sqrt());
            assert!(
                (var / (width * width / 12.0) - 1.0).abs() < 0.1,
                "{i}: {var}"
            );
        }
    }

    #[test]
    fn a_symmetric_range_of_zero_draws_positive_zero() {
        let r = MisalignmentRange::symmetric(&PoseSpec {
            translation_mm: [2.0, 0.0, 0.0],
            rotation_deg: [0.0; 3],
        });
        let m = r.draw(3);
        assert!(m.translation_mm[0].abs() <= 2.0);
        assert!(m.translation_mm[1] == 0.0 && m.translation_mm[1].is_sign_positive());
        assert!(m.rotation_deg.iter().all(|v| v.is_sign_positive()));
    }

    #[test]
    fn the_spanned_range_is_the_smallest_holding_all() {
        let a = range().draw(1);
        let b = range().draw(2);
        let s = MisalignmentRange::spanned(&[a, b]).expect("two");
        assert!(s.contains(&a) && s.contains(&b));
        assert_eq!(
            s.low.translation_mm[0],
            a.translation_mm[0].min(b.translation_mm[0])
        );
        assert!(MisalignmentRange::spanned(&[]).is_none());
    }
}
