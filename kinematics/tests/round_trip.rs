//! IK round trip: random joint vectors within limits (seeded), FK gives the
//! pose, IK must reach that pose again within 0.01 mm and 0.01°, within the
//! joint limits. The truth is FK of the sampled joints, never IK itself.

mod common;

use common::{chain, pose_error, Rng};
use phd_kinematics::{Chain, IkOptions, IkOutcome, IkTarget};

const TOL_MM: f64 = 0.01;
const TOL_DEG: f64 = 0.01;

/// Runs `cases` round trips; returns how many failed, with the first few.
fn round_trip(chain: &Chain, cases: usize, seed: u64, options: &IkOptions) -> (usize, Vec<String>) {
    let mut rng = Rng(seed);
    let mut failures = 0;
    let mut examples = Vec::new();
    for case in 0..cases {
        let q = rng.joints_within(chain);
        let pose = chain.tool_pose_mm(&q);
        let outcome = chain.inverse_kinematics(&IkTarget::pose_mm(&pose), options);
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
    let (failures, examples) = round_trip(&c, cases, 7, &IkOptions::default());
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

#[test]
fn ur5() {
    check("ur5_robot.urdf", None, Some("tool0"), 1000);
}

#[test]
fn franka_panda() {
    check(
        "franka_panda_pybullet.urdf",
        None,
        Some("panda_grasptarget"),
        1000,
    );
}

#[test]
fn kuka_iiwa() {
    check("kuka_iiwa_pybullet.urdf", None, None, 1000);
}

#[test]
fn movemaster_rv_m2_each_arm() {
    check("movemaster_rv_m2.urdf", None, Some("L5"), 1000);
    check("movemaster_rv_m2.urdf", Some("Base2"), Some("L52"), 1000);
    check(
        "movemaster_rv_m2.urdf",
        Some("Base3"),
        Some("GripCube3"),
        1000,
    );
}

#[test]
fn urdf_rs_sample() {
    check("urdf_rs_sample.urdf", None, None, 2000);
}

/// The `k` crate's two-arm sample names a parent link `root` that it never
/// declares (it declares `root_body`), which urdfdom and this crate reject
/// (tests/loading.rs checks that diagnostic). Here the one name is repaired
/// in memory so the two real arms can be tested.
///
/// These toy arms (wide limits, tip on the last axis) need more restarts than
/// the default 64: with the default, 2 of 1000 reachable poses of the right
/// arm are reported unreachable; with 256 restarts, none.
#[test]
fn k_sample_both_arms_repaired() {
    let text = common::robot_text("k_sample.urdf").replace("link=\"root\"", "link=\"root_body\"");
    for tip in ["l_wrist2", "r_wrist2"] {
        let c = phd_kinematics::RobotModel::from_urdf_str(&text, None, Some(tip))
            .expect("repaired k sample");
        let options = IkOptions {
            attempts: 256,
            ..IkOptions::default()
        };
        let (failures, examples) = round_trip(&c, 1000, 11, &options);
        assert_eq!(failures, 0, "k_sample {tip}: {examples:#?}");
    }
}
