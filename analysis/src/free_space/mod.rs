//! Free motion from demonstrations (thesis chapter 2, App. II and III): the
//! demonstrations bound an obstacle-free region, and the robot takes the
//! shortest path through it that keeps a buffer from its boundary.
//!
//! Pipeline: piecewise-linear fit of each demonstration ([`fit`], App. II),
//! common start and target with appended segments and loop removal
//! ([`loops`], eq. 2.2), then in the plane the region between the
//! demonstrations ([`region2d`]), its buffered interior ([`buffer`]) and the
//! exact shortest path in it ([`shortest_path`], or [`visibility`] round
//! the holes the buffered region may enclose); in space the start and
//! target zones from the bundle's cross-sections ([`zones`]), its spine
//! ([`spine`]), the quadrant test ([`quadrant`]) and the App. III synthesis
//! ([`quadrant_path`]) as the baseline, and a shorter path in the same
//! region ([`region3d`]) certified by the quadrant or octagon test
//! ([`certify`]). [`plan_free_motion`] takes the planar route when
//! the demonstrations are planar within `planar_z_range_mm`.
//!
//! The result is a [`FreeMotionPlan`]: plain data that the task AST's
//! `guarded` subtask (`path [...] mm buffer b mm`, `evidence { … }`) is
//! built from.

pub mod buffer;
pub mod certify;
pub mod error;
pub mod fit;
pub mod geometry;
pub mod loops;
mod planar;
pub mod polygons;
pub mod quadrant;
pub mod quadrant_path;
pub mod region2d;
pub mod region3d;
pub mod shortest_path;
mod spatial;
pub mod spine;
pub mod subtask;
pub mod visibility;
pub mod zones;

pub use error::FreeSpaceError;
pub use fit::NoiseModel;
pub use planar::{analyse_planar, PlanarAnalysis};
pub use spatial::{analyse_spatial, prepare_spatial, SpatialAnalysis, SpatialDemos};
pub use subtask::{guarded_subtask, guarded_subtask_in};

use phd_demo::Demonstration;

/// Whether to treat the demonstrations as planar (thesis §2.2) or spatial
/// (App. III).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Dimension {
    /// Planar when every sample's z lies within `planar_z_range_mm`.
    Auto,
    Planar,
    Spatial,
}

/// Settings of the free-motion analysis; the defaults are the thesis's.
#[derive(Debug, Clone, PartialEq)]
pub struct FreeMotionConfig {
    /// Buffer `b` between path and region boundary (2.5 mm in §2.3).
    pub buffer_mm: f64,
    /// Sensor noise for the App. II fit (the thesis's ±2 mm sensor).
    pub noise: NoiseModel,
    pub dimension: Dimension,
    /// z range below which `Auto` treats the task as planar.
    pub planar_z_range_mm: f64,
    /// Largest clear disc the demonstrations may enclose and pass on
    /// different sides before the analysis refuses them (2D).
    pub max_unvisited_radius_mm: f64,
    /// Radius of the start and target zones where the buffer is waived;
    /// `None` picks the least that works (2D), or in 3D the distance to the
    /// first cross-section of the bundle that holds the buffer plus one
    /// buffer (`zones`).
    pub zone_mm: Option<f64>,
    /// 3D loop removal: a return this close to an earlier position.
    pub loop_tolerance_mm: f64,
}

impl Default for FreeMotionConfig {
    fn default() -> Self {
        FreeMotionConfig {
            buffer_mm: 2.5,
            noise: NoiseModel::Uniform { half_width_mm: 2.0 },
            dimension: Dimension::Auto,
            planar_z_range_mm: 10.0,
            max_unvisited_radius_mm: 25.0,
            zone_mm: None,
            loop_tolerance_mm: 1.0,
        }
    }
}

/// What the analysis measured, for the `evidence { … }` block.
#[derive(Debug, Clone, PartialEq)]
pub struct FreeMotionEvidence {
    pub demos: usize,
    /// Length of the shortest demonstration (its piecewise-linear fit).
    pub shortest_demo_mm: f64,
    pub mean_demo_mm: f64,
    pub path_length_mm: f64,
    /// Smallest distance from the path to the region boundary outside the
    /// start and target zones (in 3D: to the cross-section boundary).
    pub min_clearance_mm: f64,
    /// Loops removed from the demonstrations (eq. 2.2).
    pub loops_removed: usize,
}

/// The free-motion subtask: a path through the obstacle-free region.
#[derive(Debug, Clone, PartialEq)]
pub struct FreeMotionPlan {
    /// Path vertices, world frame, millimetres; first is the start, last
    /// the target.
    pub path_mm: Vec<[f64; 3]>,
    pub buffer_mm: f64,
    /// Radii of the zones round start and target where the buffer is
    /// waived (§2.2.5).
    pub start_zone_mm: f64,
    pub target_zone_mm: f64,
    /// Planar (exact shortest path) or spatial.
    pub planar: bool,
    pub evidence: FreeMotionEvidence,
}

/// Positions of a demonstration and the sample indices of its gripper
/// events (App. II step 3).
pub(crate) fn positions_and_events(demo: &Demonstration) -> (Vec<[f64; 3]>, Vec<usize>) {
    let positions = demo.samples.iter().map(|s| s.position_mm).collect();
    let events = demo
        .samples
        .windows(2)
        .enumerate()
        .filter(|(_, w)| w[0].grip_closed != w[1].grip_closed)
        .map(|(i, _)| i + 1)
        .collect();
    (positions, events)
}

pub(crate) fn validate(
    demos: &[Demonstration],
    config: &FreeMotionConfig,
) -> Result<(), FreeSpaceError> {
    if demos.len() < 2 {
        return Err(FreeSpaceError::TooFewDemonstrations { found: demos.len() });
    }
    if let Some(d) = demos.iter().find(|d| d.samples.len() < 2) {
        return Err(FreeSpaceError::EmptyDemonstration {
            name: d.name.clone(),
        });
    }
    if !(config.buffer_mm >= 0.0 && config.buffer_mm.is_finite()) {
        return Err(FreeSpaceError::InvalidConfig {
            detail: format!(
                "buffer {} mm must be finite and not negative",
                config.buffer_mm
            ),
        });
    }
    let bad_position = demos.iter().find_map(|d| {
        d.samples
            .iter()
            .position(|s| s.position_mm.iter().any(|v| !v.is_finite()))
            .map(|k| (d.name.clone(), k))
    });
    if let Some((name, k)) = bad_position {
        return Err(FreeSpaceError::InvalidConfig {
            detail: format!("demonstration {name} sample {k} has a non-finite position"),
        });
    }
    Ok(())
}

/// Analyses free-motion demonstrations into a plan (planar or spatial
/// according to `config.dimension`).
pub fn plan_free_motion(
    demos: &[Demonstration],
    config: &FreeMotionConfig,
) -> Result<FreeMotionPlan, FreeSpaceError> {
    validate(demos, config)?;
    let planar = match config.dimension {
        Dimension::Planar => true,
        Dimension::Spatial => false,
        Dimension::Auto => {
            let (lo, hi) = demos
                .iter()
                .flat_map(|d| d.samples.iter().map(|s| s.position_mm[2]))
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), z| {
                    (lo.min(z), hi.max(z))
                });
            hi - lo <= config.planar_z_range_mm
        }
    };
    if planar {
        Ok(analyse_planar(demos, config)?.plan)
    } else {
        Ok(analyse_spatial(demos, config)?.plan)
    }
}
