//! Corresponding segmentation between demonstrations (thesis §4.3). The
//! preliminary segmentation may find a transition in one demonstration and
//! miss it in another (Fig. 4.7): a straight two-constraint segment whose
//! motion continues straight into a one-constraint state. The secondary
//! segmentation takes the most common subtask count as the reference,
//! splits a straight segment where the reference has a detectable
//! straight→constant-f̂_c pair in one plane (searching back from its end for
//! the longest run of constant f̂_c, step 3), merges extra cuts of a
//! demonstration into the neighbour they continue, and otherwise reports
//! the first subtask where two demonstrations part.

use nalgebra::{Matrix3, SymmetricEigen, Vector3};

use super::primary::{longest_force_run_back, LoopThresholds};
use super::{describe, samples_in, Prepared, Segment, SegmentationError, SegmentationOptions};

type Bounds = Vec<(usize, usize, bool)>;

/// Makes every demonstration's subtasks correspond to the reference's, or
/// says where they part.
pub(crate) fn correspond(
    prepared: &[Prepared],
    bounds: &mut [Bounds],
    th: &LoopThresholds,
    opts: &SegmentationOptions,
) -> Result<(), SegmentationError> {
    let reference = reference_demo(bounds);
    let ref_segments = segments(&prepared[reference], &bounds[reference], opts);
    for d in 0..prepared.len() {
        if d == reference {
            continue;
        }
        let p = &prepared[d];
        // Each pass changes the count by one; bounded by the reference's.
        for _ in 0..=ref_segments.len() {
            let own = segments(p, &bounds[d], opts);
            let changed = match own.len().cmp(&ref_segments.len()) {
                std::cmp::Ordering::Less => split_undetected(
                    p,
                    &prepared[reference],
                    &mut bounds[d],
                    &own,
                    &ref_segments,
                    th,
                    opts,
                ),
                std::cmp::Ordering::Greater => {
                    merge_extra(p, &mut bounds[d], &own, &ref_segments, opts)
                }
                std::cmp::Ordering::Equal => false,
            };
            if !changed {
                break;
            }
        }
        let own = segments(p, &bounds[d], opts);
        if let Some(index) = parting(&own, &ref_segments, opts) {
            let state =
                |s: Option<&Segment>| s.map_or("no further subtask".to_string(), Segment::describe);
            return Err(SegmentationError::Disagree {
                reference: prepared[reference].name.clone(),
                demo: p.name.clone(),
                index,
                reference_state: state(ref_segments.get(index)),
                demo_state: state(own.get(index)),
            });
        }
    }
    Ok(())
}

/// The first demonstration with the most common subtask count (ties go to
/// the larger count: a transition found somewhere was there).
fn reference_demo(bounds: &[Bounds]) -> usize {
    let count_of = |n: usize| bounds.iter().filter(|b| b.len() == n).count();
    let best = bounds
        .iter()
        .map(Vec::len)
        .max_by_key(|&n| (count_of(n), n))
        .unwrap_or(0);
    bounds.iter().position(|b| b.len() == best).unwrap_or(0)
}

fn segments(p: &Prepared, bounds: &Bounds, opts: &SegmentationOptions) -> Vec<Segment> {
    bounds
        .iter()
        .map(|&(s, e, c)| describe(p, s, e, c, opts))
        .collect()
}

fn angle(a: &Vector3<f64>, b: &Vector3<f64>) -> f64 {
    (a.dot(b) / (a.norm() * b.norm())).clamp(-1.0, 1.0).acos()
}

/// Two subtasks can be the same contact state: both free, or both in
/// contact with the same f̄_c or the same straight v̄.
pub fn compatible(a: &Segment, b: &Segment, max_angle_rad: f64) -> bool {
    if a.contact != b.contact {
        return false;
    }
    if !a.contact {
        return true;
    }
    let force = matches!((&a.force_direction, &b.force_direction),
        (Some(x), Some(y)) if angle(x, y) < max_angle_rad);
    let motion = a.motion_straight
        && b.motion_straight
        && matches!((&a.motion_direction, &b.motion_direction),
            (Some(x), Some(y)) if angle(x, y) < max_angle_rad);
    force || motion
}

/// The first subtask index at which `own` and `reference` part.
fn parting(own: &[Segment], reference: &[Segment], opts: &SegmentationOptions) -> Option<usize> {
    let common = own.len().min(reference.len());
    (0..common)
        .find(|&k| !compatible(&own[k], &reference[k], opts.correspondence_angle_rad))
        .or((own.len() != reference.len()).then_some(common))
}

/// §4.3 steps 1–3: a demonstration with fewer subtasks skipped a state of
/// a straight→constant-f̂_c pair that lies in one plane; its straight
/// segment holds both and is split where the longest run of constant f̂_c
/// back from its end begins.
fn split_undetected(
    p: &Prepared,
    ref_prepared: &Prepared,
    bounds: &mut Bounds,
    own: &[Segment],
    reference: &[Segment],
    th: &LoopThresholds,
    opts: &SegmentationOptions,
) -> bool {
    let k = parting(own, reference, opts).unwrap_or(own.len());
    if k == 0 || k >= reference.len() {
        return false;
    }
    let j = k - 1;
    let (first, second) = (&reference[j], &reference[k]);
    let detectable_pair = first.contact
        && second.contact
        && first.motion_straight
        && second.force_constant
        && coplanar(ref_prepared, first, second, opts.position_noise_sigma_mm);
    let candidate = &own[j];
    if !detectable_pair || !candidate.contact || !candidate.motion_straight {
        return false;
    }
    let (start, end, _) = bounds[j];
    let min_len = samples_in(p, opts.min_subtask_s);
    let split = longest_force_run_back(&p.samples, start, end, th);
    if split < start + min_len || end < split + min_len {
        return false;
    }
    bounds[j] = (start, split, true);
    bounds.insert(j + 1, (split, end, true));
    true
}

/// §4.3 step 1: the positions of two subtasks lie on one plane
/// (least-squares plane, App. II).
fn coplanar(p: &Prepared, a: &Segment, b: &Segment, sigma_mm: f64) -> bool {
    let span = |s: &Segment| (s.start - p.offset)..(s.end - p.offset);
    let points: Vec<Vector3<f64>> = span(a)
        .chain(span(b))
        .filter_map(|k| p.samples.get(k).map(|s| s.position_mm))
        .collect();
    plane_fits(&points, sigma_mm)
}

/// Merges a demonstration's extra cut: the first subtask that parts from
/// the reference, if brief (`max_transitional_s`), is merged with the
/// neighbour in the same contact (before or after) for which the
/// demonstration then follows the reference furthest. A part that rolls
/// over an edge between two states gives some demonstrations a brief extra
/// contact state; a state demonstrated for longer is a different sequence
/// of contact states and an error.
fn merge_extra(
    p: &Prepared,
    bounds: &mut Bounds,
    own: &[Segment],
    reference: &[Segment],
    opts: &SegmentationOptions,
) -> bool {
    let k = parting(own, reference, opts)
        .unwrap_or(own.len() - 1)
        .min(own.len() - 1);
    let max_len = samples_in(p, opts.max_transitional_s);
    let merged_at = |at: usize| -> Option<(usize, Bounds)> {
        if at == 0 || at >= bounds.len() || bounds[at - 1].2 != bounds[at].2 {
            return None;
        }
        // Only the extra subtask (k) may be absorbed, and only when brief.
        let (s, e, _) = bounds[k];
        if e - s > max_len {
            return None;
        }
        let mut b = bounds.clone();
        b[at - 1].1 = b[at].1;
        b.remove(at);
        let segs = segments(p, &b, opts);
        let reach = parting(&segs, reference, opts).unwrap_or(usize::MAX);
        Some((reach, b))
    };
    let best = [k, k + 1]
        .into_iter()
        .filter_map(merged_at)
        .max_by_key(|(reach, _)| *reach);
    match best {
        Some((reach, b)) if reach > k => {
            *bounds = b;
            true
        }
        _ => false,
    }
}

/// Plane least-squares error of points, mm² (smallest eigenvalue of the
/// scatter), against σ²[n + 2√(2n)] with one residual per point.
pub fn plane_fits(points: &[Vector3<f64>], sigma_mm: f64) -> bool {
    let n = points.len().max(1) as f64;
    let c = points.iter().sum::<Vector3<f64>>() / n;
    let scatter: Matrix3<f64> = points.iter().map(|p| (p - c) * (p - c).transpose()).sum();
    let eig = SymmetricEigen::new(scatter);
    eig.eigenvalues.min() <= sigma_mm * sigma_mm * (n + 2.0 * (2.0 * n).sqrt())
}
