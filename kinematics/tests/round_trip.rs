//! IK round trip: random joint vectors within limits (seeded), FK gives the
//! pose, IK must reach that pose again within 0.01 mm and 0.01°, within the
//! joint limits. The truth is FK of the sampled joints, never IK itself.

mod common;

use common::{chain, pose_error, Rng};
use phd_kinematics::{Chain, IkOptions, IkOutcome, IkTarget};

const TOL_MM: f64 = 0.01;
const TOL_DEG: f64 = 0.01;

/// Runs `cases` round trips; returns how many failed, with the first few.
fn round_trip(chain: &Chain, cases: usize, seed: u64) -> (usize, Vec<String>) {
    let mut rng = Rng(seed);
    let options = IkOptions::default();
    let mut failures = 0;
    let mut examples = Vec::new();
    for case in 0..cases {
        let q = rng.joints_within(chain);
        let pose = chain.tool_pose_mm(&q);
        let outcome = chain.inverse_kinematics(&IkTarget::pose_mm(&pose), &options);
        let problem = match &outcome {
            IkOutcome::Reachable(s) => {
                let (dp, dr) = pose_error(&pose, &chain.tool_pose_mm(&s.joints));
                if dp > TOL_MM || dr > TOL_DEG {
                    Some(format!("case {case}: off by {dp:.4} mm {dr:.4}°"))
                } else if !chain.within_limits(&s.joints) {
                    Some(format!("case {case}: solution out of limits"))
                } else {
                    None
                }
            }
            IkOutcome::Unreachable(u) => {
                Some(format!("case {case}: q {q:?} said unreachable: {u}"))
            }
        };
        if let Some(p) = problem {
            failures += 1;
            if examples.len() < 5 {
                examples.push(p);
            }
        }
    }
    (failures, examples)
}

fn check(file: &str, base: Option<&str>, tip: Option<&str>, cases: usize) {
    let c = chain(file, base, tip);
    let t = std::time::Instant::now();
    let (failures, examples) = round_trip(&c, cases, 7);
    eprintln!(
        "{file} {tip:?}: {cases} cases, {failures} failures, {:?}",
        t.elapsed()
    );
    assert_eq!(failures, 0, "{file}: {examples:#?}");
}

#[test]
fn rv_m1_10000() {
    check("rv_m1.urdf", None, None, 10_000);
}
