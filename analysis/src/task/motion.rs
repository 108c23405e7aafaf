//! The motion of a subtask where it is not a straight `move`: the free-space
//! planner, in space (free motion) or on the detected surface (X_A of one
//! constraint surface).

use phd_compiler::plan::{constraint_frame, FrameKind};
use phd_compiler::syntax::ast::Path;
use phd_compiler::syntax::build::path;
use phd_demo::Demonstration;

use super::{SubtaskError, TaskOptions};
use crate::free_space::{
    plan_free_motion, Dimension, FreeMotionConfig, FreeMotionPlan, FreeSpaceError,
};

/// One constraint surface: the shortest path inside X_A, the region the
/// demonstrations sweep on the detected surface (eq. 3.15, §3.5.2.1), found
/// by the planar free-space planner with the contact buffer b or, where the
/// region is narrower, the widest of b/2, b/4, b/8 that fits
/// ([`plan_with_buffer`]), in surface coordinates relative to where contact
/// was made. Returns the path and the buffer it keeps, mm.
pub(super) fn surface_path(
    analysis: &crate::contact::ContactAnalysis,
    opts: &TaskOptions,
) -> Result<(Path, f64), SubtaskError> {
    let view = analysis
        .one_surface
        .as_ref()
        .ok_or(SubtaskError::NotOneSurface)?;
    let planar: Vec<Demonstration> = view
        .paths
        .iter()
        .map(|p| Demonstration {
            name: p.demo.clone(),
            samples: p
                .points_mm
                .iter()
                .enumerate()
                .map(|(i, xz)| phd_demo::Sample {
                    t_s: i as f64,
                    position_mm: [xz[0], xz[1], 0.0],
                    force_n: [0.0; 3],
                    grip_closed: true,
                })
                .collect(),
        })
        .collect();
    let mut config = opts.free_motion.clone();
    config.buffer_mm = opts.contact.buffer_mm;
    config.dimension = Dimension::Planar;
    // A zero buffer would leave eq. 3.26 no room (k >= f_max (phi + mu) / b).
    let plan = plan_with_buffer(&planar, config, false)?;
    // The analysis's surface coordinates have x along the state's mean
    // displacement; the script's `surface(normal n)` frame has x along the
    // world x made perpendicular to n (grammar/LANGUAGE.md, Frames). Both
    // have y = n and z = x × y, so the points turn about n by the angle
    // between the two x axes.
    let c = analysis
        .compliance
        .as_ref()
        .ok_or(SubtaskError::NotOneSurface)?;
    let script = constraint_frame(FrameKind::Surface, Some(c.nominal_force_direction), None);
    let (x_s, z_s) = (
        script.matrix().column(0).into_owned(),
        script.matrix().column(2).into_owned(),
    );
    let in_script = |p: &[f64]| {
        let w = c.frame.x * p[0] + c.frame.z * p[1];
        [w.dot(&x_s), w.dot(&z_s)]
    };
    let points: Vec<[f64; 2]> = plan.path_mm.iter().map(|p| in_script(p)).collect();
    let path = path(
        points.iter().map(|p| p.as_slice()),
        Some("surface"),
        plan.buffer_mm,
    )?;
    Ok((path, plan.buffer_mm))
}

/// The free-motion plan with the configured buffer, or, where the
/// demonstrations run closer together than it allows, the widest of b/2,
/// b/4, b/8 that fits (§3.5.2.1: the buffer may be lowered where the region
/// is narrower). With `allow_zero`, where none fits, the path without a
/// buffer: App. III's method needs none, and the region then says how
/// accurately the robot must follow it.
pub(super) fn plan_with_buffer(
    parts: &[Demonstration],
    mut config: FreeMotionConfig,
    allow_zero: bool,
) -> Result<FreeMotionPlan, SubtaskError> {
    let mut last = None;
    for _ in 0..4 {
        match plan_free_motion(parts, &config) {
            Ok(plan) => return Ok(plan),
            // The 3D method cannot advance when no cross-section keeps the
            // buffer: the same narrowness, found while stepping.
            Err(FreeSpaceError::BufferTooWide { .. } | FreeSpaceError::NoPath { .. }) => {
                last = Some(config.buffer_mm);
                config.buffer_mm /= 2.0;
            }
            Err(e) => return Err(SubtaskError::FreeSpace(e)),
        }
    }
    if allow_zero {
        config.buffer_mm = 0.0;
        if let Ok(plan) = plan_free_motion(parts, &config) {
            return Ok(plan);
        }
    }
    Err(SubtaskError::NoBufferFits {
        smallest_mm: last.unwrap_or(config.buffer_mm),
    })
}
