//! Reachable or not: the solver's answer against a brute-force analytic
//! reference for the RV-M1, on joint vectors drawn partly outside the limits
//! (so FK gives poses that may or may not be reachable within them).
//!
//! The reference enumerates the four closed-form solutions of a full flange
//! pose (waist towards or away from the wrist centre × elbow up or down),
//! from the published dimensions (shoulder 300 mm up, upper arm 250 mm,
//! forearm 160 mm, flange 72 mm from the pitch axis), keeps those whose FK
//! reproduces the pose, and says "reachable" when one lies within limits.

mod common;

use std::f64::consts::PI;

use common::{chain, pose_error, Rng};
use nalgebra::{Isometry3, Vector3};
use phd_kinematics::{Chain, IkOptions, IkOutcome, IkTarget};

const SHOULDER_Z: f64 = 300.0;
const UPPER: f64 = 250.0;
const FORE: f64 = 160.0;
const FLANGE: f64 = 72.0;

fn wrap(a: f64) -> f64 {
    let w = a.rem_euclid(2.0 * PI);
    if w > PI {
        w - 2.0 * PI
    } else {
        w
    }
}

/// The closed-form solutions whose FK reproduces `pose`.
fn analytic_solutions(c: &Chain, pose: &Isometry3<f64>) -> Vec<Vec<f64>> {
    let a = pose.rotation * Vector3::z();
    let w = pose.translation.vector - a * FLANGE;
    let mut out = Vec::new();
    let waist = w.y.atan2(w.x);
    for t1 in [waist, waist + PI] {
        let u = Vector3::new(t1.cos(), t1.sin(), 0.0);
        let (r, z) = (w.dot(&u), w.z - SHOULDER_Z);
        let phi = a.z.atan2(a.dot(&u));
        let c3 = (r * r + z * z - UPPER * UPPER - FORE * FORE) / (2.0 * UPPER * FORE);
        if c3.abs() > 1.0 {
            continue;
        }
        for t3 in [c3.acos(), -c3.acos()] {
            let t2 = z.atan2(r) - (FORE * t3.sin()).atan2(UPPER + FORE * t3.cos());
            let t4 = phi - t2 - t3;
            let mut q = vec![wrap(t1), wrap(t2), wrap(t3), wrap(t4), 0.0];
            // Roll turns the flange about its own z.
            let rel = c.tool_pose_mm(&q).rotation.inverse() * pose.rotation;
            let m = rel.to_rotation_matrix();
            q[4] = m[(1, 0)].atan2(m[(0, 0)]);
            let (dp, dr) = pose_error(pose, &c.tool_pose_mm(&q));
            if dp < 1e-6 && dr < 1e-6 {
                out.push(q);
            }
        }
    }
    out
}

/// How far the best analytic solution is outside the limits (0 inside), rad.
fn analytic_violation(c: &Chain, pose: &Isometry3<f64>) -> Option<f64> {
    analytic_solutions(c, pose)
        .iter()
        .map(|q| {
            c.joints()
                .iter()
                .zip(q)
                .map(|(j, v)| (j.lower - v).max(v - j.upper).max(0.0))
                .fold(0.0, f64::max)
        })
        .min_by(f64::total_cmp)
}

#[test]
fn analytic_reference_reproduces_in_limit_samples() {
    // The reference itself must find the sampled joints among its solutions.
    let c = chain("rv_m1.urdf", None, None);
    let mut rng = Rng(3);
    for _ in 0..500 {
        let q = rng.joints_within(&c);
        let pose = c.tool_pose_mm(&q);
        assert_eq!(analytic_violation(&c, &pose), Some(0.0), "q {q:?}");
    }
}

#[test]
fn solver_agrees_with_the_analytic_reference() {
    let c = chain("rv_m1.urdf", None, None);
    let mut rng = Rng(5);
    let options = IkOptions::default();
    let (mut reachable, mut unreachable, mut borderline) = (0, 0, 0);
    for case in 0..300 {
        // Each joint drawn from its range widened by 25 % on both sides.
        let q: Vec<f64> = c
            .joints()
            .iter()
            .map(|j| {
                let span = j.upper - j.lower;
                j.lower - 0.25 * span + 1.5 * span * rng.unit()
            })
            .collect();
        let pose = c.tool_pose_mm(&q);
        let Some(violation) = analytic_violation(&c, &pose) else {
            continue; // wrist centre on the waist axis: not drawn in practice
        };
        // Within 1e-4 rad of a limit the two answers may differ by tolerance.
        if violation > 0.0 && violation < 1e-4 {
            borderline += 1;
            continue;
        }
        let outcome = c.inverse_kinematics(&IkTarget::pose_mm(&pose), &options);
        match (&outcome, violation == 0.0) {
            (IkOutcome::Reachable(s), true) => {
                let (dp, dr) = pose_error(&pose, &c.tool_pose_mm(&s.joints));
                assert!(
                    dp < 0.01 && dr < 0.01 && c.within_limits(&s.joints),
                    "case {case}"
                );
                reachable += 1;
            }
            (IkOutcome::Unreachable(_), false) => unreachable += 1,
            _ => panic!(
                "case {case}: q {q:?}: reference violation {violation} rad, solver {outcome:?}"
            ),
        }
    }
    eprintln!("{reachable} reachable, {unreachable} unreachable, {borderline} borderline");
    assert!(reachable > 50 && unreachable > 50);
}
