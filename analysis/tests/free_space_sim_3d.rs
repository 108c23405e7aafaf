//! The spatial free-motion analysis (App. III) on the simulator's
//! obstacles3d demonstrations: the shipped CSV files of
//! examples/demos/obstacles3d and fresh sets from
//! `phd_sim::demonstrator::demonstrate`. Checked against independent
//! truth: path lengths measured here, the clearance to the region measured
//! here (the convex hull of the demonstrations' crossings with the plane
//! normal to the path, Fig. AIII.3, recomputed by gift wrapping), the true
//! obstacle of the world file, and the demonstrations' own lengths.

use phd_analysis::free_space::{analyse_spatial, plan_free_motion, FreeMotionConfig};
use phd_demo::Demonstration;

#[path = "free_space_sim_3d/reference.rs"]
mod reference;

use reference::{length, min_clearance, P3};

/// The thesis's 3D buffer (App. III).
const BUFFER_MM: f64 = 2.0;
/// The obstacle of examples/worlds/obstacles3d.toml grown by the sphere's
/// 10 mm radius: the set the sphere centre must avoid.
const BLOCK_LO: P3 = [160.0, -70.0, -10.0];
const BLOCK_HI: P3 = [260.0, 50.0, 140.0];

fn example_demos() -> Vec<Demonstration> {
    read_dir(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../examples/demos/obstacles3d"
    ))
}

fn read_dir(dir: &str) -> Vec<Demonstration> {
    let mut files: Vec<_> = std::fs::read_dir(dir)
        .expect("examples/demos/obstacles3d")
        .map(|e| e.expect("entry").path())
        .filter(|p| p.extension().is_some_and(|e| e == "csv"))
        .collect();
    files.sort();
    files
        .iter()
        .map(|p| {
            let text = std::fs::read_to_string(p).expect("csv");
            phd_demo::read_csv(&text, &p.display().to_string())
                .expect("the example parses")
                .demonstration
        })
        .collect()
}

fn fresh_demos(seed: u64) -> Vec<Demonstration> {
    let world = phd_sim::worlds::builtin("obstacles3d").expect("built-in world");
    phd_sim::demonstrator::demonstrate(&world, 15, seed)
        .into_iter()
        .map(|(d, _)| d)
        .collect()
}

fn config(buffer_mm: f64) -> FreeMotionConfig {
    FreeMotionConfig {
        buffer_mm,
        ..FreeMotionConfig::default()
    }
}

/// Least clearance along `path`, sampled every 0.25 mm, outside the zones.
/// Distance from segment `a b` to the grown block, by dense sampling.
fn block_distance(a: P3, b: P3) -> f64 {
    let mut least = f64::INFINITY;
    for k in 0..=1000 {
        let t = k as f64 / 1000.0;
        let p = [
            a[0] + t * (b[0] - a[0]),
            a[1] + t * (b[1] - a[1]),
            a[2] + t * (b[2] - a[2]),
        ];
        let out: Vec<f64> = (0..3)
            .map(|i| (BLOCK_LO[i] - p[i]).max(p[i] - BLOCK_HI[i]).max(0.0))
            .collect();
        least = least.min((out[0] * out[0] + out[1] * out[1] + out[2] * out[2]).sqrt());
    }
    least
}

/// The figures of one set: (quadrant path, robot path, shortest demo,
/// mean demo, clearance), all measured here.
struct Figures {
    buffer_mm: f64,
    /// None where the quadrant method cannot hold the buffer.
    quadrant_mm: Option<f64>,
    path_mm: f64,
    shortest_mm: f64,
    mean_mm: f64,
    clearance_mm: f64,
    zones_mm: [f64; 2],
}

/// Checks the properties that must hold for every set and returns the
/// figures.
fn check(name: &str, demos: &[Demonstration], buffer_mm: f64) -> Result<Figures, String> {
    let a = analyse_spatial(demos, &config(buffer_mm)).map_err(|e| format!("{name}: {e}"))?;
    let path_mm = length(&a.path);
    let clearance_mm = min_clearance(&a, &a.path);
    assert!(
        clearance_mm >= buffer_mm - 1e-9,
        "{name}: path clearance {clearance_mm} mm"
    );
    let mut paths = vec![&a.path];
    let quadrant_mm = a.quadrant_path.as_ref().map(|q| {
        let quadrant_mm = length(q);
        assert!(
            path_mm <= quadrant_mm + 1e-9,
            "{name}: path {path_mm} mm > quadrant path {quadrant_mm} mm"
        );
        let c_quadrant = min_clearance(&a, q);
        assert!(
            c_quadrant >= buffer_mm - 1e-9,
            "{name}: quadrant clearance {c_quadrant} mm"
        );
        paths.push(q);
        quadrant_mm
    });
    assert_eq!(
        quadrant_mm.is_none(),
        a.quadrant_error.is_some(),
        "{name}: a baseline or its error"
    );
    for path in paths {
        assert_eq!(
            path.first(),
            a.loop_free[0].first(),
            "{name}: starts at the start"
        );
        assert_eq!(
            path.last(),
            a.loop_free[0].last(),
            "{name}: ends at the target"
        );
        for w in path.windows(2) {
            let d = block_distance(w[0], w[1]);
            assert!(d > 0.0, "{name}: segment {w:?} enters the block");
        }
    }
    // The demonstrations' lengths, from their App. II fits recomputed here.
    let lengths: Vec<f64> = a.fitted.iter().map(|f| length(f)).collect();
    let shortest_mm = lengths.iter().copied().fold(f64::INFINITY, f64::min);
    let mean_mm = lengths.iter().sum::<f64>() / lengths.len() as f64;
    Ok(Figures {
        buffer_mm,
        quadrant_mm,
        path_mm,
        shortest_mm,
        mean_mm,
        clearance_mm,
        zones_mm: [a.zones[0].1, a.zones[1].1],
    })
}

fn report(name: &str, f: &Figures) {
    eprintln!(
        "{name}: mean demo {:.1} mm, shortest demo {:.1} mm, quadrant path {} mm, robot path {:.1} mm, \
         clearance {:.3} mm (b {}), zones {:.1}/{:.1} mm",
        f.mean_mm,
        f.shortest_mm,
        f.quadrant_mm.map_or("none".to_string(), |q| format!("{q:.1}")),
        f.path_mm, f.clearance_mm, f.buffer_mm, f.zones_mm[0], f.zones_mm[1]
    );
}

/// The shipped demonstrations at the thesis's 2 mm buffer.
#[test]
fn example_demonstrations() {
    let f = check("examples/demos/obstacles3d", &example_demos(), BUFFER_MM)
        .unwrap_or_else(|e| panic!("{e}"));
    report("examples/demos/obstacles3d", &f);
    assert!(
        f.quadrant_mm.is_some(),
        "the quadrant method works on the shipped demonstrations"
    );
    assert!(
        f.path_mm < f.shortest_mm,
        "path {} mm, shortest demo {} mm",
        f.path_mm,
        f.shortest_mm
    );
}

/// `plan_free_motion` takes the spatial route for the 3D example and the
/// planar one for the 2D example (planar within `planar_z_range_mm`).
#[test]
fn plan_free_motion_picks_the_route_by_the_data() {
    let demos3 = example_demos();
    assert_eq!(demos3.len(), 15, "the 3D example has 15 demonstrations");
    let plan = plan_free_motion(&demos3, &config(BUFFER_MM)).expect("3D plan");
    assert!(!plan.planar);
    let a = analyse_spatial(&demos3, &config(BUFFER_MM)).expect("3D analysis");
    assert_eq!(plan.path_mm, a.path);
    let demos2 = read_dir(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../examples/demos/obstacles2d"
    ));
    let plan2 = plan_free_motion(&demos2, &FreeMotionConfig::default()).expect("2D plan");
    assert!(plan2.planar);
    eprintln!(
        "examples/demos/obstacles2d: mean demo {:.1} mm, shortest demo {:.1} mm, robot path {:.1} mm, clearance {:.4} mm (b 2.5)",
        plan2.evidence.mean_demo_mm,
        plan2.evidence.shortest_demo_mm,
        plan2.evidence.path_length_mm,
        plan2.evidence.min_clearance_mm
    );
}

/// A buffer the bundle cannot hold anywhere is refused with an error that
/// names the buffer, not a stall or a path outside the region.
#[test]
fn a_buffer_wider_than_the_bundle_is_refused() {
    let e = analyse_spatial(&example_demos(), &config(8.0)).expect_err("8 mm is too wide");
    let text = e.to_string();
    assert!(text.contains("8 mm"), "{text}");
}

/// Where even the wider test cannot hold the buffer (seed 116, 400 mm
/// along), the analysis refuses with the place and the width it found,
/// which is below the buffer.
#[test]
fn a_thin_place_is_named() {
    let e = analyse_spatial(&fresh_demos(116), &config(BUFFER_MM)).expect_err("too thin");
    let text = e.to_string();
    let kept: f64 = text
        .split("keeps at most ")
        .nth(1)
        .and_then(|rest| rest.split(' ').next())
        .and_then(|v| v.parse().ok())
        .unwrap_or_else(|| panic!("no width in: {text}"));
    assert!(kept < BUFFER_MM, "{text}");
    assert!(text.contains("cross-section at ("), "{text}");
}

/// Where the quadrant test cannot hold the buffer (seed 3: a thin place
/// 260 mm along), the baseline fails with the place named and the path
/// still comes from the wider octagon test, keeping the buffer.
#[test]
fn path_where_the_quadrant_method_fails() {
    let demos = fresh_demos(3);
    let f = check("seed 3", &demos, BUFFER_MM).unwrap_or_else(|e| panic!("{e}"));
    report("seed 3", &f);
    let a = analyse_spatial(&demos, &config(BUFFER_MM)).expect("a path");
    let e = a
        .quadrant_error
        .expect("the quadrant method fails on seed 3")
        .to_string();
    assert!(e.contains("cannot advance from"), "{e}");
    assert!(
        f.path_mm < f.shortest_mm,
        "path {} mm, shortest demo {} mm",
        f.path_mm,
        f.shortest_mm
    );
}

/// Fixed fresh seeds in CI.
#[test]
fn fresh_demonstrations() {
    for seed in CI_SEEDS {
        let name = format!("seed {seed}");
        let f = check(&name, &fresh_demos(seed), BUFFER_MM).unwrap_or_else(|e| panic!("{e}"));
        report(&name, &f);
    }
}

const CI_SEEDS: [u64; 3] = [0, 2, 11];

/// The path is shorter than every demonstration (thesis App. III: 479 mm
/// against a shortest demonstration of 490 mm).
#[test]
fn path_is_shorter_than_every_demonstration() {
    for seed in CI_SEEDS {
        let name = format!("seed {seed}");
        let f = check(&name, &fresh_demos(seed), BUFFER_MM).unwrap_or_else(|e| panic!("{e}"));
        assert!(
            f.path_mm < f.shortest_mm,
            "{name}: path {} mm, shortest demo {} mm",
            f.path_mm,
            f.shortest_mm
        );
    }
}

/// 30 fresh seeds (100–129) at `buffer_mm`: prints the figures and which
/// sets the method refuses. A report, not a test: run by
/// `cargo run --release -p phd-analysis --example free_space_sweep [-- BUFFER_MM]`.
#[allow(dead_code)]
pub fn sweep(buffer_mm: f64) {
    let (mut done, mut failed, mut longer, mut no_baseline) = (Vec::new(), Vec::new(), 0, 0);
    for seed in 100..130 {
        let name = format!("seed {seed}");
        match check(&name, &fresh_demos(seed), buffer_mm) {
            Ok(f) => {
                report(&name, &f);
                if f.path_mm >= f.shortest_mm {
                    longer += 1;
                }
                if f.quadrant_mm.is_none() {
                    no_baseline += 1;
                }
                done.push(f);
            }
            Err(e) => {
                eprintln!("{e}");
                failed.push(seed);
            }
        }
    }
    let n = done.len().max(1) as f64;
    let avg = |g: fn(&Figures) -> f64| done.iter().map(g).sum::<f64>() / n;
    let with_baseline: Vec<&Figures> = done.iter().filter(|f| f.quadrant_mm.is_some()).collect();
    let q_mean = with_baseline
        .iter()
        .filter_map(|f| f.quadrant_mm)
        .sum::<f64>()
        / with_baseline.len().max(1) as f64;
    let p_mean =
        with_baseline.iter().map(|f| f.path_mm).sum::<f64>() / with_baseline.len().max(1) as f64;
    eprintln!(
        "sweep at b {buffer_mm} mm: {} of 30 analysed (failed: {failed:?}), quadrant method failed on {no_baseline}; \
         means: demo {:.1}, shortest {:.1}, path {:.1} mm; where the baseline exists: quadrant {q_mean:.1}, path {p_mean:.1} mm; \
         path not shorter than the shortest demo in {longer}",
        done.len(),
        avg(|f| f.mean_mm),
        avg(|f| f.shortest_mm),
        avg(|f| f.path_mm),
    );
}
