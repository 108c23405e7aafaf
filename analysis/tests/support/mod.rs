//! Helpers shared by the analysis test binaries (each includes this with
//! `mod support;` and uses only some of it).
#![allow(dead_code)]

pub mod plane;

use nalgebra::Vector3;
use phd_demo::{Demonstration, GroundTruth, Sample};

/// The angle between two vectors, degrees.
pub fn angle_deg(a: &Vector3<f64>, b: &Vector3<f64>) -> f64 {
    (a.dot(b) / (a.norm() * b.norm()))
        .clamp(-1.0, 1.0)
        .acos()
        .to_degrees()
}

/// The `q` quantile (nearest rank) of `v`; NaN when empty.
pub fn quantile(mut v: Vec<f64>, q: f64) -> f64 {
    v.sort_by(f64::total_cmp);
    v.get(((v.len().max(1) - 1) as f64 * q).round() as usize)
        .copied()
        .unwrap_or(f64::NAN)
}

/// The samples from the first to the last labelled `label` in the ground
/// truth (each corner state is one run).
pub fn state<'a>(demo: &'a Demonstration, truth: &GroundTruth, label: u8) -> &'a [Sample] {
    let first = truth.labels.iter().position(|&l| l == label).unwrap_or(0);
    let last = truth.labels.iter().rposition(|&l| l == label).unwrap_or(0);
    &demo.samples[first..=last]
}
