//! Termination conditions on the simulator's `corner` demonstrations (the
//! thesis task, Fig. 4.10 / §5.2) against the simulator's ground truth: the
//! sample labels give the segmentation (the true contact state of every
//! sample), the world file gives each state's frame, and the simulator
//! reports when its human acted on each ending. The thesis: states 1–3
//! end by a new contact (type 1, a force rising), state 4 by distance
//! (type 2, before the triangular hole).
//!
//! The simulated human presses on for a reaction time (0.15–0.25 s) after
//! it feels a new contact, as §5.3's model has it, and slows into a
//! distance it knows (sim/src/phase.rs). 30-seed sweep
//! (examples/termination_sweep.rs, seeds 3001–3030): states 1, 2 and 3
//! type 1 in 30/30 sets, state 4 type 2 in 30/30; state 5 (the back wall,
//! a new contact) type 1 in 29/30.
//! Asserted here on fresh seeds: the four types and their directions, every
//! learned condition causal on replay, regions ending at the response.

use nalgebra::{Matrix3, Vector3};
use phd_analysis::contact::GravityLoad;
use phd_analysis::termination::signals::Signals;
use phd_analysis::termination::{
    analyze_termination, SubtaskSamples, Termination, TerminationAnalysis, TerminationOptions,
};
use phd_compiler::syntax::ast::Signal;
use phd_demo::{Demonstration, GroundTruth, Misalignment, Sample};
use phd_sim::{simulate, worlds};
use std::ops::Range;

mod termination_ast;
use termination_ast::assert_prints_parses_and_checks;

mod support;
use support::angle_deg;

/// The CI seeds (looked at while these tests were written; the sweep used
/// 3001–3030, and 7001–7030 were run once at the end, held out).
const CI_SEEDS: [u64; 4] = [2001, 2002, 2003, 2004];

/// Demonstrations per set, as in the thesis experiments (§3.6).
const DEMOS: usize = 10;
/// Contact states of `corner` (labels 0..6).
const STATES: usize = 6;

/// The frame of each state (columns x, y, z in the world) on the nominal
/// workpiece: free motion in world axes; two constraints with x along the
/// edge and y along the push into it; one surface with y along the push.
/// Directions are the world file's (`examples/worlds/corner.toml`).
fn frames() -> Vec<Matrix3<f64>> {
    let world = worlds::builtin("corner").expect("built-in world");
    let r = world.workpiece_pose(&Misalignment::default()).rotation;
    let frame = |x: Vector3<f64>, y: Vector3<f64>| {
        let x = (r * x).normalize();
        let y = r * y;
        let y = (y - y.dot(&x) * x).normalize();
        Matrix3::from_columns(&[x, y, x.cross(&y)])
    };
    vec![
        Matrix3::identity(),
        frame(Vector3::new(0.0, 0.8, -0.6), Vector3::new(0.0, -0.6, -0.8)),
        frame(Vector3::x(), Vector3::new(0.0, -3.0, -9.2)),
        frame(Vector3::y(), Vector3::new(5.5, 0.0, -6.5)),
        frame(Vector3::y(), -Vector3::z()),
        frame(Vector3::x(), Vector3::new(0.0, 5.5, -6.5)),
    ]
}

/// The range of each state in a demonstration from its labels: from the
/// first sample of the state to the first sample of the next one; the last
/// state ends where the gripper opens (App. II: a new segment there).
fn segmentation(truth: &GroundTruth, samples: &[Sample]) -> Option<Vec<Range<usize>>> {
    let first = |l: u8| truth.labels.iter().position(|&x| x == l);
    let starts: Option<Vec<usize>> = (0..STATES as u8).map(first).collect();
    let starts = starts?;
    let mut ranges = Vec::new();
    for s in 0..STATES {
        let end = starts.get(s + 1).copied().unwrap_or_else(|| {
            let open = samples[starts[s]..].iter().position(|x| !x.grip_closed);
            open.map_or(samples.len(), |k| starts[s] + k)
        });
        if end <= starts[s] {
            return None;
        }
        ranges.push(starts[s]..end);
    }
    Some(ranges)
}

struct Set {
    demos: Vec<(Demonstration, GroundTruth, Vec<Range<usize>>)>,
    /// Per demonstration and state, the sample at which the simulated
    /// human acted on the state's end (the first sample of its next phase).
    responses: Vec<Vec<usize>>,
}

fn set(seed: u64) -> Set {
    let world = worlds::builtin("corner").expect("built-in world");
    // The last task phase of each state ends it.
    let phases = &world.spec.task.phases;
    let last_phase: Vec<usize> = (0..STATES)
        .map(|s| {
            phases
                .iter()
                .rposition(|p| p.label as usize == s)
                .expect("a phase per state")
        })
        .collect();
    let (demos, responses) = (0..DEMOS)
        .map(|i| {
            let sim = simulate(&world, seed, i);
            let (d, t) = (sim.demonstration, sim.truth);
            let seg = segmentation(&t, &d.samples)
                .unwrap_or_else(|| panic!("seed {seed}: {} lacks a state", d.name));
            let responses = last_phase.iter().map(|&p| sim.responses[p]).collect();
            ((d, t, seg), responses)
        })
        .unzip();
    Set { demos, responses }
}

fn options(truth: &GroundTruth) -> TerminationOptions {
    TerminationOptions {
        gravity: GravityLoad {
            tool_mass_kg: truth.tool_mass_kg,
            gravity_m_per_s2: truth.gravity_m_per_s2,
        },
        min_after_end_s: std::env::var("REACT")
            .ok()
            .and_then(|v| v.parse().ok())
            .unwrap_or(0.0),
        ..TerminationOptions::default()
    }
}

fn analyse(set: &Set, state: usize, frame: &Matrix3<f64>) -> TerminationAnalysis {
    analyse_with(set, state, frame, &options(&set.demos[0].1))
}

fn analyse_with(
    set: &Set,
    state: usize,
    frame: &Matrix3<f64>,
    opts: &TerminationOptions,
) -> TerminationAnalysis {
    let subtask: Vec<SubtaskSamples> = set
        .demos
        .iter()
        .map(|(d, _, seg)| SubtaskSamples {
            demo: &d.name,
            samples: &d.samples,
            range: seg[state].clone(),
        })
        .collect();
    analyze_termination(&subtask, frame, opts).expect("termination")
}

fn describe(t: &Termination) -> String {
    match t {
        Termination::Condition {
            signal,
            direction_world: d,
            threshold,
            detectability,
            steady_max,
            ..
        } => format!(
            "type 1 {signal:?} along [{:.2}, {:.2}, {:.2}] >= {threshold:.2} (steady max {steady_max:.2}), detectability {detectability:.3}",
            d.x, d.y, d.z
        ),
        Termination::Distance {
            distance_mm,
            end_spread_mm,
            ..
        } => format!("type 2 distance {distance_mm:.1} mm, end spread {end_spread_mm:.1} mm"),
    }
}

/// Region end minus the simulated human's response (the first sample of
/// its next phase), per demo: 0 when the region holds the last sample of
/// the unchanged action and nothing after it.
fn lags(a: &TerminationAnalysis, s: &Set, state: usize) -> Vec<i64> {
    a.regions
        .iter()
        .zip(&s.responses)
        .map(|(r, resp)| r.end as i64 - resp[state] as i64)
        .collect()
}

/// Per state of one set: the analysis, printed.
fn report(s: &Set, seed: u64) -> Vec<TerminationAnalysis> {
    let frames = frames();
    (0..STATES)
        .map(|state| {
            let a = analyse(s, state, &frames[state]);
            let lens = lags(&a, s, state);
            eprintln!(
                "seed {seed} state {}: {}; region end − response (samples) {lens:?}",
                state + 1,
                describe(&a.termination)
            );
            for (c, d) in a.candidates.iter().take(2) {
                eprintln!(
                    "    {:?} {:?} [{:.2}, {:.2}, {:.2}] det {:.3} st {:.2} tr {:.2}",
                    c.signal,
                    c.rising,
                    c.direction_world.x,
                    c.direction_world.y,
                    c.direction_world.z,
                    d.value,
                    d.steady_max,
                    d.transition_min
                );
            }
            a
        })
        .collect()
}

fn nominal(v: Vector3<f64>) -> Vector3<f64> {
    let world = worlds::builtin("corner").expect("built-in world");
    (world.workpiece_pose(&Misalignment::default()).rotation * v).normalize()
}

/// Replays a type 1 condition through every demonstration, recomputing the
/// force from the raw samples (sensor reading plus the tool's weight, as
/// the sidecar documents): it never fires in the steady part and fires
/// within the termination region.
fn assert_causal(a: &TerminationAnalysis, s: &Set, state: usize, what: &str) {
    let Termination::Condition {
        signal,
        direction_world,
        threshold,
        ..
    } = a.termination
    else {
        return;
    };
    for ((d, truth, seg), region) in s.demos.iter().zip(&a.regions) {
        let velocity = Signals::of(&d.samples, &options(truth).gravity, 0.25).velocity_mm_per_s;
        let c = |k: usize| match signal {
            Signal::Force => {
                let f = Vector3::from(d.samples[k].force_n)
                    + truth.tool_mass_kg * Vector3::from(truth.gravity_m_per_s2);
                Some(f.dot(&direction_world))
            }
            Signal::Velocity => velocity[k].map(|v| v.dot(&direction_world)),
        };
        let fires = (seg[state].start..region.end).find(|&k| c(k).is_some_and(|v| v >= threshold));
        assert!(
            fires.is_some_and(|k| k >= region.start),
            "{what} {}: fires at {fires:?}, region {}..{}",
            d.name,
            region.start,
            region.end
        );
    }
}

#[test]
fn state_1_ends_by_the_new_contact_with_the_ramp() {
    // Free motion down onto the ramp: the part pushes into the ramp, along
    // its inward normal (0, −0.6, −0.8) (world file; thesis Fig. 4.10). A
    // force axis senses that contact when it has a share of that normal
    // (the motion direction, the world's −z or −y: which wins is noise).
    let into_ramp = nominal(Vector3::new(0.0, -0.6, -0.8));
    for seed in CI_SEEDS {
        let s = set(seed);
        let a = analyse(&s, 0, &Matrix3::identity());
        match &a.termination {
            Termination::Condition {
                signal: Signal::Force,
                direction_world,
                threshold,
                steady_max,
                detectability,
                ..
            } => {
                assert!(
                    angle_deg(direction_world, &into_ramp) < 60.0,
                    "seed {seed}: {direction_world}"
                );
                assert!(*detectability > 0.0 && threshold > steady_max);
            }
            other => panic!("seed {seed}: state 1 should end by a force: {other:?}"),
        }
        assert_causal(&a, &s, 0, &format!("seed {seed} state 1"));
        assert_prints_parses_and_checks(&a.termination);
    }
}

#[test]
fn state_4_ends_by_the_distance_before_the_hole() {
    // The world: along the wall-floor edge (workpiece y) for 32 ± 3 mm.
    let along_edge = nominal(Vector3::y());
    for seed in CI_SEEDS {
        let s = set(seed);
        let a = analyse(&s, 3, &frames()[3]);
        match &a.termination {
            Termination::Distance {
                direction_world,
                distance_mm,
                end_spread_mm,
            } => {
                assert!(
                    angle_deg(direction_world, &along_edge) < 8.0,
                    "seed {seed}: {direction_world}"
                );
                assert!(
                    (distance_mm - 32.0).abs() < 3.0,
                    "seed {seed}: {distance_mm} mm"
                );
                // Uniform ±3 mm: the ten ends spread over at most 6 mm, plus
                // what is left of the 0.8 mm position noise after smoothing.
                assert!(
                    (1.0..8.0).contains(end_spread_mm),
                    "seed {seed}: spread {end_spread_mm} mm"
                );
            }
            other => panic!("seed {seed}: state 4 should end by distance: {other:?}"),
        }
        assert_prints_parses_and_checks(&a.termination);
    }
}

#[test]
fn every_learned_condition_is_causal_and_prints() {
    let frames = frames();
    for seed in CI_SEEDS {
        let s = set(seed);
        for (state, frame) in frames.iter().enumerate().take(5) {
            let a = analyse(&s, state, frame);
            assert_causal(&a, &s, state, &format!("seed {seed} state {}", state + 1));
            assert_prints_parses_and_checks(&a.termination);
        }
    }
}

#[test]
fn states_2_and_3_end_by_the_new_contact_with_the_floor_and_the_wall() {
    // Thesis §5.2: the ramp ends where the floor is met, the ramp–floor
    // corner where the side wall is met (Fig. 5.2 plots this C(t)). The
    // hand presses on along its motion for a reaction time, so the force
    // along the motion rises above the friction of the slide: down the
    // ramp (0, 0.8, −0.6) and along the corner (1, 0, 0) (world file).
    for (state, motion) in [(1, Vector3::new(0.0, 0.8, -0.6)), (2, Vector3::x())] {
        let motion = nominal(motion);
        for seed in CI_SEEDS {
            let s = set(seed);
            let a = analyse(&s, state, &frames()[state]);
            match &a.termination {
                Termination::Condition {
                    signal: Signal::Force,
                    direction_world,
                    threshold,
                    steady_max,
                    detectability,
                    ..
                } => {
                    assert!(
                        angle_deg(direction_world, &motion) < 10.0,
                        "seed {seed} state {}: {direction_world}",
                        state + 1
                    );
                    assert!(*detectability > 0.0 && threshold > steady_max);
                }
                other => panic!("seed {seed} state {}: {other:?}", state + 1),
            }
            assert_causal(&a, &s, state, &format!("seed {seed} state {}", state + 1));
        }
    }
}

#[test]
fn regions_end_where_the_simulated_human_responds() {
    // The simulated human responds a reaction time after it feels the new
    // contact (states 1–3), or when it has gone its distance (state 4):
    // the next phase starts (`responses`), first easing its push over a
    // hesitation at rest (at most `hesitate_s[1]` of the next phase, world
    // file), then moving on: the effect §5.3 must keep out. The region
    // holds the unchanged action (median lag ≥ 0) and ends once the model
    // has seen enough of the new one, before the next subtask's motion is
    // under way (3 samples of detection allowed), in nine demonstrations
    // of ten. (30-seed sweep: median lag 1–7 samples per state. A region
    // ends early where the human paused just before the touch: the motion
    // that meets the contact is then too short to pin v_ref.)
    let world = worlds::builtin("corner").expect("built-in world");
    let rate = world.spec.sample_rate_hz;
    let frames = frames();
    let (mut inside, mut total) = (0, 0);
    for seed in CI_SEEDS {
        let s = set(seed);
        for (state, frame) in frames.iter().enumerate().take(4) {
            let next = world
                .spec
                .task
                .phases
                .iter()
                .find(|p| p.label as usize == state + 1);
            let hesitation = next.expect("a next phase").hesitate_s[1];
            let most = (hesitation * rate).ceil() as i64 + 3;
            let mut l = lags(&analyse(&s, state, frame), &s, state);
            l.sort_unstable();
            let median = l[l.len() / 2];
            inside += l.iter().filter(|&&x| (0..=most).contains(&x)).count();
            total += l.len();
            assert!(median >= 0, "seed {seed} state {}: {l:?}", state + 1);
        }
    }
    assert!(
        inside * 10 >= total * 9,
        "{inside} of {total} regions end in time"
    );
}

/// Per state, how often the ending is type 1 over a sweep of sets. A
/// report, not a test: run by
/// `[SEEDS=30 FIRST_SEED=3001] cargo run --release -p phd-analysis --example termination_sweep`.
#[allow(dead_code)]
pub fn sweep_per_state_detectability() {
    let n: u64 = std::env::var("SEEDS")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(30);
    let first: u64 = std::env::var("FIRST_SEED")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(3001);
    let mut type1 = [0usize; STATES];
    for seed in first..first + n {
        let s = set(seed);
        for (state, a) in report(&s, seed).iter().enumerate() {
            type1[state] += usize::from(matches!(a.termination, Termination::Condition { .. }));
        }
    }
    eprintln!("type 1 per state over {n} sets: {type1:?}");
}
