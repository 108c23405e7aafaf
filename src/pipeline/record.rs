//! `phd record`: an arm's teaching session (an LCM event log, or the bus
//! live) into a folder of demonstrations `phd analyze` reads, one CSV per
//! demonstration with its metadata lines. The recording itself is
//! phd-record's; this reads the log and the URDF and writes the files.

use anyhow::{Context, Result};
use phd_record::{csv_metadata, Recording, Source, SplitConfig, StreamConfig, StreamReader};
use phd_runtime::arm::ArmKind;
use std::path::Path;

/// The optional channels a recording reads besides the arm's and the
/// gripper's.
#[derive(Debug, Clone, Copy, Default)]
pub struct Channels<'a> {
    /// The force from a force/torque sensor's messages.
    pub wrench: Option<&'a str>,
    /// Start and stop messages that mark each demonstration.
    pub marker: Option<&'a str>,
}

/// The stream reader of `arm` on the URDF's chain (`base`/`tip`).
pub fn reader(
    arm: &str,
    urdf: &Path,
    base: Option<&str>,
    tip: Option<&str>,
    grip_force_n: f64,
    channels: Channels<'_>,
) -> Result<StreamReader> {
    let arm = ArmKind::from_name(arm)
        .ok_or_else(|| super::coded::bad_argument("--arm", format!("unknown arm `{arm}`")))?;
    let text =
        std::fs::read_to_string(urdf).with_context(|| format!("reading {}", urdf.display()))?;
    let chain = phd_kinematics::RobotModel::from_urdf_str(&text, base, tip)
        .with_context(|| format!("the chain of {}", urdf.display()))?;
    let config = StreamConfig {
        arm,
        grip_force_n,
        wrench_channel: channels.wrench.map(str::to_string),
        marker_channel: channels.marker.map(str::to_string),
    };
    Ok(StreamReader::new(config, chain))
}

/// Where the samples are written: `world`'s placement for `robot_name`
/// (`WorldSpec::placement_for`) with the flags' parts over it; the base
/// frame (the identity) without a world.
pub fn placement(
    world: Option<&str>,
    robot_name: &str,
    flags: &phd_demo::PlacementOverride,
) -> Result<phd_demo::Placement> {
    let base = match world {
        Some(w) => super::world::resolve(w)?
            .0
            .spec
            .placement_for(Some(robot_name)),
        None => phd_demo::Placement::default(),
    };
    Ok(flags.over(base))
}

/// The recording of an event log.
pub fn from_log(
    log: &Path,
    reader: StreamReader,
    config: &SplitConfig,
) -> Result<(Recording, StreamReader)> {
    let bytes = std::fs::read(log).with_context(|| format!("reading {}", log.display()))?;
    let mut reader = reader;
    let recording = phd_record::record_log_with(&bytes, &mut reader, config)?;
    Ok((recording, reader))
}

/// The file name of `path`, as the metadata names inputs.
pub fn file_name(path: &Path) -> String {
    path.file_name().map_or_else(
        || path.display().to_string(),
        |n| n.to_string_lossy().into_owned(),
    )
}

/// Writes each demonstration as `DIR/demo_NN.csv`.
pub fn write(
    out: &Path,
    recording: &Recording,
    reader: &StreamReader,
    config: &SplitConfig,
    source: &Source,
) -> Result<()> {
    std::fs::create_dir_all(out).with_context(|| format!("cannot create {}", out.display()))?;
    for (i, demo) in recording.demos.iter().enumerate() {
        let metadata = csv_metadata(recording, demo, i, reader, config, source);
        let meta: Vec<(&str, String)> = metadata.into_iter().collect();
        let csv = phd_demo::write_csv(&demo.demonstration, &meta);
        let path = out.join(format!("{}.csv", demo.demonstration.name));
        super::files::write_atomically(&path, &csv)
            .with_context(|| format!("cannot write {}", path.display()))?;
    }
    Ok(())
}

/// Copies the world taught in as `DIR/world.toml`, as `phd demonstrate`
/// does: `phd analyze` then places the script in the robot's base frame by
/// the same `[placements.ROBOT]` the samples were written with (placement
/// flags given to `phd record` must be given to `phd analyze` too).
pub fn write_world(out: &Path, world: &str) -> Result<()> {
    let (_, text) = super::world::resolve(world)?;
    let path = out.join("world.toml");
    super::files::write_atomically(&path, &text)
        .with_context(|| format!("cannot write {}", path.display()))
}
