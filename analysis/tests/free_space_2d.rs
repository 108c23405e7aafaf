//! The planar free-motion analysis on the hand-built obstacle course,
//! checked against independent truth: a brute-force visibility graph with
//! Dijkstra for the path length, exact segment distances for the clearance,
//! the crossing-parity rule for the region, the known obstacles.

#[path = "free_space_fixtures.rs"]
mod fixtures;

use fixtures::{fixture_2d, length3, segment_box_distance, OBSTACLES_2D};
use phd_analysis::free_space::{
    analyse_planar, FreeMotionConfig, FreeSpaceError, NoiseModel, PlanarAnalysis,
};

use support::plane::{d, length, seg_point, P2};

mod support;

fn config(buffer_mm: f64) -> FreeMotionConfig {
    FreeMotionConfig {
        buffer_mm,
        noise: NoiseModel::Uniform { half_width_mm: 2.0 },
        ..FreeMotionConfig::default()
    }
}

fn analysis(buffer_mm: f64) -> (fixtures::Fixture, PlanarAnalysis) {
    let f = fixture_2d(10, 600, 7, &[2, 5], &[]);
    let a = analyse_planar(&f.demos, &config(buffer_mm)).expect("the fixture is consistent");
    (f, a)
}

fn cross(o: P2, a: P2, b: P2) -> f64 {
    (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0])
}

/// Segments cross at a point interior to both (strictly).
fn proper_cross(a: P2, b: P2, c: P2, e: P2) -> bool {
    let d1 = cross(a, b, c);
    let d2 = cross(a, b, e);
    let d3 = cross(c, e, a);
    let d4 = cross(c, e, b);
    let eps = 1e-12 * (1.0 + d(a, b) * d(c, e));
    ((d1 > eps && d2 < -eps) || (d1 < -eps && d2 > eps))
        && ((d3 > eps && d4 < -eps) || (d3 < -eps && d4 > eps))
}

fn inside_or_on(p: P2, poly: &[P2]) -> bool {
    let n = poly.len();
    let mut inside = false;
    for i in 0..n {
        let (a, b) = (poly[i], poly[(i + 1) % n]);
        if seg_point(p, a, b) <= 1e-9 {
            return true;
        }
        if (a[1] > p[1]) != (b[1] > p[1])
            && p[0] < a[0] + (p[1] - a[1]) / (b[1] - a[1]) * (b[0] - a[0])
        {
            inside = !inside;
        }
    }
    inside
}

/// The segment stays in the closed polygon: no proper crossing with an
/// edge, and every piece between polygon vertices lying on it has its
/// midpoint inside or on the boundary.
fn visible(a: P2, b: P2, poly: &[P2]) -> bool {
    let n = poly.len();
    for i in 0..n {
        if proper_cross(a, b, poly[i], poly[(i + 1) % n]) {
            return false;
        }
    }
    let ab = [b[0] - a[0], b[1] - a[1]];
    let l2 = ab[0] * ab[0] + ab[1] * ab[1];
    let mut ts = vec![0.0, 1.0];
    for &v in poly {
        if seg_point(v, a, b) <= 1e-9 {
            ts.push((((v[0] - a[0]) * ab[0] + (v[1] - a[1]) * ab[1]) / l2).clamp(0.0, 1.0));
        }
    }
    ts.sort_by(f64::total_cmp);
    ts.windows(2).all(|w| {
        let t = (w[0] + w[1]) / 2.0;
        inside_or_on([a[0] + t * ab[0], a[1] + t * ab[1]], poly)
    })
}

/// Reference: Dijkstra over the visibility graph of start, target and the
/// reflex vertices of the buffered polygon (a shortest path bends only at
/// those), by brute force, O(V² E).
fn reference_length(poly: &[P2], start: P2, target: P2) -> f64 {
    let mut nodes = vec![start, target];
    let m = poly.len();
    let ccw = (0..m)
        .map(|i| cross([0.0, 0.0], poly[i], poly[(i + 1) % m]))
        .sum::<f64>()
        > 0.0;
    for i in 0..m {
        let turn = cross(poly[(i + m - 1) % m], poly[i], poly[(i + 1) % m]);
        if (turn < 0.0) == ccw {
            nodes.push(poly[i]);
        }
    }
    let n = nodes.len();
    let mut dist = vec![f64::INFINITY; n];
    let mut done = vec![false; n];
    dist[0] = 0.0;
    for _ in 0..n {
        let Some(u) = (0..n)
            .filter(|&k| !done[k])
            .min_by(|&a, &b| dist[a].total_cmp(&dist[b]))
        else {
            break;
        };
        if !dist[u].is_finite() {
            break;
        }
        done[u] = true;
        if u == 1 {
            break;
        }
        for v in 0..n {
            if !done[v]
                && dist[u] + d(nodes[u], nodes[v]) < dist[v]
                && visible(nodes[u], nodes[v], poly)
            {
                dist[v] = dist[u] + d(nodes[u], nodes[v]);
            }
        }
    }
    dist[1]
}

#[test]
fn path_matches_brute_force_visibility_graph() {
    // Buffers above zero: with b = 0 the region may pinch to a point, where
    // the funnel (which needs a simple polygon) is not exact.
    for (seed, buffer) in [(7, 2.5), (1, 2.5), (4, 1.0), (6, 0.5)] {
        let f = fixture_2d(10, 600, seed, &[2, 5], &[]);
        let a = analyse_planar(&f.demos, &config(buffer)).expect("the fixture is consistent");
        let reference = reference_length(&a.buffered.polygon, a.region.start, a.region.target);
        let got = length(&a.path);
        assert!(
            ((got - reference) / reference).abs() <= 1e-6,
            "seed {seed}, buffer {buffer}: funnel {got} mm, visibility graph {reference} mm"
        );
        assert!((a.plan.evidence.path_length_mm - got).abs() < 1e-9);
    }
}

#[test]
fn path_is_shorter_than_every_demonstration() {
    let (f, a) = analysis(2.5);
    let path = a.plan.evidence.path_length_mm;
    for (truth, fitted) in f.truth.iter().zip(&a.fitted) {
        assert!(
            path < length3(truth),
            "path {path} vs true demo {}",
            length3(truth)
        );
        assert!(
            path < length(fitted),
            "path {path} vs fitted demo {}",
            length(fitted)
        );
    }
    assert!(path < a.plan.evidence.shortest_demo_mm);
    eprintln!(
        "2D table: mean demo {:.0} mm, shortest demo {:.0} mm, robot path {:.0} mm (buffer {} mm, {} demos, zones {:.1}/{:.1} mm, clearance {:.4} mm)",
        a.plan.evidence.mean_demo_mm,
        a.plan.evidence.shortest_demo_mm,
        path,
        a.plan.buffer_mm,
        a.plan.evidence.demos,
        a.plan.start_zone_mm,
        a.plan.target_zone_mm,
        a.plan.evidence.min_clearance_mm
    );
}

/// Parts of `a b` outside the discs, by the segment–circle roots.
fn outside(a: P2, b: P2, discs: &[(P2, f64)]) -> Vec<(P2, P2)> {
    let dx = [b[0] - a[0], b[1] - a[1]];
    let dd = dx[0] * dx[0] + dx[1] * dx[1];
    let mut cuts: Vec<(f64, f64)> = Vec::new();
    for &(c, r) in discs {
        let f = [a[0] - c[0], a[1] - c[1]];
        let bq = 2.0 * (f[0] * dx[0] + f[1] * dx[1]);
        let cq = f[0] * f[0] + f[1] * f[1] - r * r;
        let disc = bq * bq - 4.0 * dd * cq;
        if disc > 0.0 {
            let s = disc.sqrt();
            cuts.push((
                ((-bq - s) / (2.0 * dd)).max(0.0),
                ((-bq + s) / (2.0 * dd)).min(1.0),
            ));
        }
    }
    let at = |t: f64| [a[0] + t * dx[0], a[1] + t * dx[1]];
    // Sample the free parameter range finely between cut ends.
    let mut free = vec![(0.0, 1.0)];
    for (c0, c1) in cuts {
        if c0 >= c1 {
            continue;
        }
        free = free
            .into_iter()
            .flat_map(|(f0, f1): (f64, f64)| {
                let mut out = Vec::new();
                if c0 > f0 {
                    out.push((f0, c0.min(f1)));
                }
                if c1 < f1 {
                    out.push((c1.max(f0), f1));
                }
                out.into_iter().filter(|(x, y)| x < y).collect::<Vec<_>>()
            })
            .collect();
    }
    free.into_iter().map(|(t0, t1)| (at(t0), at(t1))).collect()
}

fn seg_seg(a: P2, b: P2, c: P2, e: P2) -> f64 {
    if proper_cross(a, b, c, e) {
        return 0.0;
    }
    seg_point(a, c, e)
        .min(seg_point(b, c, e))
        .min(seg_point(c, a, b))
        .min(seg_point(e, a, b))
}

#[test]
fn clearance_to_region_boundary_is_at_least_the_buffer_outside_the_zones() {
    let (_, a) = analysis(2.5);
    let zones = [
        (a.region.start, a.buffered.start_zone_mm),
        (a.region.target, a.buffered.target_zone_mm),
    ];
    let poly = &a.region.boundary;
    let n = poly.len();
    let mut least = f64::INFINITY;
    for w in a.path.windows(2) {
        for (p, q) in outside(w[0], w[1], &zones) {
            for i in 0..n {
                least = least.min(seg_seg(p, q, poly[i], poly[(i + 1) % n]));
            }
            // and the free part is inside the region
            let mid = [(p[0] + q[0]) / 2.0, (p[1] + q[1]) / 2.0];
            assert!(inside_or_on(mid, poly), "path leaves the region at {mid:?}");
        }
    }
    assert!(least >= 2.5 - 1e-9, "clearance {least} mm < buffer");
    assert!((a.plan.evidence.min_clearance_mm - least).abs() < 1e-9);
    // The zones are small: a few buffers, not the whole course.
    assert!(a.buffered.start_zone_mm < 30.0 && a.buffered.target_zone_mm < 30.0);
}

#[test]
fn path_avoids_the_true_obstacles() {
    let (_, a) = analysis(2.5);
    for w in a.plan.path_mm.windows(2) {
        for o in &OBSTACLES_2D {
            let dist = segment_box_distance(w[0], w[1], o, true);
            assert!(
                dist > 1.0,
                "path segment {:?} within {dist} mm of obstacle {o:?}",
                w
            );
        }
    }
}

/// Crossing parity of a ray from `p` with a polyline.
fn parity(p: P2, line: &[P2]) -> bool {
    let far = [p[0] + 1e7, p[1] + 3.1e6];
    line.windows(2)
        .filter(|w| proper_cross(p, far, w[0], w[1]))
        .count()
        % 2
        == 1
}

#[test]
fn region_is_the_union_of_regions_between_demonstrations() {
    let (_, a) = analysis(2.5);
    // Independent truth: p lies between demonstrations i and j iff their
    // crossing parities differ (Jordan curve x_i ∪ x_j reversed, eq. 2.5).
    let poly = &a.region.boundary;
    let mut checked = 0;
    let mut inside = 0;
    for ix in 0..120 {
        for iy in 0..80 {
            let p = [-10.0 + ix as f64 * 3.7, -120.0 + iy as f64 * 3.1];
            let near_boundary =
                (0..poly.len()).any(|i| seg_point(p, poly[i], poly[(i + 1) % poly.len()]) < 1e-6);
            let near_demo = a
                .loop_free
                .iter()
                .any(|l| l.windows(2).any(|w| seg_point(p, w[0], w[1]) < 1e-6));
            if near_boundary || near_demo {
                continue;
            }
            let parities: Vec<bool> = a.loop_free.iter().map(|l| parity(p, l)).collect();
            let between = parities.iter().any(|&q| q != parities[0]);
            assert_eq!(inside_or_on(p, poly), between, "at {p:?}");
            checked += 1;
            inside += usize::from(between);
        }
    }
    assert!(
        checked > 9000 && inside > 500,
        "checked {checked}, inside {inside}"
    );
}

fn self_crossings(line: &[P2]) -> usize {
    let mut count = 0;
    for i in 0..line.len().saturating_sub(1) {
        for j in i + 2..line.len().saturating_sub(1) {
            if proper_cross(line[i], line[i + 1], line[j], line[j + 1]) {
                count += 1;
            }
        }
    }
    count
}

#[test]
fn loops_are_removed() {
    let (_, a) = analysis(2.5);
    // Two demonstrations carry a cycloid loop.
    let crossings: Vec<usize> = a.fitted.iter().map(|f| self_crossings(f)).collect();
    eprintln!("self crossings of the fits: {crossings:?}");
    assert!(
        a.plan.evidence.loops_removed >= 2,
        "{}",
        a.plan.evidence.loops_removed
    );
    for l in &a.loop_free {
        assert_eq!(self_crossings(l), 0);
    }
    // The fits of the looped demonstrations did cross themselves.
    assert!(self_crossings(&a.fitted[2]) > 0 && self_crossings(&a.fitted[5]) > 0);
}

#[test]
fn demonstrations_passing_an_obstacle_on_different_sides_are_named() {
    let f = fixture_2d(6, 600, 3, &[], &[1, 4]);
    match analyse_planar(&f.demos, &config(2.5)) {
        Err(FreeSpaceError::DemonstrationsOnDifferentSides {
            side_a,
            side_b,
            clear_radius_mm,
            ..
        }) => {
            let (mut a, mut b) = (side_a.clone(), side_b.clone());
            if a.contains(&"demo_02".to_string()) {
                std::mem::swap(&mut a, &mut b);
            }
            assert_eq!(b, vec!["demo_02".to_string(), "demo_05".to_string()]);
            assert_eq!(a, vec!["demo_01", "demo_03", "demo_04", "demo_06"]);
            assert!(clear_radius_mm > 25.0);
            let message = FreeSpaceError::DemonstrationsOnDifferentSides {
                at_mm: [0.0, 0.0],
                clear_radius_mm,
                side_a,
                side_b,
            }
            .to_string();
            assert!(message.contains("demo_02, demo_05"), "{message}");
        }
        other => panic!("expected a different-sides error, got {other:?}"),
    }
}

#[test]
fn a_buffer_wider_than_the_region_is_refused() {
    let f = fixture_2d(10, 600, 7, &[], &[]);
    let err = analyse_planar(&f.demos, &config(15.0)).expect_err("15 mm cannot fit");
    assert!(matches!(err, FreeSpaceError::BufferTooWide { .. }), "{err}");
}

#[test]
fn one_demonstration_is_not_enough() {
    let f = fixture_2d(1, 100, 7, &[], &[]);
    let err = analyse_planar(&f.demos, &config(2.5)).expect_err("one demo");
    assert_eq!(err, FreeSpaceError::TooFewDemonstrations { found: 1 });
}

#[test]
fn plan_prints_as_a_guarded_subtask_that_parses_back() {
    use phd_analysis::free_space::guarded_subtask;
    use phd_compiler::syntax::ast::{Block, File, Item, SubtaskItem, Task, TaskItem};
    use phd_compiler::Span;
    let (_, a) = analysis(2.5);
    let guarded = guarded_subtask(&a.plan, "approach").expect("finite numbers");
    let file = File {
        leading: Vec::new(),
        task: Some(Task {
            name: phd_compiler::syntax::ast::Ident {
                name: "free_motion".into(),
                span: Span::DETACHED,
            },
            body: Block::new(
                vec![Item::new(
                    TaskItem::Guarded(guarded.clone()),
                    Span::DETACHED,
                )],
                Span::DETACHED,
            ),
            span: Span::DETACHED,
        }),
        trailing: Vec::new(),
        span: Span::DETACHED,
    };
    let text = phd_compiler::printer::print(&file);
    assert!(
        text.contains("buffer 2.5 mm") && text.contains("path_length"),
        "{text}"
    );
    let parsed = phd_compiler::parse(&text);
    assert!(
        parsed.diagnostics.is_empty(),
        "{:?}\n{text}",
        parsed.diagnostics
    );
    assert_eq!(
        parsed.file.task.as_ref().map(|t| &t.body.items[0].kind),
        Some(&TaskItem::Guarded(guarded.clone()))
    );
    // The path's points are the plan's, to the micrometre.
    let SubtaskItem::Path(path) = &guarded.body.items[0].kind else {
        panic!("first item is the path")
    };
    assert_eq!(path.points.len(), a.plan.path_mm.len());
    for (v, p) in path.points.iter().zip(&a.plan.path_mm) {
        for (c, q) in v.components.iter().zip(p) {
            assert!((c - q).abs() <= 0.0005 + 1e-12);
        }
    }
}
