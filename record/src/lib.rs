//! Demonstrations recorded on a real arm (thesis §4.2's teaching by
//! guiding): the arm's LCM streams — a Drake iiwa or Panda driver's status,
//! the WSG gripper's status — from an event log or live, into the
//! demonstration files `phd analyze` reads (phd-demo's CSV and metadata).
//!
//! Architecture invariant: it deploys beside the teaching arm with the
//! runtime, so it knows nothing of the simulator, the analysis, the
//! evaluation or the targets (`tests/architecture.rs`); it writes no file
//! itself (the `phd` package does).

pub mod error;
pub mod live;
pub mod metadata;
pub mod split;
pub mod stream;

pub use error::{RecordCode, RecordError};
pub use metadata::{csv_metadata, Source};
pub use split::{split, Recorded, Recording, SplitConfig};
pub use stream::{ArmSample, StreamConfig, StreamReader};

/// Every demonstration of an event log's bytes (the format of
/// `lcm-logger`), read offline: the same bytes give the same recording.
pub fn record_log_with(
    log: &[u8],
    reader: &mut StreamReader,
    split_config: &SplitConfig,
) -> Result<Recording, RecordError> {
    let events = phd_runtime::eventlog::read_events(log)
        .map_err(|e| RecordError::new(RecordCode::BadLog, format!("the event log: {e}")))?;
    for e in &events {
        reader.message(&e.channel, &e.data)?;
    }
    split(reader.samples(), reader.splits_on_events(), split_config)
}
