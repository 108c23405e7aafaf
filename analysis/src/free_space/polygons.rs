//! Polygon booleans for the region and buffer, on a fixed integer grid.
//!
//! The polygon engine snaps coordinates to integers. Its automatic scale
//! uses the whole integer range, and on region-sized inputs with many
//! nearly collinear edges that ran out of memory; a fixed grid of 0.1 µm
//! keeps ample headroom and is far below anything the analysis measures
//! (the buffer adds a margin larger than the snapping, see `buffer`).

use i_overlay::core::fill_rule::FillRule;
use i_overlay::core::overlay_rule::OverlayRule;
use i_overlay::float::scale::FixedScaleFloatOverlay;

use super::error::FreeSpaceError;
use super::geometry::P2;

/// Grid cells per millimetre.
pub const GRID_PER_MM: f64 = 1e4;

/// Shapes: each an outer contour (counter-clockwise) and its holes.
pub type Shapes = Vec<Vec<Vec<P2>>>;

/// `subject <rule> clip` under `fill`.
pub fn overlay(
    subject: &[Vec<P2>],
    clip: &[Vec<P2>],
    rule: OverlayRule,
    fill: FillRule,
) -> Result<Shapes, FreeSpaceError> {
    let subject: Vec<Vec<P2>> = subject.to_vec();
    let clip: Vec<Vec<P2>> = clip.to_vec();
    subject
        .overlay_with_fixed_scale(&clip, rule, fill, GRID_PER_MM)
        .map_err(|e| FreeSpaceError::RegionNotSimple {
            detail: format!("polygon operation failed ({e:?}): coordinates beyond ±100 m?"),
        })
}

/// The filled area of `contours` under `fill`, as clean shapes.
pub fn simplify(contours: &[Vec<P2>], fill: FillRule) -> Result<Shapes, FreeSpaceError> {
    overlay(contours, &[], OverlayRule::Subject, fill)
}
