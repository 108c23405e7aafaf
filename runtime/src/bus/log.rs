//! LCM event logs (the format of `lcm-logger` and `lcm-logplayer`).

use std::ffi::CString;
use std::path::{Path, PathBuf};

use super::ffi::{LogEvent, RawEventLog};
use super::{c_string, BusError};

fn path_c_string(path: &Path) -> Result<CString, BusError> {
    c_string(&path.to_string_lossy())
}

/// Writes events to a new log file (truncating an existing one).
#[derive(Debug)]
pub struct LogWriter {
    raw: RawEventLog,
    path: PathBuf,
}

impl LogWriter {
    pub fn create(path: &Path) -> Result<Self, BusError> {
        let raw =
            RawEventLog::open(&path_c_string(path)?, c"w").ok_or_else(|| BusError::LogOpen {
                path: path.to_owned(),
            })?;
        Ok(LogWriter {
            raw,
            path: path.to_owned(),
        })
    }

    pub fn write(&mut self, timestamp_us: i64, channel: &str, data: &[u8]) -> Result<(), BusError> {
        match self.raw.write(timestamp_us, &c_string(channel)?, data) {
            0 => Ok(()),
            _ => Err(BusError::LogWrite {
                path: self.path.clone(),
            }),
        }
    }
}

/// Reads the events of a log file in order.
#[derive(Debug)]
pub struct LogReader {
    raw: RawEventLog,
}

impl LogReader {
    pub fn open(path: &Path) -> Result<Self, BusError> {
        let raw =
            RawEventLog::open(&path_c_string(path)?, c"r").ok_or_else(|| BusError::LogOpen {
                path: path.to_owned(),
            })?;
        Ok(LogReader { raw })
    }
}

impl Iterator for LogReader {
    type Item = LogEvent;

    fn next(&mut self) -> Option<LogEvent> {
        self.raw.read_next()
    }
}
