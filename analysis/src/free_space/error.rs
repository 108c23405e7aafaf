//! Why a free-motion analysis can fail: each error names the demonstrations
//! or the place involved and says what to do about it.

use std::fmt;

#[derive(Debug, Clone, PartialEq)]
pub enum FreeSpaceError {
    /// The region between demonstrations needs at least two of them.
    TooFewDemonstrations { found: usize },
    /// A demonstration with fewer than two samples.
    EmptyDemonstration { name: String },
    /// A configuration value out of range.
    InvalidConfig { detail: String },
    /// The demonstrations enclose a large area none of them visits, and they
    /// pass it on different sides (assumption 5, §2.2.2): the area probably
    /// holds an obstacle, and the region between them is not obstacle free.
    DemonstrationsOnDifferentSides {
        at_mm: [f64; 2],
        clear_radius_mm: f64,
        side_a: Vec<String>,
        side_b: Vec<String>,
    },
    /// The region between the demonstrations falls apart in several pieces
    /// (the demonstrations all cross at one point) or encloses a hole.
    RegionNotSimple { detail: String },
    /// The buffer is wider than the region allows somewhere between start
    /// and target (§2.2.5: the buffer cannot be wider than the narrowest
    /// part of the region).
    BufferTooWide { buffer_mm: f64, detail: String },
    /// No path was found (3D quadrant method could not advance).
    NoPath { detail: String },
}

fn names(list: &[String]) -> String {
    list.join(", ")
}

impl fmt::Display for FreeSpaceError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            FreeSpaceError::TooFewDemonstrations { found } => write!(
                f,
                "free motion needs at least 2 demonstrations to bound an obstacle-free region, found {found}"
            ),
            FreeSpaceError::EmptyDemonstration { name } => {
                write!(f, "demonstration {name} has fewer than two samples")
            }
            FreeSpaceError::InvalidConfig { detail } => write!(f, "invalid free-motion settings: {detail}"),
            FreeSpaceError::DemonstrationsOnDifferentSides {
                at_mm,
                clear_radius_mm,
                side_a,
                side_b,
            } => write!(
                f,
                "demonstrations pass an unvisited area at ({:.1}, {:.1}) mm (clear radius {:.1} mm) on different sides: \
                 {} on one side, {} on the other; an obstacle there would be inside the region \
                 (thesis assumption 5): repeat the demonstrations passing every obstacle on the same side",
                at_mm[0],
                at_mm[1],
                clear_radius_mm,
                names(side_a),
                names(side_b)
            ),
            FreeSpaceError::RegionNotSimple { detail } => {
                write!(f, "the obstacle-free region is not a single simple polygon: {detail}")
            }
            FreeSpaceError::BufferTooWide { buffer_mm, detail } => write!(
                f,
                "buffer {buffer_mm} mm is wider than the obstacle-free region allows: {detail}"
            ),
            FreeSpaceError::NoPath { detail } => write!(f, "no free-motion path: {detail}"),
        }
    }
}

impl std::error::Error for FreeSpaceError {}
