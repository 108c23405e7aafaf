//! The two readings of a contact state (thesis §3.4.4, §3.4.5): as one
//! constraint surface (nominal normal, misalignment, paths on the detected
//! surface for X_A, eq. 3.15) and as two (nominal edge direction,
//! misalignment, the force-direction band F_A, eq. 3.20–3.21).

use nalgebra::Vector3;

use super::configuration::DemoConfigurationTest;
use super::forces::{surface_normal, ContactSample};
use super::misalignment::{self as mis, DemoMisalignment, SurfaceFrame};
use super::state::{ContactOptions, StateSamples};

/// One demonstration's path on the detected surface (eq. 3.15), for X_A.
#[derive(Debug, Clone, PartialEq)]
pub struct SurfacePath {
    pub demo: String,
    /// (x', z') of every sample, mm, starting at the origin.
    pub points_mm: Vec<[f64; 2]>,
    /// RMS of y' about its mean (distance off the detected surface), mm:
    /// position noise only when the detected surface is right.
    pub off_surface_rms_mm: f64,
}

/// The state read as one constraint surface (§3.4.4).
#[derive(Debug, Clone, PartialEq)]
pub struct OneSurfaceView {
    pub frame: SurfaceFrame,
    /// f̂_cⁿ (eq. 3.9), world frame.
    pub nominal_normal: Vector3<f64>,
    pub misalignments: Vec<DemoMisalignment>,
    pub phi_max_rad: f64,
    /// d: largest distance from the state's start on the surface, mm.
    pub d_mm: f64,
    pub paths: Vec<SurfacePath>,
}

/// F_A: the band of demonstrated force directions θ(s) (eq. 3.21).
#[derive(Debug, Clone, PartialEq)]
pub struct ForceBand {
    /// Bin centres, distance along the motion, mm.
    pub s_mm: Vec<f64>,
    pub theta_min_rad: Vec<f64>,
    pub theta_max_rad: Vec<f64>,
    /// θⁿ in the middle of the directions every bin admits.
    pub nominal_theta_rad: f64,
    /// θ_b: from θⁿ to the nearest band edge.
    pub buffer_angle_rad: f64,
    /// No constant θ lies in every bin's band: θⁿ and θ_b are of the band
    /// over the whole state (its least and greatest θ, §3.4.5).
    pub whole_state: bool,
}

/// The state read as two constraint surfaces (§3.4.5).
#[derive(Debug, Clone, PartialEq)]
pub struct TwoSurfaceView {
    pub frame: SurfaceFrame,
    /// v̂ⁿ (eq. 3.10), world frame.
    pub nominal_direction: Vector3<f64>,
    pub misalignments: Vec<DemoMisalignment>,
    pub phi_max_rad: f64,
    /// d: longest distance along the motion, mm.
    pub d_mm: f64,
    pub force_band: ForceBand,
    /// Nominal force direction θⁿ in the world frame.
    pub nominal_force_direction: Vector3<f64>,
}

pub(crate) fn one_surface_view(
    states: &[StateSamples<'_>],
    pre: &[Vec<ContactSample>],
    tests: &[(String, DemoConfigurationTest)],
    first_guess: Vector3<f64>,
    opts: &ContactOptions,
) -> OneSurfaceView {
    let normals: Vec<Vector3<f64>> = pre
        .iter()
        .zip(tests)
        .map(|(p, (_, t))| {
            let n = surface_normal(p, opts.forces.min_constraint_force_n)
                .or(t.mean_force_direction)
                .unwrap_or(first_guess);
            // The motion lies in the surface. Noise tilts each local v̂ out
            // of it by ε, which tilts f̂_c by ε along v̂ (eq. 3.5–3.6); the
            // principal axis of the whole path is known to σ√(12/K)/L
            // (~0.07° over 170 mm), so the normal is made perpendicular to
            // it: the force keeps what only it knows, the tilt across.
            let u = t.line_direction;
            (n - n.dot(&u) * u).try_normalize(1e-9).unwrap_or(n)
        })
        .collect();
    let nominal_normal = mis::nominal_direction(&normals).unwrap_or(first_guess); // eq. 3.9
                                                                                  // x along the mean displacement over the state (§3.5.1.1: towards the
                                                                                  // point of evaluation).
    let displacement: Vector3<f64> = pre
        .iter()
        .filter_map(|p| Some(p.last()?.position_mm - p.first()?.position_mm))
        .sum();
    let frame = SurfaceFrame::with_normal(nominal_normal, displacement);
    let mut misalignments = Vec::new();
    let mut paths = Vec::new();
    let mut d_mm = 0.0f64;
    for ((state, p), normal) in states.iter().zip(pre).zip(&normals) {
        let m = mis::one_surface(&frame, state.demo, *normal);
        let positions: Vec<Vector3<f64>> = p.iter().map(|s| s.position_mm).collect();
        let local = mis::into_detected_frame(&frame, &m, &positions);
        let points_mm: Vec<[f64; 2]> = local.iter().map(|q| [q.x, q.z]).collect();
        d_mm = points_mm
            .iter()
            .map(|q| q[0].hypot(q[1]))
            .fold(d_mm, f64::max);
        // About the mean: the first sample's own noise offsets every y'.
        let count = local.len().max(1) as f64;
        let mean_y = local.iter().map(|q| q.y).sum::<f64>() / count;
        let rms = (local.iter().map(|q| (q.y - mean_y).powi(2)).sum::<f64>() / count).sqrt();
        paths.push(SurfacePath {
            demo: state.demo.to_string(),
            points_mm,
            off_surface_rms_mm: rms,
        });
        misalignments.push(m);
    }
    let phi_max_rad = misalignments
        .iter()
        .map(|m| m.angle_rad)
        .fold(0.0, f64::max);
    OneSurfaceView {
        frame,
        nominal_normal,
        misalignments,
        phi_max_rad,
        d_mm,
        paths,
    }
}

pub(crate) fn two_surface_view(
    states: &[StateSamples<'_>],
    pre: &[Vec<ContactSample>],
    tests: &[(String, DemoConfigurationTest)],
    nominal_direction: Vector3<f64>,
    nominal_force: Vector3<f64>,
    opts: &ContactOptions,
) -> TwoSurfaceView {
    let frame = SurfaceFrame::with_direction(nominal_direction, nominal_force);
    let min_force = opts.forces.min_constraint_force_n;
    let mut misalignments = Vec::new();
    // Per demonstration: (s along the motion, θ) of every loaded sample.
    let mut angles: Vec<Vec<(f64, f64)>> = Vec::new();
    let mut d_mm = 0.0f64;
    for ((state, p), (_, t)) in states.iter().zip(pre).zip(tests) {
        let m = mis::two_surfaces(&frame, state.demo, t.line_direction);
        let positions: Vec<Vector3<f64>> = p.iter().map(|s| s.position_mm).collect();
        let local = mis::into_detected_frame(&frame, &m, &positions);
        d_mm = local.iter().map(|q| q.x).fold(d_mm, f64::max);
        // At rest the friction is static and of unknown direction, so f_c
        // is not separable (eq. 3.6 needs |v| > 0): the band is of the
        // sliding samples, as the configuration test's f̂_c, unless a
        // demonstration has none.
        let loaded = |moving_only: bool| -> Vec<(f64, f64)> {
            p.iter()
                .zip(&local)
                .filter(|(s, _)| (s.moving || !moving_only) && s.constraint_n.norm() >= min_force)
                .map(|(s, q)| (q.x, mis::force_angle(&frame, &m, s.constraint_n)))
                .collect()
        };
        let sliding = loaded(true);

        angles.push(if sliding.is_empty() {
            loaded(false)
        } else {
            sliding
        });
        misalignments.push(m);
    }
    let phi_max_rad = misalignments
        .iter()
        .map(|m| m.angle_rad)
        .fold(0.0, f64::max);
    let force_band = force_band(&angles, band_bins(&angles, opts.force_band_bins));

    let th = force_band.nominal_theta_rad;
    let nominal_force_direction = th.cos() * frame.y + th.sin() * frame.z;
    TwoSurfaceView {
        frame,
        nominal_direction,
        misalignments,
        phi_max_rad,
        d_mm,
        force_band,
        nominal_force_direction,
    }
}

/// Samples of each demonstration a bin of F_A averages at least: the mean
/// θ of fewer is the force sensor's noise more than the demonstrator's
/// inconsistency (with 3 samples a bin and 5 demonstrations, the band's
/// edges wandered by ±0.2 rad between neighbouring bins, so no constant θ
/// fitted them all).
const SAMPLES_PER_BIN: usize = 8;

/// As many bins as `max`, but no more than the demonstration with the
/// fewest loaded samples fills with [`SAMPLES_PER_BIN`] each.
fn band_bins(angles: &[Vec<(f64, f64)>], max: usize) -> usize {
    let fewest = angles.iter().map(Vec::len).min().unwrap_or(0);
    (fewest / SAMPLES_PER_BIN).clamp(1, max.max(1))
}

/// F_A over the distance every demonstration covers: per bin, the least and
/// greatest of the demonstrations' mean θ (the mean over a bin averages the
/// sensor noise, which is not human inconsistency).
fn force_band(angles: &[Vec<(f64, f64)>], bins: usize) -> ForceBand {
    let reach = angles
        .iter()
        .map(|a| a.iter().map(|(s, _)| *s).fold(0.0, f64::max))
        .fold(f64::INFINITY, f64::min);
    let reach = if reach.is_finite() && reach > 0.0 {
        reach
    } else {
        1.0
    };
    let width = reach / bins as f64;
    let (mut s_mm, mut lo, mut hi) = (Vec::new(), Vec::new(), Vec::new());
    for b in 0..bins {
        let (a, z) = (b as f64 * width, (b + 1) as f64 * width);
        let means: Vec<f64> = angles
            .iter()
            .filter_map(|demo| {
                let in_bin: Vec<f64> = demo
                    .iter()
                    .filter(|(s, _)| *s >= a && *s < z)
                    .map(|(_, t)| *t)
                    .collect();
                (!in_bin.is_empty()).then(|| in_bin.iter().sum::<f64>() / in_bin.len() as f64)
            })
            .collect();
        // F_A at s is the span of the demonstrations there: a bin that
        // only a few reach with a sliding sample (the first half velocity
        // window of each is at rest) is their momentary direction, not it.
        if means.is_empty() || 2 * means.len() < angles.len() {
            continue;
        }
        s_mm.push(0.5 * (a + z));
        lo.push(means.iter().copied().fold(f64::INFINITY, f64::min));
        hi.push(means.iter().copied().fold(f64::NEG_INFINITY, f64::max));
    }
    let lower = lo.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    let upper = hi.iter().copied().fold(f64::INFINITY, f64::min);
    // §3.4.5 defines F_A as a function of s so that a robot force can
    // follow it through an undetected transition; a constant θⁿ is only
    // possible where the bins overlap. Where they do not (the band drifts
    // with s), the thesis's other reading applies: within one contact
    // state every demonstrated direction kept both contacts, so F_A is
    // the band of the whole state.
    let whole_state = !(upper > lower);
    let (lower, upper) = if whole_state {
        (
            lo.iter().copied().fold(f64::INFINITY, f64::min),
            hi.iter().copied().fold(f64::NEG_INFINITY, f64::max),
        )
    } else {
        (lower, upper)
    };
    let (nominal, buffer) = if lower.is_finite() && upper.is_finite() {
        (0.5 * (lower + upper), 0.5 * (upper - lower))
    } else {
        (0.0, 0.0)
    };
    ForceBand {
        s_mm,
        theta_min_rad: lo,
        theta_max_rad: hi,
        nominal_theta_rad: nominal,
        buffer_angle_rad: buffer,
        whole_state,
    }
}
