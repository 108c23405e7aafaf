//! The `# key: value` lines of a recorded demonstration: what phd-demo's
//! `Metadata` reads (sample rate, tool mass, gravity) and what a reader of
//! the file needs to trust it (the arm, the robot model and its chain, the
//! force bias and whether it was removed, the frame).

use phd_demo::metadata::STANDARD_GRAVITY_M_PER_S2;

use crate::split::{triple, Recorded, Recording, SplitConfig, RESOLUTION};
use crate::stream::StreamReader;

/// Where the recording came from, as the files name it.
#[derive(Debug, Clone)]
pub struct Source {
    /// `log FILE` (file name only, so the bytes do not depend on the
    /// folder) or `lcm URL`.
    pub what: String,
    /// The URDF's file name.
    pub robot_file: String,
}

/// The metadata lines of one recorded demonstration.
pub fn csv_metadata(
    recording: &Recording,
    demo: &Recorded,
    index: usize,
    reader: &StreamReader,
    config: &SplitConfig,
    source: &Source,
) -> Vec<(&'static str, String)> {
    let chain = reader.chain();
    let p = config.placement;
    let mut lines = vec![
        ("recorded_from", source.what.clone()),
        ("index", index.to_string()),
        ("arm", reader.arm().to_string()),
        (
            "robot",
            format!("{} ({})", chain.robot_name, source.robot_file),
        ),
        (
            "chain",
            format!(
                "{} -> {}, {} joints",
                chain.base_link,
                chain.tip_link,
                chain.dof()
            ),
        ),
        ("sample_rate_hz", recording.sample_rate_hz.to_string()),
        // The arm's model holds the tool, so τ_ext has its weight removed.
        ("tool_mass_kg", "0".into()),
        ("gravity_m_per_s2", triple(STANDARD_GRAVITY_M_PER_S2)),
        ("start_utime", demo.start_utime.to_string()),
        ("bias_n", triple(demo.bias_n)),
        ("bias_after_n", triple(demo.bias_after_n)),
        ("bias_removed", config.remove_bias.to_string()),
        ("resolution", format!("{RESOLUTION} mm, {RESOLUTION} N")),
        ("placement_origin_mm", triple(p.origin_mm)),
        ("placement_yaw_deg", p.yaw_deg.to_string()),
        ("force", force_note(reader)),
    ];
    if let Some(channel) = reader.marker_channel() {
        lines.push((
            "split",
            format!("by the start and stop messages on {channel}"),
        ));
    }
    lines
}

/// Where the force column comes from.
fn force_note(reader: &StreamReader) -> String {
    let from = match reader.wrench_channel() {
        None => "the external joint torques: f = sign (J^T)^+ tau_ext".to_string(),
        Some(channel) => {
            format!("the wrench channel {channel} (the newest message before each status)")
        }
    };
    format!("world frame, the tool's force on the workpiece, from {from}, less bias_n when bias_removed")
}
