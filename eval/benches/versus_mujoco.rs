//! Our compliant-robot step against MuJoCo's on the same scene: the corner
//! world's convex pieces exported as MuJoCo geoms (`phd_sim::export::mjcf`),
//! the sphere pressed by a 1 kHz impedance law into the corner of the floor
//! and the two walls (three contacts), its reference circling 0.5 mm there.
//!
//! Ours: `CompliantRobot::step` alone, and whole trials of
//! examples/tasks/corner.phd (executor, encoded messages and the simulated
//! robot in the loop, as `phd sim` runs them). MuJoCo, where
//! scripts/setup_mujoco.sh made target/mujoco-venv: `mj_step` with the law
//! in C (position actuators) and with the reference set from Python every
//! step (sim/mujoco/bench_mujoco.py), in the same run. Prints the steps per
//! CPU second of each (the thread's CPU time: the machine may be shared)
//! and the ratios ours / MuJoCo, over five rounds that alternate the
//! engines, and the median ratio.
//!
//! `cargo bench -p phd-eval --bench versus_mujoco` (criterion's own
//! figures first, then the comparison).

use std::hint::black_box;
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

use criterion::Criterion;
use nalgebra::Matrix3;
use phd_demo::{Misalignment, Placement};
use phd_eval::cell::Cell;
use phd_eval::trial::{task_trial, Criteria, TrialConfig};
use phd_sim::export::{mjcf, scene, MjcfOptions};
use phd_sim::{Compliance, CompliantRobot, Vec3, World};

const CORNER: &str = include_str!("../../examples/tasks/corner.phd");
/// Reference offset into the corner (into both walls and the floor), mm.
const PRESS_MM: [f64; 3] = [4.0, 4.0, -4.0];
const STIFFNESS_N_PER_MM: f64 = 1.0;

fn corner() -> World {
    phd_sim::worlds::builtin("corner").unwrap_or_else(|e| panic!("corner world: {e}"))
}

/// The robot at the corner of floor and walls, and the pressed reference.
fn robot_in_corner(world: &World) -> (CompliantRobot, Vec3) {
    let m = Misalignment::default();
    let corner = Vec3::from(world.goal_world_mm(&m));
    let reference = corner + world.workpiece_pose(&m).rotation * Vec3::from(PRESS_MM);
    (CompliantRobot::new(world.scene(&m), corner), reference)
}

fn compliance() -> Compliance {
    Compliance {
        stiffness_n_per_mm: [STIFFNESS_N_PER_MM; 3],
        frame: Matrix3::identity(),
    }
}

/// The reference of step `i`: circling 0.5 mm about `centre` once a second.
fn circling(centre: Vec3, i: u64) -> Vec3 {
    let phase = 2.0 * std::f64::consts::PI * (i % 1000) as f64 / 1000.0;
    centre + Vec3::new(0.5 * phase.cos(), 0.5 * phase.sin(), 0.0)
}

/// This thread's CPU time, s (the kernel's schedstat, so a loaded shared
/// machine slows both engines' figures alike), else wall time.
fn cpu_s(wall: &Instant) -> f64 {
    std::fs::read_to_string("/proc/thread-self/schedstat")
        .ok()
        .and_then(|s| s.split_whitespace().next()?.parse::<f64>().ok())
        .map_or_else(|| wall.elapsed().as_secs_f64(), |ns| ns * 1e-9)
}

/// Steps per CPU second of our robot step in the corner, best of three
/// windows of 0.5 s.
fn our_step_rate(world: &World) -> (f64, usize) {
    let (mut robot, centre) = robot_in_corner(world);
    let k = compliance();
    let wall = Instant::now();
    let mut i = 0;
    let mut contacts = 0;
    let mut best: f64 = 0.0;
    for _ in 0..3 {
        let (start, mut n) = (cpu_s(&wall), 0u64);
        while cpu_s(&wall) - start < 0.5 {
            for _ in 0..1000 {
                i += 1;
                let state = black_box(robot.step(circling(centre, i), &k));
                contacts = state.contacts.len();
            }
            n += 1000;
        }
        best = best.max(n as f64 / (cpu_s(&wall) - start));
    }
    (best, contacts)
}

/// Control cycles per CPU second of whole corner trials (seeds 1000–1002),
/// best of three rounds, as the other figures are best of three windows.
fn our_trial_rate(world: &World) -> (f64, u64) {
    let parsed = phd_compiler::parse(CORNER);
    let Ok(plan) = phd_compiler::plan::lower(&parsed.file, CORNER) else {
        panic!("examples/tasks/corner.phd does not lower");
    };
    let cell = Cell::of(world.clone());
    let criteria = Criteria::of(&plan, &cell);
    let config = TrialConfig::default();
    let wall = Instant::now();
    let (mut best, mut successes): (f64, u64) = (0.0, 0);
    for _ in 0..3 {
        let (start, mut cycles) = (cpu_s(&wall), 0);
        successes = 0;
        for (i, seed) in (1000..1003).enumerate() {
            let r = task_trial(&plan, &cell, &criteria, &config, i, cell.misalignment(seed));
            cycles += r.cycles;
            successes += u64::from(r.success);
        }
        best = best.max(cycles as f64 / (cpu_s(&wall) - start));
    }
    (best, successes)
}

fn mujoco_python() -> Option<PathBuf> {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    let python = root.join("target/mujoco-venv/bin/python");
    python.is_file().then_some(python)
}

/// MuJoCo's figures on the same scene (JSON of sim/mujoco/bench_mujoco.py).
fn mujoco_rates(world: &World, python: &Path) -> Result<serde_json::Value, String> {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    let dir = root.join("target/tmp/versus_mujoco");
    std::fs::create_dir_all(&dir).map_err(|e| format!("{}: {e}", dir.display()))?;
    let m = Misalignment::default();
    let exported = scene(world, &m, &Placement::default());
    let options = MjcfOptions {
        stiffness_n_per_mm: STIFFNESS_N_PER_MM,
        ..MjcfOptions::default()
    };
    let model = dir.join("corner.xml");
    std::fs::write(&model, mjcf(&exported, &options)).map_err(|e| e.to_string())?;
    let (_, reference) = robot_in_corner(world);
    let out = std::process::Command::new(python)
        .arg(root.join("sim/mujoco/bench_mujoco.py"))
        .arg(&model)
        .args(reference.iter().map(|c| (c * 1e-3).to_string()))
        .arg("1.5")
        .output()
        .map_err(|e| format!("running {}: {e}", python.display()))?;
    if !out.status.success() {
        return Err(String::from_utf8_lossy(&out.stderr).into_owned());
    }
    serde_json::from_slice(&out.stdout).map_err(|e| e.to_string())
}

fn criterion_figures(world: &World) {
    let mut c = Criterion::default()
        .warm_up_time(Duration::from_millis(300))
        .measurement_time(Duration::from_secs(2))
        .configure_from_args();
    let (mut robot, centre) = robot_in_corner(world);
    let k = compliance();
    let mut i = 0;
    c.bench_function("robot step, sphere pressed into the corner", |b| {
        b.iter(|| {
            i += 1;
            black_box(robot.step(circling(centre, i), &k))
        })
    });
    c.final_summary();
}

fn main() {
    let world = corner();
    criterion_figures(&world);
    // `cargo test --all-targets` runs benches once as a smoke test.
    if !std::env::args().any(|a| a == "--bench") {
        let (mut robot, centre) = robot_in_corner(&world);
        let state = robot.step(centre, &compliance());
        assert_eq!(
            state.contacts.len(),
            3,
            "the sphere should touch floor and walls"
        );
        println!("versus_mujoco: figures with `cargo bench`");
        return;
    }
    let python = mujoco_python();
    if python.is_none() {
        println!("MuJoCo: skipped, no target/mujoco-venv (run scripts/setup_mujoco.sh)");
    }
    // Rounds alternate the engines, so that a machine whose speed drifts
    // over seconds (a shared VM) slows both within a round; the median
    // ratio is the figure.
    let mut ratios = (Vec::new(), Vec::new());
    for round in 1..=ROUNDS {
        let (step, contacts) = our_step_rate(&world);
        let (trial, successes) = our_trial_rate(&world);
        println!("round {round}: ours, robot step in the corner ({contacts} contacts): {step:.0} steps/s");
        println!("round {round}: ours, corner trials with the executor ({successes}/3 succeeded): {trial:.0} steps/s");
        let Some(python) = &python else { continue };
        match mujoco_rates(&world, python) {
            Ok(mj) => {
                let native = mj["native_steps_per_s"].as_f64().unwrap_or(f64::NAN);
                let python_law = mj["python_law_steps_per_s"].as_f64().unwrap_or(f64::NAN);
                println!(
                    "round {round}: MuJoCo {} ({} contacts): {native:.0} steps/s (law in C), {python_law:.0} steps/s (law in Python)",
                    mj["mujoco"], mj["contacts"]
                );
                println!(
                    "round {round}: ratio ours / MuJoCo (law in C): robot step {:.2}, with the executor {:.2}",
                    step / native,
                    trial / native
                );
                ratios.0.push(step / native);
                ratios.1.push(trial / native);
            }
            Err(e) => println!("MuJoCo: failed: {e}"),
        }
    }
    if !ratios.0.is_empty() {
        println!(
            "median of {} rounds, ours / MuJoCo (law in C): robot step {:.2} (range {:.2}-{:.2}), with the executor {:.2} (range {:.2}-{:.2})",
            ratios.0.len(),
            median(&mut ratios.0),
            ratios.0[0],
            ratios.0[ratios.0.len() - 1],
            median(&mut ratios.1),
            ratios.1[0],
            ratios.1[ratios.1.len() - 1],
        );
    }
}

/// Rounds of the comparison.
const ROUNDS: usize = 5;

/// The median of `v`, which is left sorted.
fn median(v: &mut [f64]) -> f64 {
    v.sort_by(f64::total_cmp);
    let n = v.len();
    if n % 2 == 1 {
        v[n / 2]
    } else {
        0.5 * (v[n / 2 - 1] + v[n / 2])
    }
}
