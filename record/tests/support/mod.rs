//! What the recording tests share: the checkout, the committed teaching
//! log, and a reader of the iiwa's streams on its primitive model.

use phd_record::{StreamConfig, StreamReader};
use phd_runtime::arm::ArmKind;

/// The gripper reads closed from this force, N (as `phd record`'s default).
pub const GRIP_FORCE_N: f64 = 5.0;

pub fn root() -> std::path::PathBuf {
    std::path::PathBuf::from(concat!(env!("CARGO_MANIFEST_DIR"), "/.."))
}

/// tests/record/iiwa.lcmlog: two demonstrations taught on Drake's iiwa.
pub fn committed_log() -> Vec<u8> {
    std::fs::read(root().join("tests/record/iiwa.lcmlog")).expect("log")
}

/// A reader of the iiwa's status, with a wrench or a marker channel.
pub fn iiwa_reader(wrench_channel: Option<&str>, marker_channel: Option<&str>) -> StreamReader {
    let urdf =
        std::fs::read_to_string(root().join("runtime/peers/models/kuka_iiwa_primitive.urdf"))
            .expect("urdf");
    let chain = phd_kinematics::RobotModel::from_urdf_str(&urdf, None, None).expect("chain");
    let config = StreamConfig {
        arm: ArmKind::Iiwa,
        grip_force_n: GRIP_FORCE_N,
        wrench_channel: wrench_channel.map(str::to_string),
        marker_channel: marker_channel.map(str::to_string),
    };
    StreamReader::new(config, chain)
}
