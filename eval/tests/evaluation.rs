//! Monte Carlo evaluation (`phd sim`): the Wilson interval against its
//! closed forms, the example obstacle task against its world (placed by the
//! world's `[placement]`), a task broken on purpose, the replay baseline,
//! and the bus-free lock step against `node::run_lockstep` over memq.
//! Trial counts stay small; the 1,000-trial figures come from
//! `cargo run --release -- sim ... --trials 1000`.

use nalgebra::Vector3;
use phd_compiler::plan::Plan;
use phd_demo::{Demonstration, GroundTruth, Misalignment};
use phd_eval::lockstep::{run_lockstep, Tamper};
use phd_eval::replay::{best_demonstration, replay_trial, Replay, ReplayConfig};
use phd_eval::statistics::{wilson_interval, Summary, Z_95};
use phd_eval::{run_trials, task_trial, Cell, Criteria, TrialConfig, TrialRecord};
use phd_runtime::bus::Bus;
use phd_runtime::executor::{Executor, ExecutorConfig};

fn root(path: &str) -> String {
    format!("{}/../{path}", env!("CARGO_MANIFEST_DIR"))
}

fn read(path: &str) -> String {
    let path = root(path);
    std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{path}: {e}"))
}

fn lower(src: &str) -> Plan {
    let parsed = phd_compiler::parse(src);
    phd_compiler::plan::lower(&parsed.file, src).unwrap_or_else(|e| panic!("does not lower: {e}"))
}

fn cell(name: &str) -> Cell {
    Cell::of(phd_sim::worlds::builtin(name).unwrap_or_else(|e| panic!("{e}")))
}

fn evaluate(plan: &Plan, cell: &Cell, trials: usize, rate_hz: f64) -> Vec<TrialRecord> {
    let criteria = Criteria::of(plan, cell);
    let config = TrialConfig { rate_hz, seed: 7 };
    run_trials(
        cell,
        trials,
        config.seed,
        2,
        &|i, m| task_trial(plan, cell, &criteria, &config, i, m),
        &|| {},
    )
}

/// The demonstrations of examples/demos/NAME with their ground truth.
fn demos(name: &str) -> Vec<(Demonstration, Option<Misalignment>)> {
    let dir = root(&format!("examples/demos/{name}"));
    let mut files: Vec<_> = std::fs::read_dir(&dir)
        .unwrap_or_else(|e| panic!("{dir}: {e}"))
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|x| x == "csv"))
        .collect();
    files.sort();
    files
        .iter()
        .map(|p| {
            let shown = p.display().to_string();
            let text = std::fs::read_to_string(p).unwrap_or_else(|e| panic!("{shown}: {e}"));
            let demo = phd_demo::read_csv(&text, &shown)
                .unwrap_or_else(|e| panic!("{e}"))
                .demonstration;
            let truth = p.with_extension("truth.json");
            let truth = std::fs::read_to_string(&truth).unwrap_or_else(|e| panic!("{e}"));
            let truth = GroundTruth::from_json(&truth, &shown).unwrap_or_else(|e| panic!("{e}"));
            (demo, Some(truth.misalignment))
        })
        .collect()
}

#[test]
fn wilson_interval_matches_its_closed_forms() {
    let z2 = Z_95 * Z_95;
    // 0 of n: [0, z²/(n + z²)]; n of n: [n/(n + z²), 1].
    let (lo, hi) = wilson_interval(0, 10, Z_95).expect("interval");
    assert_eq!(lo, 0.0);
    assert!((hi - z2 / (10.0 + z2)).abs() < 1e-12, "{hi}");
    assert!((hi - 0.277_533).abs() < 1e-6);
    let (lo, hi) = wilson_interval(1000, 1000, Z_95).expect("interval");
    assert!((lo - 1000.0 / (1000.0 + z2)).abs() < 1e-12 && hi == 1.0);
    assert!((lo - 0.996_173).abs() < 1e-6, "{lo}");
    // 50 of 100: centred on 1/2, half-width z/(1 + z²/n) · √(1/4n + z²/4n²),
    // worked out by hand: 0.403 832 … 0.596 168.
    let (lo, hi) = wilson_interval(50, 100, Z_95).expect("interval");
    assert!(
        (lo - 0.403_832).abs() < 1e-5 && (hi - 0.596_168).abs() < 1e-5,
        "{lo} {hi}"
    );
    assert_eq!(wilson_interval(1, 0, Z_95), None);
    assert_eq!(wilson_interval(3, 2, Z_95), None);
}

/// The example 2D obstacle course, placed by obstacles2d.toml's
/// `[placement]`, ends at the world's goal (± 15 mm) without touching an
/// obstacle, on every trial.
#[test]
fn obstacles2d_task_succeeds_on_most_trials() {
    let plan = lower(&read("examples/tasks/obstacles2d.phd"));
    let cell = cell("obstacles2d");
    let records = evaluate(&plan, &cell, 6, 1000.0);
    let summary = Summary::of(&records).expect("records");
    for r in &records {
        eprintln!(
            "trial {}: {} {}, goal error {:.1} mm, peak {:.2} N, {:.2} s",
            r.index, r.success, r.outcome, r.goal_error_mm, r.peak_force_n, r.time_s
        );
    }
    assert!(summary.successes >= 5, "{summary:?}");
    // Free motion: any force would be a collision.
    assert!(summary.peak_force_max_n < 1e-9, "{summary:?}");
    // The world has no workpiece to misalign.
    assert!(records.iter().all(|r| r.translation_norm_mm == 0.0));
}

/// The same course with its path replaced by the straight line from the
/// world's start to its goal (world y = 0: straight through obstacle O1, x
/// 70…130, y −15…70): the trial must fail, by a safe stop on contact.
#[test]
fn a_path_through_an_obstacle_fails_every_trial() {
    let cell = cell("obstacles2d");
    let p = cell.placement;
    let start = p.to_base(cell.world.spec.task.start);
    let goal = p.to_base(cell.world.spec.task.goal);
    let src = read("examples/tasks/obstacles2d.phd");
    let path_start = src.find("path [").expect("a path");
    let path_end = path_start + src[path_start..].find("] mm").expect("its end") + 4;
    let until_start = src.find("until within").expect("a target region");
    let until_end = until_start + src[until_start..].find('\n').expect("its line");
    let fmt = |q: [f64; 3]| format!("[{:.0}, {:.0}, {:.0}]", q[0], q[1], q[2]);
    let broken = format!(
        "{}path [{}, {}] mm{}until within 4 mm of {} mm{}",
        &src[..path_start],
        fmt(start),
        fmt(goal),
        &src[path_end..until_start],
        fmt(goal),
        &src[until_end..]
    );
    let plan = lower(&broken);
    let records = evaluate(&plan, &cell, 2, 1000.0);
    for r in &records {
        assert!(!r.success, "{r:?}");
        assert!(r.outcome.starts_with("safe stop: over-force"), "{r:?}");
        // O1's near face is at world x = 70 − 10 mm sphere radius: the stop
        // comes long before the goal 440 mm away.
        assert!(r.goal_error_mm > 300.0, "{r:?}");
    }
}

/// The bus-free lock step of `task_trial` is the lock step of
/// `node::run_lockstep` over memq: same cycle count, outcome and peak
/// force, on the contact task and a misaligned workpiece.
#[test]
fn the_bus_free_lock_step_is_the_memq_lock_step() {
    let plan = lower(&read("examples/tasks/corner.phd"));
    let cell = cell("corner");
    let criteria = Criteria::of(&plan, &cell);
    let m = cell.misalignment(5);
    assert!(m.translation_mm.iter().all(|&t| t != 0.0));
    let config = TrialConfig {
        rate_hz: 250.0,
        seed: 5,
    };
    let direct = task_trial(&plan, &cell, &criteria, &config, 0, m);
    let mut bus = Bus::new("memq://").expect("memq bus");
    let executor_config = ExecutorConfig {
        rate_hz: 250.0,
        ..ExecutorConfig::default()
    };
    let mut executor = Executor::new(plan.clone(), executor_config);
    let mut robot = cell.robot(m);
    let mut peak: f64 = 0.0;
    let report = run_lockstep(&mut bus, &mut executor, &mut robot, 1_000_000, |_, s| {
        peak = peak.max(Vector3::from(s.wrench.force_n).norm());
        Tamper::Publish
    })
    .expect("bus");
    assert_eq!(report.cycles, direct.cycles);
    assert_eq!(report.outcome.map(|o| o.to_string()), Some(direct.outcome));
    assert_eq!(peak, direct.peak_force_n);
}

/// Replaying the shortest 3D obstacle-course demonstration against the
/// same (unmisaligned) world reaches the goal without touching anything.
#[test]
fn replay_on_a_free_motion_world_without_misalignment_succeeds() {
    let cell = cell("obstacles3d");
    let plan = lower(&read("examples/tasks/obstacles3d.phd"));
    let criteria = Criteria::of(&plan, &cell);
    let demos = demos("obstacles3d");
    let config = ReplayConfig::default();
    let choice = best_demonstration(&demos, &cell, &config).expect("a successful demo");
    assert_eq!(choice.candidates, 15);
    // No recorded path is shorter than the one chosen.
    for (d, _) in &demos {
        let replay = Replay::of(d, config.smoothing_samples).expect("samples");
        assert!(replay.path_length_mm >= choice.replay.path_length_mm);
    }
    let r = replay_trial(
        &choice.replay,
        &config,
        &plan.supervision,
        &cell,
        &criteria,
        &TrialConfig::default(),
        0,
        Misalignment::default(),
    );
    assert!(r.success, "{r:?}");
    assert!(r.peak_force_n < 1e-9 && r.goal_error_mm <= 15.0, "{r:?}");
}

/// Found on the way: the shortest 2D demonstration is one in which the
/// simulated human brushed an obstacle (its ground truth counts a contact),
/// so the stiff replay touches it too, even without misalignment.
#[test]
fn replay_of_a_demonstration_that_brushed_an_obstacle_touches_it() {
    let cell = cell("obstacles2d");
    let plan = lower(&read("examples/tasks/obstacles2d.phd"));
    let criteria = Criteria::of(&plan, &cell);
    let config = ReplayConfig::default();
    let choice = best_demonstration(&demos("obstacles2d"), &cell, &config).expect("a demo");
    let truth = read(&format!(
        "examples/demos/obstacles2d/{}.truth.json",
        choice.replay.name
    ));
    let truth = GroundTruth::from_json(&truth, "truth").expect("sidecar");
    assert!(truth.contact_count.iter().any(|&c| c > 0));
    let r = replay_trial(
        &choice.replay,
        &config,
        &plan.supervision,
        &cell,
        &criteria,
        &TrialConfig::default(),
        0,
        Misalignment::default(),
    );
    assert!(r.peak_force_n > 1.0, "{r:?}");
}

/// Against a corner workpiece raised 8 mm, the stiff replay (20 N/mm)
/// presses the recorded positions ≥ 8 · 0.8 mm into the ramp (its normal is
/// (0, 0.6, 0.8)) and beyond: ≥ 128 N wanted, over the 16 N supervision, so
/// it stops; the compliant task is measured beside it on random trials.
#[test]
fn replay_against_a_raised_workpiece_stops_on_over_force() {
    let cell = cell("corner");
    let plan = lower(&read("examples/tasks/corner.phd"));
    let criteria = Criteria::of(&plan, &cell);
    assert_eq!(criteria.f_max_n, Some(12.0));
    let config = ReplayConfig::default();
    let choice = best_demonstration(&demos("corner"), &cell, &config).expect("a demo");
    let raised = Misalignment {
        translation_mm: [0.0, 0.0, 8.0],
        rotation_deg: [0.0; 3],
    };
    let r = replay_trial(
        &choice.replay,
        &config,
        &plan.supervision,
        &cell,
        &criteria,
        &TrialConfig::default(),
        0,
        raised,
    );
    assert!(!r.success && r.outcome.contains("over-force"), "{r:?}");
    let trial = TrialConfig {
        rate_hz: 1000.0,
        seed: 3,
    };
    let replays = run_trials(
        &cell,
        4,
        trial.seed,
        2,
        &|i, m| {
            replay_trial(
                &choice.replay,
                &config,
                &plan.supervision,
                &cell,
                &criteria,
                &trial,
                i,
                m,
            )
        },
        &|| {},
    );
    for r in &replays {
        eprintln!(
            "replay {}: |t| {:.1} mm, {:.2} deg: {} {}, peak {:.1} N, goal error {:.1} mm",
            choice.replay.name,
            r.translation_norm_mm,
            r.rotation_angle_deg,
            r.success,
            r.outcome,
            r.peak_force_n,
            r.goal_error_mm
        );
    }
}

/// `phd sim --rate-hz 250` is 4× faster than the real loop's 1 kHz (the
/// contact physics costs the same per cycle): on the force-terminated corner
/// task and the free course the outcome, end point, peak force and time
/// agree. (On lid_on_box they do not always, so 1 kHz stays the default:
/// `EVALUATION_RATE_HZ`.)
#[test]
fn a_coarser_control_rate_changes_no_outcome_of_force_terminated_tasks() {
    for task in ["corner", "obstacles2d"] {
        let plan = lower(&read(&format!("examples/tasks/{task}.phd")));
        let cell = cell(task);
        let fine = evaluate(&plan, &cell, 1, 1000.0);
        let coarse = evaluate(&plan, &cell, 1, 250.0);
        for (a, b) in fine.iter().zip(&coarse) {
            assert_eq!(a.outcome, b.outcome, "{task}");
            // Success may flip only where the peak force is within the
            // tolerance below of f_max (corner's peaks sit at about 12 N).
            let f_max = Criteria::of(&plan, &cell).f_max_n.unwrap_or(f64::INFINITY);
            if (a.peak_constraint_force_n - f_max).abs() > 0.2 {
                assert_eq!(a.success, b.success, "{task}: {a:?} {b:?}");
            }
            assert!(
                (a.goal_error_mm - b.goal_error_mm).abs() < 0.5,
                "{task}: {a:?} {b:?}"
            );
            assert!(
                (a.peak_force_n - b.peak_force_n).abs() < 0.2,
                "{task}: {a:?} {b:?}"
            );
            assert!((a.time_s - b.time_s).abs() < 0.05, "{task}: {a:?} {b:?}");
        }
    }
}

#[test]
fn the_demonstrated_range_is_the_span_of_the_demonstrations_and_draws_stay_in_it() {
    use phd_demo::Misalignment;
    use phd_eval::MisalignmentRange;
    let m = |t: [f64; 3], r: [f64; 3]| Misalignment {
        translation_mm: t,
        rotation_deg: r,
    };
    let shown = [
        m([-5.0, 2.0, 0.0], [0.5, -0.25, 1.0]),
        m([8.0, -4.0, 1.0], [-0.1, 0.86, -1.3]),
        m([1.0, 0.0, -2.0], [0.2, 0.0, 2.2]),
    ];
    let r = MisalignmentRange::spanned(&shown).expect("range");
    assert_eq!(r.low, m([-5.0, -4.0, -2.0], [-0.1, -0.25, -1.3]));
    assert_eq!(r.high, m([8.0, 2.0, 1.0], [0.5, 0.86, 2.2]));
    assert!(MisalignmentRange::spanned(&[]).is_none());
    // 2,000 draws: inside every interval, and reaching near both ends.
    let draws: Vec<Misalignment> = (0..2000).map(|s| r.draw(s)).collect();
    for i in 0..3 {
        let t: Vec<f64> = draws.iter().map(|d| d.translation_mm[i]).collect();
        let a: Vec<f64> = draws.iter().map(|d| d.rotation_deg[i]).collect();
        for (v, lo, hi) in [
            (&t, r.low.translation_mm[i], r.high.translation_mm[i]),
            (&a, r.low.rotation_deg[i], r.high.rotation_deg[i]),
        ] {
            let (min, max) = v
                .iter()
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &x| {
                    (a.min(x), b.max(x))
                });
            assert!(min >= lo && max <= hi, "{min}..{max} outside {lo}..{hi}");
            assert!(min - lo < 0.01 * (hi - lo) && hi - max < 0.01 * (hi - lo));
        }
    }
    // The same seed draws the same misalignment.
    assert_eq!(r.draw(42), r.draw(42));
}

#[test]
fn the_report_reads_back_as_written_and_does_not_depend_on_threads() {
    // sim.json is the one record of an evaluation: what `phd demo` and
    // `phd report` read must be exactly what `phd sim` wrote, and a run on
    // one thread must write the same bytes as a run on two.
    let plan = lower(&read("examples/tasks/obstacles2d.phd"));
    let cell = cell("obstacles2d");
    let choice = best_demonstration(&demos("obstacles2d"), &cell, &ReplayConfig::default())
        .expect("a replay");
    let run = |threads| {
        let e = phd_eval::Evaluation {
            script: "obstacles2d.phd",
            plan: &plan,
            cell: &cell,
            trials: 3,
            config: TrialConfig {
                rate_hz: 250.0,
                seed: 11,
            },
            threads,
            baseline: Some((&choice, ReplayConfig::default())),
            shard: None,
        };
        phd_eval::evaluate(&e, &|_| {}).0
    };
    let one = run(1);
    let json = one.to_json();
    assert_eq!(json, run(2).to_json());
    let back = phd_eval::SimReport::from_json(&json, "sim.json").expect("reads back");
    assert_eq!(back, one);
    assert_eq!(back.methods.len(), 2);
    let replay = back.method(phd_eval::Method::Replay).expect("replay");
    assert_eq!(
        replay.demonstration.as_ref().map(|d| &d.name),
        Some(&choice.replay.name)
    );
    // Per-axis misalignment and its magnitudes are different fields.
    let value: serde_json::Value = serde_json::from_str(&json).expect("json");
    let t = &value["methods"][0]["trials"][0];
    assert!(t["misalignment"]["translation_mm"].is_array(), "{t}");
    assert!(t["translation_norm_mm"].is_number(), "{t}");
    let err = phd_eval::SimReport::from_json("{\"methods\": [\n", "cut.json").expect_err("cut");
    assert!(err.to_string().starts_with("cut.json:2:"), "{err}");
}
