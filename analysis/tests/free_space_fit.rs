//! App. II piecewise-linear fit and its acceptance criterion, loop removal
//! (eq. 2.2) and re-parameterisation by distance, against hand-computed
//! values and known geometry.

use phd_analysis::free_space::fit::{
    acceptance_threshold_mm2, arc_lengths, piecewise_linear_fit, resample_by_distance,
};
use phd_analysis::free_space::loops::{remove_loops_2d, remove_loops_3d};
use phd_analysis::free_space::NoiseModel;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

fn close(a: f64, b: f64, tol: f64) -> bool {
    (a - b).abs() <= tol
}

#[test]
fn gaussian_threshold_by_hand() {
    let g = |sigma_mm| NoiseModel::Gaussian { sigma_mm };
    // eq. AII.15, N = 8: 8 + 2·√16 = 16.
    assert!(close(acceptance_threshold_mm2(g(1.0), 8, 1), 16.0, 1e-12));
    // σ = 2 scales by σ² = 4.
    assert!(close(acceptance_threshold_mm2(g(2.0), 8, 1), 64.0, 1e-12));
    // N = 2: 2 + 2·√4 = 6.
    assert!(close(acceptance_threshold_mm2(g(1.0), 2, 1), 6.0, 1e-12));
    // 3D (eq. AII.17, N → 2N), N = 8: 16 + 2·√32 = 27.313708498984759.
    assert!(close(
        acceptance_threshold_mm2(g(1.0), 8, 2),
        27.313_708_498_984_76,
        1e-12
    ));
    // 3D, N = 1, σ = 0.5: 0.25·(2 + 2·√4) = 1.5.
    assert!(close(acceptance_threshold_mm2(g(0.5), 1, 2), 1.5, 1e-12));
}

#[test]
fn uniform_threshold_by_hand() {
    let u = |half_width_mm| NoiseModel::Uniform { half_width_mm };
    // eq. AII.16, a = 2, N = 5: 4/3·(5 + 2·√4) = 12.
    assert!(close(acceptance_threshold_mm2(u(2.0), 5, 1), 12.0, 1e-12));
    // a = 3, N = 20: 3·(20 + 2·√16) = 84.
    assert!(close(acceptance_threshold_mm2(u(3.0), 20, 1), 84.0, 1e-12));
    // 3D, a = 2, N = 5 → 2N = 10: 4/3·(10 + 2·√8) = 20.875805666...
    assert!(close(
        acceptance_threshold_mm2(u(2.0), 5, 2),
        4.0 / 3.0 * (10.0 + 2.0 * 8f64.sqrt()),
        1e-12
    ));
    assert!(close(
        acceptance_threshold_mm2(u(2.0), 5, 2),
        20.875805666,
        1e-8
    ));
}

#[test]
fn noisy_straight_line_is_one_segment() {
    let mut rng = ChaCha8Rng::seed_from_u64(1);
    let pts: Vec<[f64; 2]> = (0..2000)
        .map(|i| {
            let x = i as f64 * 0.25;
            [
                x + rng.random_range(-2.0..2.0),
                0.3 * x + 10.0 + rng.random_range(-2.0..2.0),
            ]
        })
        .collect();
    let fit = piecewise_linear_fit(&pts, &[], NoiseModel::Uniform { half_width_mm: 2.0 });
    // A handful of segments for 2000 samples (a test at every N rejects a
    // long run now and then by chance), every vertex on the true line
    // within the noise, and the length of the true line within 0.5 %,
    // where the raw samples' zig-zag is many times longer.
    assert!(fit.len() <= 6, "{} vertices: {fit:?}", fit.len());
    for v in &fit {
        let off = (v[1] - (0.3 * v[0] + 10.0)).abs() / 1.09f64.sqrt();
        assert!(off < 1.5, "vertex {v:?} is {off} mm off the line");
    }
    let len = |p: &[[f64; 2]]| {
        p.windows(2)
            .map(|w| (w[1][0] - w[0][0]).hypot(w[1][1] - w[0][1]))
            .sum::<f64>()
    };
    let true_len = 500.0 * 1.09f64.sqrt();
    assert!(
        (len(&fit) - true_len).abs() < 0.005 * true_len,
        "{} vs {true_len}",
        len(&fit)
    );
    assert!(len(&pts) > 3.0 * true_len);
}

#[test]
fn corner_is_found() {
    let mut rng = ChaCha8Rng::seed_from_u64(2);
    let mut pts = Vec::new();
    for i in 0..400 {
        pts.push([
            i as f64 * 0.5 + rng.random_range(-1.0..1.0),
            rng.random_range(-1.0..1.0),
        ]);
    }
    for i in 1..400 {
        pts.push([
            200.0 + rng.random_range(-1.0..1.0),
            i as f64 * 0.5 + rng.random_range(-1.0..1.0),
        ]);
    }
    let fit = piecewise_linear_fit(&pts, &[], NoiseModel::Uniform { half_width_mm: 1.0 });
    // A corner vertex near (200, 0), and few segments in all.
    assert!(fit.len() <= 7, "{fit:?}");
    assert!(
        fit.iter().any(|p| (p[0] - 200.0).hypot(p[1]) < 6.0),
        "no vertex near the corner: {fit:?}"
    );
    let last = fit[fit.len() - 1];
    assert!((last[0] - 200.0).abs() < 3.0 && (last[1] - 199.5).abs() < 3.0);
}

#[test]
fn gripper_event_starts_a_segment_exactly() {
    // A straight line: without the event it would be one segment.
    let pts: Vec<[f64; 3]> = (0..100).map(|i| [i as f64, 2.0 * i as f64, 5.0]).collect();
    let fit = piecewise_linear_fit(&pts, &[37], NoiseModel::Gaussian { sigma_mm: 1.0 });
    assert_eq!(fit.len(), 3, "{fit:?}");
    assert_eq!(&fit[1..], &[pts[37], pts[99]]);
    // The first vertex averages the samples within the noise of the first
    // one: still on the line, within 3σ of the first sample.
    let f = fit[0];
    assert!(
        (f[1] - 2.0 * f[0]).abs() < 1e-12 && f[0].hypot(f[1]) <= 3.0,
        "{f:?}"
    );
}

#[test]
fn arc_length_and_resampling_by_distance() {
    let l = [[0.0, 0.0], [10.0, 0.0], [10.0, 10.0]];
    assert_eq!(arc_lengths(&l), vec![0.0, 10.0, 20.0]);
    let r = resample_by_distance(&l, 2.5);
    assert_eq!(r.len(), 9);
    for (k, p) in r.iter().enumerate() {
        let s = 2.5 * k as f64;
        let want = if s <= 10.0 {
            [s, 0.0]
        } else {
            [10.0, s - 10.0]
        };
        assert!(
            close(p[0], want[0], 1e-12) && close(p[1], want[1], 1e-12),
            "{k}: {p:?}"
        );
    }
}

#[test]
fn planar_loop_is_cut_at_the_crossing() {
    // Goes right, up, back left across its own first leg, then away:
    // (0,0)→(10,0)→(10,5)→(5,5)→(5,-5)→(20,-5). The leg (5,5)→(5,-5)
    // crosses the first leg at (5,0), which closes the loop.
    let l = [
        [0.0, 0.0],
        [10.0, 0.0],
        [10.0, 5.0],
        [5.0, 5.0],
        [5.0, -5.0],
        [20.0, -5.0],
    ];
    let (clean, loops) = remove_loops_2d(&l);
    assert_eq!(loops, 1);
    assert_eq!(
        clean,
        vec![[0.0, 0.0], [5.0, 0.0], [5.0, -5.0], [20.0, -5.0]]
    );
    // A loop-free polyline is unchanged.
    let (same, none) = remove_loops_2d(&clean);
    assert_eq!((same, none), (clean.clone(), 0));
}

#[test]
fn spatial_loop_within_tolerance_is_cut() {
    // A square loop in space returning 0.5 mm above its start edge.
    let l = [
        [0.0, 0.0, 0.0],
        [10.0, 0.0, 0.0],
        [10.0, 10.0, 0.0],
        [5.0, 10.0, 0.5],
        [5.0, -10.0, 0.5],
        [30.0, -10.0, 0.5],
    ];
    let (clean, loops) = remove_loops_3d(&l, 1.0);
    assert_eq!(loops, 1);
    assert_eq!(clean.len(), 4, "{clean:?}");
    assert!(close(clean[1][0], 5.0, 1e-9) && close(clean[1][1], 0.0, 1e-9));
    // With a tighter tolerance it is not a loop.
    assert_eq!(remove_loops_3d(&l, 0.25).1, 0);
}
