//! Every URDF in targets/robots (the RV-M1 and real public models) loads
//! and checks a simple task: a short move between two poses that forward
//! kinematics says the arm reaches passes, a point beyond the chain's reach
//! is refused with E0401.

use phd_compiler::check::robot::check_robot;
use phd_compiler::diagnostics::Code;
use phd_kinematics::RobotModel;

#[test]
fn every_model_checks_a_simple_task() {
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/../targets/robots");
    let mut seen = 0;
    for entry in std::fs::read_dir(dir).expect("robots") {
        let path = entry.expect("entry").path();
        if path.extension().is_none_or(|e| e != "urdf") {
            continue;
        }
        let text = std::fs::read_to_string(&path).expect("urdf");
        let model = match RobotModel::parse(&text) {
            Ok(m) => m,
            Err(e) => {
                // A broken file must fail with a clear, correct report: the
                // upstream k sample names a link `root` that it never declares.
                let parsed = phd_compiler::parse("task t {\n  robot k\n}\n");
                let d = phd_compiler::check::robot::load_chain(
                    &text,
                    "k_sample.urdf",
                    None,
                    None,
                    &parsed.file,
                )
                .expect_err("E0404");
                assert_eq!(d.code, Code::RobotModel);
                assert!(path.ends_with("k_sample.urdf"), "{}: {e}", path.display());
                assert!(
                    d.message.contains("`root`") && !text.contains("<link name=\"root\""),
                    "{}",
                    d.message
                );
                continue;
            }
        };
        // A URDF with several chains: take the first candidate, as --base/--tip would name it.
        let first = &model.candidates(None).expect("candidates")[0];
        let chain = model
            .chain(Some(&first.base_link), Some(&first.tip_link))
            .expect("chain");
        let q0 = chain.home();
        let q1: Vec<f64> = q0
            .iter()
            .zip(chain.joints())
            .map(|(q, j)| (q + 0.05).min(j.upper))
            .collect();
        let (a, b) = (chain.tool_position_mm(&q0), chain.tool_position_mm(&q1));
        let far = a + nalgebra::Vector3::x() * (3.0 * chain.reach_mm() + 100.0);
        let script = |p: &str| {
            format!(
                "task t {{\n  robot {}\n\n  guarded a {{\n    path [[{}, {}, {}], {p}] mm buffer 1 mm\n    speed 1 mm/s\n  }}\n}}\n",
                model.name().replace(|c: char| !c.is_ascii_alphanumeric(), "_"),
                a.x,
                a.y,
                a.z
            )
        };
        for (target, reachable) in [
            (format!("[{}, {}, {}]", b.x, b.y, b.z), true),
            (format!("[{}, {}, {}]", far.x, far.y, far.z), false),
        ] {
            let src = script(&target);
            let parsed = phd_compiler::parse(&src);
            assert!(
                parsed.diagnostics.is_empty(),
                "{src}: {:?}",
                parsed.diagnostics
            );
            let plan = phd_compiler::plan::lower(&parsed.file, &src).expect("lowers");
            let out = check_robot(&parsed.file, &plan, &chain, model.name());
            let unreachable = out.iter().any(|d| d.code == Code::Unreachable);
            assert_eq!(
                !unreachable,
                reachable,
                "{}: {src}\n{out:?}",
                path.display()
            );
            if reachable {
                assert!(
                    out.iter().all(|d| d.code != Code::RobotMismatch),
                    "{}",
                    path.display()
                );
            }
        }
        seen += 1;
    }
    assert!(seen >= 6, "only {seen} URDFs in targets/robots");
}
