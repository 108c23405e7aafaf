//! The Drake peer's generated arm models (runtime/peers/models/): the
//! committed files are what make_models.py writes today, and they keep the
//! kinematics of the URDFs they came from (targets/robots/), with the
//! sphere tool on the flange's z axis.

use nalgebra::Vector3;
use phd_kinematics::RobotModel;
use std::path::PathBuf;
use std::process::Command;

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn read(path: PathBuf) -> String {
    std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

#[test]
fn committed_models_are_what_make_models_writes() {
    let out = tempfile::tempdir().expect("tempdir");
    let status = Command::new("timeout")
        .arg("60")
        .arg("python3")
        .arg(root().join("runtime/peers/models/make_models.py"))
        .arg(out.path())
        .status()
        .expect("python3");
    assert!(status.success(), "make_models.py failed");
    let mut written = 0;
    for entry in std::fs::read_dir(out.path()).expect("output") {
        let path = entry.expect("entry").path();
        let name = path.file_name().expect("name").to_owned();
        let committed = root().join("runtime/peers/models").join(&name);
        assert!(
            read(path) == read(committed.clone()),
            "{} is stale: rerun runtime/peers/models/make_models.py",
            committed.display()
        );
        written += 1;
    }
    assert_eq!(written, 4, "two models and two licences");
}

/// (source file, flange link, generated file, tool offset along the
/// flange's z, mm)
const ARMS: [(&str, &str, &str, f64); 2] = [
    (
        "kuka_iiwa_pybullet.urdf",
        "lbr_iiwa_link_7",
        "kuka_iiwa_primitive.urdf",
        145.0,
    ),
    (
        "franka_panda_pybullet.urdf",
        "panda_link8",
        "franka_panda_primitive.urdf",
        100.0,
    ),
];

#[test]
fn generated_models_keep_the_source_kinematics() {
    for (source, flange, generated, offset_mm) in ARMS {
        let original = read(root().join("targets/robots").join(source));
        let model = read(root().join("runtime/peers/models").join(generated));
        let theirs = RobotModel::from_urdf_str(&original, None, Some(flange)).expect("source");
        let ours = RobotModel::from_urdf_str(&model, None, Some(flange)).expect("generated");
        let tool = RobotModel::from_urdf_str(&model, None, None).expect("default chain");
        assert_eq!(
            tool.tip_link, "tool",
            "{generated}: the tool is the only leaf"
        );
        assert_eq!(theirs.joint_names(), ours.joint_names());
        assert_eq!(tool.dof(), 7);
        for k in 0..20 {
            let q: Vec<f64> = (0..7).map(|j| ((k * 7 + j) as f64 * 0.37).sin()).collect();
            let a = theirs.tool_pose_mm(&q);
            let b = ours.tool_pose_mm(&q);
            let t = tool.tool_pose_mm(&q);
            assert!((a.translation.vector - b.translation.vector).norm() < 1e-9);
            assert!(a.rotation.angle_to(&b.rotation) < 1e-12);
            let along = a.rotation * Vector3::new(0.0, 0.0, offset_mm);
            let d = t.translation.vector - a.translation.vector - along;
            assert!(
                d.norm() < 1e-9,
                "{generated}: tool {d:?} off the flange axis"
            );
        }
    }
}
