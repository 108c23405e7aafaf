//! The spine of the bundle of demonstrations: at each station of the mean
//! curve, the point of the cross-section that keeps the largest buffer by
//! the test in use ([`super::zones::section_margin`]). The spine runs
//! through the thick of the obstacle-free region, so a segment from a point
//! of the region to a spine point ahead is a good guess of a direction that
//! stays inside (thesis App. III, step 2: "guess an initial direction"), and
//! a chain of certified segments between spine points is a path through the
//! region that never stalls where the region is thin.

use super::certify::{segment_certified, RegionTest};
use super::error::FreeSpaceError;
use super::geometry::{add3, dist3, scale3, sub3, P3};
use super::quadrant::Zones;
use super::zones::{section_margin, SectionMargin};

/// Spine points looked ahead for a certified segment (about 5 mm apart).
const LOOKAHEAD: usize = 48;
/// Fractions of the way to the next spine point (at least 4 mm) where a
/// bridging section is tried.
const BRIDGE_FRACTIONS: [f64; 7] = [1.5, 1.0, 0.75, 0.5, 0.35, 0.25, 0.125];
/// Steps back a spine route may take at dead ends.
const MAX_BACKTRACKS: usize = 40;

/// Spine points from start to target: the start, the deepest point of each
/// station that keeps the buffer (or lies inside a zone, where the buffer
/// is waived, §2.2.5), the target.
pub fn spine_points(
    profile: &[(P3, SectionMargin)],
    start: P3,
    target: P3,
    buffer_mm: f64,
    zones: &Zones,
) -> Vec<P3> {
    let mut out = vec![start];
    for &(_, m) in profile {
        let in_zone = zones.iter().any(|&(c, r)| dist3(m.point, c) < r);
        if m.margin_mm >= buffer_mm || (in_zone && m.margin_mm > 0.0) {
            out.push(m.point);
        }
    }
    out.push(target);
    out
}

/// The farthest spine point after `next - 1` (up to the look-ahead) that a
/// certified segment from `from` reaches.
pub fn farthest_visible(
    demos: &[Vec<P3>],
    from: P3,
    spine: &[P3],
    next: usize,
    buffer_mm: f64,
    zones: &Zones,
    test: RegionTest,
) -> Option<usize> {
    farthest_allowed(demos, from, spine, next, buffer_mm, zones, test, &[])
}

/// [`farthest_visible`] skipping the spine points marked in `banned`.
#[allow(clippy::too_many_arguments)]
fn farthest_allowed(
    demos: &[Vec<P3>],
    from: P3,
    spine: &[P3],
    next: usize,
    buffer_mm: f64,
    zones: &Zones,
    test: RegionTest,
    banned: &[bool],
) -> Option<usize> {
    let end = (next + LOOKAHEAD).min(spine.len());
    (next..end).rev().find(|&j| {
        !banned.get(j).copied().unwrap_or(false)
            && segment_certified(demos, from, spine[j], buffer_mm, zones, test)
    })
}

/// A point a little way from `a` towards `b` that a certified segment
/// from `a` reaches and that keeps the buffer: the deepest point of a
/// section normal to `a → b`, tried from `b`'s distance down to a
/// millimetre.
fn bridge(
    demos: &[Vec<P3>],
    a: P3,
    b: P3,
    buffer_mm: f64,
    zones: &Zones,
    test: RegionTest,
) -> Option<P3> {
    let span = dist3(a, b);
    if span == 0.0 {
        return None;
    }
    let u = scale3(sub3(b, a), 1.0 / span);
    BRIDGE_FRACTIONS.iter().find_map(|&f| {
        let m = section_margin(demos, add3(a, scale3(u, f * span.max(4.0))), u, test);
        (m.margin_mm >= buffer_mm && segment_certified(demos, a, m.point, buffer_mm, zones, test))
            .then_some(m.point)
    })
}

/// The next point of a certified chain from `from` along the spine, and the
/// spine index to continue from; `None` where the region is too thin.
pub fn next_on_spine(
    demos: &[Vec<P3>],
    from: P3,
    spine: &[P3],
    next: usize,
    buffer_mm: f64,
    zones: &Zones,
    test: RegionTest,
) -> Option<(P3, usize)> {
    next_allowed(demos, from, spine, next, buffer_mm, zones, test, &[])
}

/// [`next_on_spine`] skipping the spine points marked in `banned` (and not
/// bridging towards them).
#[allow(clippy::too_many_arguments)]
fn next_allowed(
    demos: &[Vec<P3>],
    from: P3,
    spine: &[P3],
    next: usize,
    buffer_mm: f64,
    zones: &Zones,
    test: RegionTest,
    banned: &[bool],
) -> Option<(P3, usize)> {
    if let Some(j) = farthest_allowed(demos, from, spine, next, buffer_mm, zones, test, banned) {
        return Some((spine[j], j + 1));
    }
    let ahead = (next..spine.len()).find(|&j| !banned.get(j).copied().unwrap_or(false))?;
    bridge(demos, from, spine[ahead], buffer_mm, zones, test).map(|p| (p, next))
}

/// A certified chain of segments from the start to the target through the
/// spine. At a dead end (no certified segment onwards) it steps back and
/// bans the spine point that led there, a bounded number of times.
pub fn spine_path(
    demos: &[Vec<P3>],
    spine: &[P3],
    buffer_mm: f64,
    zones: &Zones,
    test: RegionTest,
) -> Result<Vec<P3>, FreeSpaceError> {
    // The path, and for each point after the start the spine index to
    // continue from before it was taken and the spine index it is (None for
    // a bridging point).
    let mut path = vec![spine[0]];
    let mut history: Vec<(usize, Option<usize>)> = Vec::new();
    let mut banned = vec![false; spine.len()];
    let mut next = 1;
    let (mut steps, mut backtracks) = (0, 0);
    while next < spine.len() {
        let from = path[path.len() - 1];
        steps += 1;
        let step = (steps <= 8 * spine.len())
            .then(|| next_allowed(demos, from, spine, next, buffer_mm, zones, test, &banned))
            .flatten();
        let Some((p, n)) = step else {
            if backtracks < MAX_BACKTRACKS {
                if let Some((before, taken)) = history.pop() {
                    path.pop();
                    // Ban the spine point that led here, or (after a
                    // bridging point) the one it bridged towards.
                    let ban = taken.unwrap_or(next);
                    if let Some(b) = banned.get_mut(ban) {
                        *b = true;
                    }
                    next = before;
                    backtracks += 1;
                    continue;
                }
            }
            return Err(FreeSpaceError::NoPath {
                detail: format!(
                    "the region between the demonstrations is too thin for the {buffer_mm} mm \
                     buffer after ({:.1}, {:.1}, {:.1}) mm: no segment onwards keeps a \
                     demonstration beyond the buffer in every cone of the {} test (App. III)",
                    from[0],
                    from[1],
                    from[2],
                    match test {
                        RegionTest::Quadrants => "quadrant",
                        RegionTest::Polygons => "quadrant and octagon",
                    }
                ),
            });
        };
        let taken = (n > next).then_some(n - 1);
        history.push((next, taken));
        path.push(p);
        next = n;
    }
    Ok(path)
}
