//! The planar free-motion pipeline (thesis §2.2–2.3): fit, common start and
//! target, loops, region, same-side check, buffer, shortest path,
//! clearance.

use phd_demo::Demonstration;

use super::buffer::{buffered_region, clearance_mm, BufferedRegion2d};
use super::fit::piecewise_linear_fit;
use super::geometry::{polyline_length, P2};
use super::loops::remove_loops_2d;
use super::region2d::{check_same_side, obstacle_free_region, ObstacleFreeRegion2d};
use super::shortest_path::shortest_path_in_polygon;
use super::visibility::shortest_path_with_holes;
use super::{
    positions_and_events, validate, FreeMotionConfig, FreeMotionEvidence, FreeMotionPlan,
    FreeSpaceError,
};

/// Everything the planar analysis computed, for tests and plots.
#[derive(Debug, Clone)]
pub struct PlanarAnalysis {
    /// Piecewise-linear fit of each demonstration (App. II).
    pub fitted: Vec<Vec<P2>>,
    /// Fits with the appended start/target segments, loops removed.
    pub loop_free: Vec<Vec<P2>>,
    pub region: ObstacleFreeRegion2d,
    pub buffered: BufferedRegion2d,
    /// The path in the plane.
    pub path: Vec<P2>,
    pub plan: FreeMotionPlan,
}

fn mean(points: impl Iterator<Item = P2>) -> P2 {
    let (mut s, mut n) = ([0.0, 0.0], 0.0);
    for p in points {
        s[0] += p[0];
        s[1] += p[1];
        n += 1.0;
    }
    [s[0] / n, s[1] / n]
}

/// Runs the planar analysis on the x–y part of the demonstrations.
pub fn analyse_planar(
    demos: &[Demonstration],
    config: &FreeMotionConfig,
) -> Result<PlanarAnalysis, FreeSpaceError> {
    validate(demos, config)?;
    let mut z_sum = 0.0;
    let mut z_n = 0.0;
    let fitted: Vec<Vec<P2>> = demos
        .iter()
        .map(|d| {
            let (positions, events) = positions_and_events(d);
            for p in &positions {
                z_sum += p[2];
                z_n += 1.0;
            }
            let xy: Vec<P2> = positions.iter().map(|p| [p[0], p[1]]).collect();
            piecewise_linear_fit(&xy, &events, config.noise)
        })
        .collect();
    // §2.2.3 step 1: the start and target are the mean ends; appended
    // segments join every demonstration to them (assumption 3).
    let start = mean(fitted.iter().filter_map(|f| f.first().copied()));
    let target = mean(fitted.iter().filter_map(|f| f.last().copied()));
    let mut loops_removed = 0;
    let loop_free: Vec<Vec<P2>> = fitted
        .iter()
        .map(|f| {
            let mut joined = Vec::with_capacity(f.len() + 2);
            joined.push(start);
            joined.extend_from_slice(f);
            joined.push(target);
            let (clean, loops) = remove_loops_2d(&joined);
            loops_removed += loops;
            clean
        })
        .collect();
    let names: Vec<String> = demos.iter().map(|d| d.name.clone()).collect();
    let region = obstacle_free_region(&loop_free, start, target, config.noise.bound_mm())?;
    check_same_side(&loop_free, &names, &region, config.max_unvisited_radius_mm)?;
    let buffered = buffered_region(&region, config.buffer_mm, config.zone_mm)?;
    // Round a hole by the visibility graph; otherwise the funnel.
    let path = if buffered.holes.is_empty() {
        shortest_path_in_polygon(&buffered.polygon, start, target)?
    } else {
        shortest_path_with_holes(&buffered.polygon, &buffered.holes, start, target)?
    };
    let zones = [
        (start, buffered.start_zone_mm),
        (target, buffered.target_zone_mm),
    ];
    let lengths: Vec<f64> = fitted.iter().map(|f| polyline_length(f)).collect();
    let z = if z_n > 0.0 { z_sum / z_n } else { 0.0 };
    let plan = FreeMotionPlan {
        path_mm: path.iter().map(|p| [p[0], p[1], z]).collect(),
        buffer_mm: config.buffer_mm,
        start_zone_mm: buffered.start_zone_mm,
        target_zone_mm: buffered.target_zone_mm,
        planar: true,
        evidence: FreeMotionEvidence {
            demos: demos.len(),
            shortest_demo_mm: lengths.iter().copied().fold(f64::INFINITY, f64::min),
            mean_demo_mm: lengths.iter().sum::<f64>() / lengths.len() as f64,
            path_length_mm: polyline_length(&path),
            min_clearance_mm: clearance_mm(&path, &region, &zones),
            loops_removed,
        },
    };
    Ok(PlanarAnalysis {
        fitted,
        loop_free,
        region,
        buffered,
        path,
        plan,
    })
}
