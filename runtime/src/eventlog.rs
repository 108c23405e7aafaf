//! LCM event logs read without liblcm, strictly: the format of
//! `lcm-logger` as liblcm documents it (docs/content/log-file-format.md).
//! Each event is a 28-byte header — the sync word `0xEDA1DA01`, the event
//! number (i64), the receive timestamp (i64, µs since the epoch), the
//! channel length (u32) and the data length (u32), all big-endian —
//! followed by the channel (UTF-8, not NUL-terminated) and the data.
//!
//! liblcm's own reader ([`crate::bus::LogReader`]) skips bytes until it
//! finds a sync word and ends quietly at a torn event; a recording must
//! not lose samples unnoticed, so this reader reports either as an error
//! with its byte offset. It takes bytes, so a recording is read offline
//! and the same file gives the same events on every machine.

use std::fmt;

use crate::bus::LogEvent;

/// The word every event starts with.
pub const SYNC_WORD: u32 = 0xEDA1_DA01;
/// Bytes of an event's header.
pub const HEADER_BYTES: usize = 28;
/// liblcm refuses a channel name of 1000 bytes or more (eventlog.c).
pub const MAX_CHANNEL_BYTES: usize = 999;

/// Why a log cannot be read, at which byte of the file.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct EventLogError {
    pub offset: usize,
    pub message: String,
}

impl fmt::Display for EventLogError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "byte {}: {}", self.offset, self.message)
    }
}

impl std::error::Error for EventLogError {}

fn be_u32(b: &[u8]) -> u32 {
    u32::from_be_bytes([b[0], b[1], b[2], b[3]])
}

fn be_i64(b: &[u8]) -> i64 {
    i64::from_be_bytes([b[0], b[1], b[2], b[3], b[4], b[5], b[6], b[7]])
}

/// Every event of a log, in file order.
pub fn read_events(bytes: &[u8]) -> Result<Vec<LogEvent>, EventLogError> {
    let mut events = Vec::new();
    let mut at = 0;
    while at < bytes.len() {
        let (event, next) = read_event(bytes, at)?;
        events.push(event);
        at = next;
    }
    Ok(events)
}

/// The event at `at` and the offset after it.
fn read_event(bytes: &[u8], at: usize) -> Result<(LogEvent, usize), EventLogError> {
    let err = |offset, message: String| EventLogError { offset, message };
    let rest = &bytes[at..];
    if rest.len() < HEADER_BYTES {
        return Err(err(
            at,
            format!(
                "a torn event: {} header bytes of {HEADER_BYTES}",
                rest.len()
            ),
        ));
    }
    let sync = be_u32(&rest[0..4]);
    if sync != SYNC_WORD {
        return Err(err(
            at,
            format!("no sync word (0x{sync:08X}, not 0x{SYNC_WORD:08X})"),
        ));
    }
    let channel_len = be_u32(&rest[20..24]) as usize;
    let data_len = be_u32(&rest[24..28]) as usize;
    if channel_len == 0 || channel_len > MAX_CHANNEL_BYTES {
        return Err(err(at + 20, format!("channel length {channel_len}")));
    }
    let end = HEADER_BYTES + channel_len + data_len;
    if rest.len() < end {
        return Err(err(
            at,
            format!("a torn event: {} bytes of {end}", rest.len()),
        ));
    }
    let channel = std::str::from_utf8(&rest[HEADER_BYTES..HEADER_BYTES + channel_len])
        .map_err(|_| err(at + HEADER_BYTES, "a channel name that is not UTF-8".into()))?;
    let event = LogEvent {
        event_number: be_i64(&rest[4..12]),
        timestamp_us: be_i64(&rest[12..20]),
        channel: channel.to_string(),
        data: rest[HEADER_BYTES + channel_len..end].to_vec(),
    };
    Ok((event, at + end))
}

/// One event's bytes, as `lcm-logger` writes them (for tests and tools
/// that build a log without liblcm).
pub fn encode_event(event: &LogEvent) -> Vec<u8> {
    let mut out = Vec::with_capacity(HEADER_BYTES + event.channel.len() + event.data.len());
    out.extend_from_slice(&SYNC_WORD.to_be_bytes());
    out.extend_from_slice(&event.event_number.to_be_bytes());
    out.extend_from_slice(&event.timestamp_us.to_be_bytes());
    let channel_len = u32::try_from(event.channel.len()).expect("a short channel name");
    let data_len = u32::try_from(event.data.len()).expect("fewer than 4 GiB of data");
    out.extend_from_slice(&channel_len.to_be_bytes());
    out.extend_from_slice(&data_len.to_be_bytes());
    out.extend_from_slice(event.channel.as_bytes());
    out.extend_from_slice(&event.data);
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn event(n: i64, channel: &str, data: &[u8]) -> LogEvent {
        LogEvent {
            event_number: n,
            timestamp_us: 1_000_000 + n,
            channel: channel.into(),
            data: data.to_vec(),
        }
    }

    /// The header laid out by hand from the format's table.
    #[test]
    fn the_header_is_the_documented_one() {
        let bytes = encode_event(&event(1, "AB", &[7, 8, 9]));
        let expected: Vec<u8> = [
            &[0xED, 0xA1, 0xDA, 0x01][..],
            &[0, 0, 0, 0, 0, 0, 0, 1],
            &[0, 0, 0, 0, 0, 0x0F, 0x42, 0x41],
            &[0, 0, 0, 2],
            &[0, 0, 0, 3],
            b"AB",
            &[7, 8, 9],
        ]
        .concat();
        assert_eq!(bytes, expected);
        assert_eq!(read_events(&bytes), Ok(vec![event(1, "AB", &[7, 8, 9])]));
    }

    #[test]
    fn a_torn_or_unsynced_event_is_an_error_at_its_offset() {
        let mut bytes = encode_event(&event(0, "A", &[1]));
        let first = bytes.len();
        bytes.extend(encode_event(&event(1, "A", &[1, 2, 3])));
        let torn = read_events(&bytes[..bytes.len() - 1]).unwrap_err();
        assert_eq!(torn.offset, first);
        bytes[first] = 0;
        let unsynced = read_events(&bytes).unwrap_err();
        assert_eq!(unsynced.offset, first);
        assert!(unsynced.message.contains("sync"), "{unsynced}");
    }
}
