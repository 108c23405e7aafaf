//! The shortest path in a region with holes, checked against independent
//! truth: closed forms (a square hole in a rectangle), a brute-force
//! reference written here (Dijkstra over every boundary vertex, with
//! visibility tested by sampling each segment densely, so it shares no
//! geometry with the implementation), and on a real demonstration set
//! whose buffered region encloses holes (obstacles2d, 5 demonstrations,
//! seed 1000, in the robot's base frame as `phd analyze` reads it): the
//! path stays in the region minus the buffer and is no longer than the
//! shortest demonstration.

use phd_analysis::contact::GravityLoad;
use phd_analysis::free_space::visibility::shortest_path_with_holes;
use phd_analysis::free_space::{analyse_planar, FreeMotionConfig};
use phd_analysis::segmentation::{segment, SegmentationOptions};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use support::plane::{d, length, seg_point, P2};

mod support;

fn ring_distance(p: P2, ring: &[P2]) -> f64 {
    (0..ring.len())
        .map(|i| seg_point(p, ring[i], ring[(i + 1) % ring.len()]))
        .fold(f64::INFINITY, f64::min)
}

/// Winding-free crossing count (even-odd).
fn strictly_inside(p: P2, ring: &[P2]) -> bool {
    let mut inside = false;
    for i in 0..ring.len() {
        let (a, b) = (ring[i], ring[(i + 1) % ring.len()]);
        if (a[1] > p[1]) != (b[1] > p[1])
            && p[0] < a[0] + (p[1] - a[1]) / (b[1] - a[1]) * (b[0] - a[0])
        {
            inside = !inside;
        }
    }
    inside
}

/// In the closed outer ring and not strictly inside a hole (`tol` mm).
fn free(p: P2, outer: &[P2], holes: &[Vec<P2>], tol: f64) -> bool {
    let in_outer = ring_distance(p, outer) <= tol || strictly_inside(p, outer);
    in_outer
        && holes
            .iter()
            .all(|h| ring_distance(p, h) <= tol || !strictly_inside(p, h))
}

/// The segment sampled every `step` mm lies in the free space.
fn sampled_visible(a: P2, b: P2, outer: &[P2], holes: &[Vec<P2>], step: f64) -> bool {
    let n = (d(a, b) / step).ceil().max(1.0) as usize;
    // Coarse to fine, so that a blocked segment is found blocked early.
    let mut k = n.next_power_of_two();
    let mut seen = vec![false; n + 1];
    while k >= 1 {
        for i in (0..=n).step_by(k) {
            if !seen[i] {
                seen[i] = true;
                let t = i as f64 / n as f64;
                let p = [a[0] + t * (b[0] - a[0]), a[1] + t * (b[1] - a[1])];
                if !free(p, outer, holes, 1e-6) {
                    return false;
                }
            }
        }
        k /= 2;
    }
    true
}

/// Brute-force reference: Dijkstra over start, target and every vertex of
/// every ring, edges where sampling finds the segment free.
fn reference_length(outer: &[P2], holes: &[Vec<P2>], start: P2, target: P2, step: f64) -> f64 {
    let mut nodes = vec![start, target];
    nodes.extend(outer.iter().copied());
    nodes.extend(holes.iter().flatten().copied());
    let n = nodes.len();
    let mut dist = vec![f64::INFINITY; n];
    let mut done = vec![false; n];
    dist[0] = 0.0;
    while let Some(u) = (0..n)
        .filter(|&k| !done[k] && dist[k].is_finite())
        .min_by(|&a, &b| dist[a].total_cmp(&dist[b]))
    {
        done[u] = true;
        if u == 1 {
            break;
        }
        for v in 0..n {
            let through = dist[u] + d(nodes[u], nodes[v]);
            if !done[v]
                && through < dist[v]
                && sampled_visible(nodes[u], nodes[v], outer, holes, step)
            {
                dist[v] = through;
            }
        }
    }
    dist[1]
}

fn rect(x0: f64, y0: f64, x1: f64, y1: f64) -> Vec<P2> {
    vec![[x0, y0], [x1, y0], [x1, y1], [x0, y1]]
}

/// The path itself lies in the free space (sampled every 0.01 mm).
fn assert_inside(path: &[P2], outer: &[P2], holes: &[Vec<P2>]) {
    for w in path.windows(2) {
        assert!(
            sampled_visible(w[0], w[1], outer, holes, 0.01),
            "segment {:?} → {:?} leaves the free space",
            w[0],
            w[1]
        );
    }
}

#[test]
fn a_square_hole_in_a_rectangle_is_passed_round_its_corners_on_the_shorter_side() {
    let outer = rect(0.0, 0.0, 100.0, 40.0);
    let (start, target) = ([5.0, 20.0], [95.0, 20.0]);
    // Hole 40..60 × 15..35: below it the corners (40, 15) and (60, 15),
    // by hand 2·√(35² + 5²) + 20; above it 2·√(35² + 15²) + 20.
    let holes = vec![rect(40.0, 15.0, 60.0, 35.0)];
    let below = 2.0 * (35.0f64.powi(2) + 5.0f64.powi(2)).sqrt() + 20.0;
    let above = 2.0 * (35.0f64.powi(2) + 15.0f64.powi(2)).sqrt() + 20.0;
    assert!(below < above);
    let path = shortest_path_with_holes(&outer, &holes, start, target).expect("a path");
    assert!(
        (length(&path) - below).abs() < 1e-9,
        "{} mm, by hand {below} mm",
        length(&path)
    );
    assert_eq!(path, vec![start, [40.0, 15.0], [60.0, 15.0], target]);
    assert_inside(&path, &outer, &holes);
    // Mirrored, the shorter side is above.
    let holes = vec![rect(40.0, 5.0, 60.0, 25.0)];
    let path = shortest_path_with_holes(&outer, &holes, start, target).expect("a path");
    assert_eq!(path, vec![start, [40.0, 25.0], [60.0, 25.0], target]);
}

#[test]
fn a_hole_off_the_straight_line_is_not_a_detour() {
    let outer = rect(0.0, 0.0, 100.0, 40.0);
    let holes = vec![rect(40.0, 25.0, 60.0, 35.0)];
    let path = shortest_path_with_holes(&outer, &holes, [5.0, 20.0], [95.0, 10.0]).expect("a path");
    assert_eq!(path, vec![[5.0, 20.0], [95.0, 10.0]]);
}

#[test]
fn a_hole_that_closes_the_way_leaves_no_path() {
    let outer = rect(0.0, 0.0, 100.0, 40.0);
    // A hole reaching across the region, over both walls.
    let holes = vec![rect(40.0, -1.0, 60.0, 41.0)];
    assert!(shortest_path_with_holes(&outer, &holes, [5.0, 20.0], [95.0, 20.0]).is_err());
}

/// A concave outer contour (a wall from below) with two holes: the path
/// must weave between them and round the wall.
#[test]
fn matches_the_brute_force_reference_on_a_concave_region_with_two_holes() {
    let outer = vec![
        [0.0, 0.0],
        [45.0, 0.0],
        [45.0, 30.0],
        [55.0, 30.0],
        [55.0, 0.0],
        [120.0, 0.0],
        [120.0, 60.0],
        [0.0, 60.0],
    ];
    let holes = vec![
        vec![[20.0, 25.0], [30.0, 45.0], [15.0, 50.0]],
        rect(75.0, 20.0, 90.0, 45.0),
    ];
    let (start, target) = ([5.0, 10.0], [115.0, 10.0]);
    let path = shortest_path_with_holes(&outer, &holes, start, target).expect("a path");
    let reference = reference_length(&outer, &holes, start, target, 0.01);
    assert!(
        (length(&path) - reference).abs() < 1e-6,
        "{} mm, reference {reference} mm",
        length(&path)
    );
    assert_inside(&path, &outer, &holes);
}

/// Random square holes in a rectangle, seeded: the implementation and the
/// reference agree on every layout.
#[test]
fn matches_the_brute_force_reference_on_random_holes() {
    let outer = rect(0.0, 0.0, 200.0, 80.0);
    let (start, target) = ([2.0, 40.0], [198.0, 40.0]);
    for seed in 0..12u64 {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let mut holes: Vec<Vec<P2>> = Vec::new();
        while holes.len() < 4 {
            let (x, y) = (rng.random_range(20.0..170.0), rng.random_range(5.0..60.0));
            let s = rng.random_range(5.0..15.0);
            let apart = holes.iter().all(|h| {
                let (hx, hy) = (h[0][0], h[0][1]);
                let hs = h[1][0] - hx;
                x > hx + hs + 1.0 || hx > x + s + 1.0 || y > hy + hs + 1.0 || hy > y + s + 1.0
            });
            if apart {
                holes.push(rect(x, y, x + s, y + s));
            }
        }
        let path = shortest_path_with_holes(&outer, &holes, start, target).expect("a path");
        let reference = reference_length(&outer, &holes, start, target, 0.02);
        assert!(
            (length(&path) - reference).abs() < 1e-6,
            "seed {seed}: {} mm, reference {reference} mm",
            length(&path)
        );
        assert_inside(&path, &outer, &holes);
    }
}

/// The free-motion parts `phd analyze` analyses for obstacles2d with 5
/// demonstrations at seed 1000: through the CSV files, in the RV-M1's base
/// frame, the first segment with motion.
fn seed_1000_demos() -> Vec<phd_demo::Demonstration> {
    let world = phd_sim::worlds::builtin("obstacles2d").expect("built-in world");
    let placement = world.spec.placement_for(Some("rv_m1"));
    let demos: Vec<phd_demo::Demonstration> = phd_sim::demonstrator::demonstrate(&world, 5, 1000)
        .into_iter()
        .map(|(demo, _)| {
            let text = phd_demo::write_csv(&demo, &[]);
            let read = phd_demo::read_csv(&text, "demo.csv").expect("round trip");
            placement.apply(&read.demonstration)
        })
        .collect();
    let opts = SegmentationOptions {
        gravity: GravityLoad {
            tool_mass_kg: world.spec.tool_mass_kg,
            gravity_m_per_s2: [0.0, 0.0, -9.81],
        },
        ..SegmentationOptions::default()
    };
    let segmentation = segment(&demos, &opts).expect("segments");
    let longest = (0..segmentation.segments[0].len())
        .max_by_key(|&k| segmentation.segments[0][k].end - segmentation.segments[0][k].start)
        .expect("a segment");
    demos
        .iter()
        .zip(&segmentation.segments)
        .map(|(d, s)| phd_demo::Demonstration {
            name: d.name.clone(),
            samples: d.samples[s[longest].start..s[longest].end].to_vec(),
        })
        .collect()
}

#[test]
fn a_real_set_whose_buffered_region_has_holes_keeps_the_buffer() {
    let config = FreeMotionConfig::default();
    let a = analyse_planar(&seed_1000_demos(), &config).expect("the set analyses");
    assert!(
        !a.buffered.holes.is_empty(),
        "this set's buffered region encloses holes (the case under test)"
    );
    let (outer, holes) = (&a.buffered.polygon, &a.buffered.holes);
    assert_inside(&a.path, outer, holes);
    // At least the buffer from the region's boundary outside the zones,
    // sampled every 0.05 mm.
    let zones = [
        (a.region.start, a.buffered.start_zone_mm),
        (a.region.target, a.buffered.target_zone_mm),
    ];
    for w in a.path.windows(2) {
        let n = (d(w[0], w[1]) / 0.05).ceil().max(1.0) as usize;
        for i in 0..=n {
            let t = i as f64 / n as f64;
            let p = [
                w[0][0] + t * (w[1][0] - w[0][0]),
                w[0][1] + t * (w[1][1] - w[0][1]),
            ];
            if zones.iter().all(|&(c, r)| d(p, c) >= r) {
                let clear = ring_distance(p, &a.region.boundary);
                assert!(clear >= config.buffer_mm - 1e-6, "{p:?}: {clear} mm");
            }
        }
    }
    let got = length(&a.path);
    assert!(got <= a.plan.evidence.shortest_demo_mm);
    // Sampling every 0.5 mm cannot see holes thinner than that, so the
    // reference may cut through them: it is shorter by at most their size.
    let reference = reference_length(outer, holes, a.region.start, a.region.target, 0.5);
    assert!(
        got >= reference - 1e-6 && got - reference < 1e-2,
        "{got} mm, reference {reference} mm"
    );
}

/// A demonstration sampled every `step_mm` along a polyline, noise-free.
fn demo(name: &str, corners: &[P2], step_mm: f64) -> phd_demo::Demonstration {
    let mut points = vec![corners[0]];
    for w in corners.windows(2) {
        let n = (d(w[0], w[1]) / step_mm).ceil() as usize;
        for i in 1..=n {
            let t = i as f64 / n as f64;
            points.push([
                w[0][0] + t * (w[1][0] - w[0][0]),
                w[0][1] + t * (w[1][1] - w[0][1]),
            ]);
        }
    }
    phd_demo::Demonstration {
        name: name.into(),
        samples: points
            .iter()
            .enumerate()
            .map(|(i, p)| phd_demo::Sample {
                t_s: i as f64 * 0.05,
                position_mm: [p[0], p[1], 50.0],
                force_n: [0.0; 3],
                grip_closed: true,
            })
            .collect(),
    }
}

/// Three demonstrations that leave an area on the straight line from
/// start to target that no pair of them sweeps: `b` hooks back round it
/// (its pair region with `a` has a pocket opening to the left) and `c`
/// closes the pocket's mouth. The path must go round the area with the
/// buffer, not through it.
#[test]
fn an_area_no_pair_of_demonstrations_sweeps_is_gone_round_with_the_buffer() {
    let (s, t) = ([0.0, 0.0], [100.0, 0.0]);
    let demos = vec![
        demo("a", &[s, [20.0, -30.0], [80.0, -30.0], t], 1.0),
        demo(
            "b",
            &[
                s,
                [60.0, -10.0],
                [60.0, 10.0],
                [40.0, 10.0],
                [40.0, 30.0],
                [100.0, 30.0],
                t,
            ],
            1.0,
        ),
        demo("c", &[s, [42.0, 28.0], [42.0, -8.0], t], 1.0),
    ];
    let config = FreeMotionConfig::default();
    let a = analyse_planar(&demos, &config).expect("the demonstrations analyse");
    assert_eq!(
        a.region.holes.len(),
        1,
        "the pocket is a hole of the region"
    );
    // The pocket's centre is in no pair's region (filling the hole, as
    // the outermost boundaries of §2.2.3 would, puts it inside).
    assert!(!a.region.contains([50.0, 0.0]));
    let (outer, holes) = (&a.buffered.polygon, &a.buffered.holes);
    assert!(!holes.is_empty());
    assert_inside(&a.path, outer, holes);
    assert!(
        a.plan.evidence.min_clearance_mm >= config.buffer_mm,
        "clearance {} mm",
        a.plan.evidence.min_clearance_mm
    );
    // No point of the path lies in the unswept pocket: every sample at
    // least the buffer from it or outside the zones' reach.
    let pocket = &a.region.holes[0];
    for w in a.path.windows(2) {
        for i in 0..=200 {
            let k = i as f64 / 200.0;
            let p = [
                w[0][0] + k * (w[1][0] - w[0][0]),
                w[0][1] + k * (w[1][1] - w[0][1]),
            ];
            assert!(!strictly_inside(p, pocket), "{p:?} is in the pocket");
        }
    }
    let got = length(&a.path);
    let reference = reference_length(outer, holes, a.region.start, a.region.target, 0.02);
    assert!(
        (got - reference).abs() < 1e-6,
        "{got} mm, reference {reference} mm"
    );
    assert!(got <= a.plan.evidence.shortest_demo_mm);
}
