//! The spatial free-motion pipeline (thesis App. III): fit, common start and
//! target, loops, the cross-section profile and the zones, the
//! quadrant-method baseline, the shorter certified path, cross-section
//! clearance.
//!
//! The baseline may fail where the thesis's quadrant test cannot hold the
//! buffer (a thin place of the bundle); the path is then still found by the
//! wider octagon test ([`super::certify`]) along the spine, and the
//! baseline's error is kept for the report. The analysis fails only when
//! neither finds a way.

use phd_demo::Demonstration;

use super::certify::RegionTest;
use super::fit::piecewise_linear_fit;
use super::geometry::{dist3, polyline_length, P3};
use super::loops::remove_loops_3d;
use super::quadrant::Zones;
use super::quadrant_path::quadrant_path;
use super::region3d::{clearance_mm, shorter_path};
use super::spine::{spine_path, spine_points};
use super::zones::{margin_profiles, zone_radii};
use super::{
    positions_and_events, validate, FreeMotionConfig, FreeMotionEvidence, FreeMotionPlan,
    FreeSpaceError,
};

/// Everything the spatial analysis computed, for tests and plots.
#[derive(Debug, Clone)]
pub struct SpatialAnalysis {
    pub fitted: Vec<Vec<P3>>,
    /// Fits with appended start/target segments, loops removed.
    pub loop_free: Vec<Vec<P3>>,
    pub zones: Zones,
    /// The App. III quadrant-method path (the baseline), when the quadrant
    /// test lets it through.
    pub quadrant_path: Option<Vec<P3>>,
    /// Why the baseline failed, when it did.
    pub quadrant_error: Option<FreeSpaceError>,
    pub path: Vec<P3>,
    pub plan: FreeMotionPlan,
}

fn mean(points: impl Iterator<Item = P3>) -> P3 {
    let (mut s, mut n) = ([0.0; 3], 0.0);
    for p in points {
        for k in 0..3 {
            s[k] += p[k];
        }
        n += 1.0;
    }
    [s[0] / n, s[1] / n, s[2] / n]
}

/// The demonstrations prepared for the spatial analysis: fitted (App. II),
/// joined to the common start and target, loops removed (eq. 2.2).
#[derive(Debug, Clone)]
pub struct SpatialDemos {
    pub fitted: Vec<Vec<P3>>,
    pub loop_free: Vec<Vec<P3>>,
    pub start: P3,
    pub target: P3,
    pub loops_removed: usize,
}

/// Fits the demonstrations and joins them to the mean start and target.
pub fn prepare_spatial(
    demos: &[Demonstration],
    config: &FreeMotionConfig,
) -> Result<SpatialDemos, FreeSpaceError> {
    validate(demos, config)?;
    let fitted: Vec<Vec<P3>> = demos
        .iter()
        .map(|d| {
            let (positions, events) = positions_and_events(d);
            piecewise_linear_fit(&positions, &events, config.noise)
        })
        .collect();
    let start = mean(fitted.iter().filter_map(|f| f.first().copied()));
    let target = mean(fitted.iter().filter_map(|f| f.last().copied()));
    let mut loops_removed = 0;
    let loop_free: Vec<Vec<P3>> = fitted
        .iter()
        .map(|f| {
            let mut joined = Vec::with_capacity(f.len() + 2);
            joined.push(start);
            joined.extend_from_slice(f);
            joined.push(target);
            let (clean, loops) = remove_loops_3d(&joined, config.loop_tolerance_mm);
            loops_removed += loops;
            clean
        })
        .collect();
    Ok(SpatialDemos {
        fitted,
        loop_free,
        start,
        target,
        loops_removed,
    })
}

/// Runs the spatial analysis.
pub fn analyse_spatial(
    demos: &[Demonstration],
    config: &FreeMotionConfig,
) -> Result<SpatialAnalysis, FreeSpaceError> {
    let SpatialDemos {
        fitted,
        loop_free,
        start,
        target,
        loops_removed,
    } = prepare_spatial(demos, config)?;
    let spread = |end: P3, pick: fn(&Vec<P3>) -> Option<&P3>| {
        fitted
            .iter()
            .filter_map(pick)
            .map(|p| dist3(*p, end))
            .fold(0.0, f64::max)
    };
    let b = config.buffer_mm;
    // The thesis's quadrants guide the baseline and set the zones (where
    // its test cannot hold the buffer); both polygons guide the path.
    let [quadrant_profile, polygon_profile] = margin_profiles(&loop_free);
    let radii = match config.zone_mm {
        Some(r) => [r, r],
        None => zone_radii(
            &quadrant_profile,
            start,
            target,
            b,
            [spread(start, |f| f.first()), spread(target, |f| f.last())],
        )?,
    };
    let zones: Zones = [(start, radii[0]), (target, radii[1])];
    let quadrant_spine = spine_points(&quadrant_profile, start, target, b, &zones);
    let baseline = quadrant_path(&loop_free, &quadrant_spine, b, &zones);
    let polygon_spine = spine_points(&polygon_profile, start, target, b, &zones);
    let spine_route = spine_path(&loop_free, &polygon_spine, b, &zones, RegionTest::Polygons);
    // The shorter path: string-pulled from the shorter of the baseline and
    // the spine route, so never longer than the baseline.
    let mut candidates: Vec<&[P3]> = Vec::new();
    if let Ok(q) = &baseline {
        candidates.push(&q.points);
    }
    if let Ok(route) = &spine_route {
        candidates.push(route);
    }
    // Without a buffer and without a route of either method (too few
    // demonstrations to surround one), the shortest demonstration itself
    // is a path the region holds (assumption 5: it succeeded).
    if candidates.is_empty() && b <= 0.0 {
        candidates.extend(
            loop_free
                .iter()
                .min_by(|x, y| polyline_length(x).total_cmp(&polyline_length(y)))
                .map(Vec::as_slice),
        );
    }
    let Some(path) = candidates
        .into_iter()
        .min_by(|x, y| polyline_length(x).total_cmp(&polyline_length(y)))
        .map(|from| shorter_path(&loop_free, from, b, &zones, RegionTest::Polygons))
    else {
        // Neither route exists: the spine route's error says where it
        // stopped; the narrowest section between the zones says why.
        let stopped = match (spine_route, baseline) {
            (Err(e), _) | (_, Err(e)) => e.to_string(),
            (Ok(_), Ok(_)) => "no candidate path".to_string(),
        };
        let narrowest = polygon_profile
            .iter()
            .filter(|(c, _)| zones.iter().all(|&(z, r)| dist3(*c, z) >= r))
            .min_by(|x, y| x.1.margin_mm.total_cmp(&y.1.margin_mm));
        return Err(match narrowest {
            Some((c, m)) if m.margin_mm < b => FreeSpaceError::BufferTooWide {
                buffer_mm: b,
                detail: format!(
                    "the demonstrations' cross-section at ({:.1}, {:.1}, {:.1}) mm keeps at most \
                     {:.2} mm in every cone of the quadrant and octagon tests ({stopped})",
                    c[0], c[1], c[2], m.margin_mm
                ),
            },
            _ => FreeSpaceError::NoPath { detail: stopped },
        });
    };
    let lengths: Vec<f64> = fitted.iter().map(|f| polyline_length(f)).collect();
    let plan = FreeMotionPlan {
        path_mm: path.clone(),
        buffer_mm: b,
        start_zone_mm: zones[0].1,
        target_zone_mm: zones[1].1,
        planar: false,
        evidence: FreeMotionEvidence {
            demos: demos.len(),
            shortest_demo_mm: lengths.iter().copied().fold(f64::INFINITY, f64::min),
            mean_demo_mm: lengths.iter().sum::<f64>() / lengths.len() as f64,
            path_length_mm: polyline_length(&path),
            min_clearance_mm: clearance_mm(&loop_free, &path, &zones, 1.0),
            loops_removed,
        },
    };
    let (quadrant_path, quadrant_error) = match baseline {
        Ok(q) => (Some(q.points), None),
        Err(e) => (None, Some(e)),
    };
    Ok(SpatialAnalysis {
        fitted,
        loop_free,
        zones,
        quadrant_path,
        quadrant_error,
        path,
        plan,
    })
}
