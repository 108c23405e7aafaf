//! Recording live from the bus: every message of the arm and the gripper
//! goes through the same [`StreamReader`] as a log's, until a stop request
//! (Ctrl-C), a number of finished demonstrations, or the arm falling
//! silent; a progress callback sees each sample.

use std::sync::atomic::{AtomicBool, Ordering};
use std::time::Duration;

use phd_runtime::bus::Bus;

use crate::error::{RecordCode, RecordError};
use crate::split::{split, Recording, SplitConfig};
use crate::stream::{ArmSample, StreamReader, GRIPPER_CHANNEL};

/// When a live recording ends.
#[derive(Debug, Clone)]
pub struct LiveLimits {
    /// After this many demonstrations (gripper openings), if set.
    pub demonstrations: Option<usize>,
    /// No message for this long ends the recording (after the first).
    pub silence: Duration,
    /// No message at all within this long is an error.
    pub startup: Duration,
}

/// What the progress line shows.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Progress {
    pub samples: usize,
    /// Finished demonstrations.
    pub demonstrations: usize,
    pub sample: ArmSample,
}

fn bus_error(e: phd_runtime::bus::BusError) -> RecordError {
    RecordError::new(RecordCode::BadLog, e.to_string())
}

/// Subscribes `bus` to what `reader` reads: its arm's status, the
/// gripper, its wrench channel (before anything is published: liblcm
/// delivers only to existing subscriptions).
pub fn subscribe(bus: &mut Bus, reader: &StreamReader) -> Result<(), RecordError> {
    bus.subscribe(reader.arm().status_channel())
        .map_err(bus_error)?;
    bus.subscribe(GRIPPER_CHANNEL).map_err(bus_error)?;
    for channel in [reader.wrench_channel(), reader.marker_channel()]
        .into_iter()
        .flatten()
    {
        bus.subscribe(channel).map_err(bus_error)?;
    }
    Ok(())
}

/// Records from a [`subscribe`]d `bus` until `stop` is set or a limit is met.
pub fn record_live(
    bus: &mut Bus,
    mut reader: StreamReader,
    split_config: &SplitConfig,
    limits: &LiveLimits,
    stop: &AtomicBool,
    mut progress: impl FnMut(&Progress),
) -> Result<(Recording, StreamReader), RecordError> {
    let mut openings = 0;
    let mut heard = false;
    while !stop.load(Ordering::SeqCst) {
        let wait = if heard {
            limits.silence
        } else {
            limits.startup
        };
        let Some(event) = bus.recv_timeout(wait).map_err(bus_error)? else {
            break;
        };
        heard = true;
        let was_closed = reader.samples().last().is_some_and(|s| s.grip_closed);
        if let Some(sample) = reader.message(&event.channel, &event.data)? {
            if was_closed && !sample.grip_closed {
                openings += 1;
            }
            progress(&Progress {
                samples: reader.samples().len(),
                demonstrations: openings,
                sample,
            });
            if limits.demonstrations.is_some_and(|n| openings >= n) && rested(&reader, split_config)
            {
                break;
            }
        }
    }
    if !heard {
        return Err(RecordError::new(
            RecordCode::NothingRecorded,
            format!(
                "no message on {} within {:?}",
                reader.arm().status_channel(),
                limits.startup
            ),
        ));
    }
    let recording = split(reader.samples(), reader.splits_on_events(), split_config)?;
    Ok((recording, reader))
}

/// True once the rest window after the last opening has been recorded.
fn rested(reader: &StreamReader, config: &SplitConfig) -> bool {
    let s = reader.samples();
    let Some(open) = s.iter().rposition(|x| x.grip_closed).map(|i| i + 1) else {
        return true;
    };
    let Some(last) = s.last() else { return false };
    s.get(open)
        .is_some_and(|o| (last.utime - o.utime) as f64 * 1e-6 >= config.rest_window_s)
}
