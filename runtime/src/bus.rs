//! The message bus: LCM publish/subscribe and event logs over liblcm.
//!
//! This is the one module that touches LCM transport (the FFI is in
//! `bus/ffi.rs`). What it adds over the raw C API:
//! - the provider URL is an argument (`memq://`, `file:///x.log?mode=w`,
//!   `udpm://…`), never read from the environment behind the caller's back;
//! - received messages keep their channel name and raw bytes, so the caller
//!   decodes them and can count the malformed ones;
//! - a timeout is `Ok(Handled::Timeout)`, not an error;
//! - [`Bus::record`] writes every message seen on the bus to an event log.
//!
//! A `Bus` is not `Send`: create it on the thread that uses it.
//!
//! ```compile_fail
//! fn needs_send<T: Send>() {}
//! needs_send::<phd_runtime::bus::Bus>();
//! ```

mod ffi;
mod log;

use std::ffi::CString;
use std::fmt;
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

use crate::messages::{DecodeError, Message};
pub use log::{LogReader, LogWriter};

pub use ffi::LogEvent;

/// What went wrong on the bus, naming the URL, channel or file.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum BusError {
    /// liblcm refused to create an instance for this provider URL.
    Create {
        url: String,
    },
    /// A URL, channel or path with an interior NUL byte.
    NulByte {
        what: String,
    },
    Publish {
        channel: String,
    },
    Subscribe {
        pattern: String,
    },
    /// `lcm_handle_timeout` reported an error.
    Handle {
        url: String,
    },
    LogOpen {
        path: PathBuf,
    },
    LogWrite {
        path: PathBuf,
    },
}

impl fmt::Display for BusError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            BusError::Create { url } => {
                write!(f, "LCM: cannot create a bus for provider URL `{url}`")
            }
            BusError::NulByte { what } => write!(f, "LCM: `{what}` contains a NUL byte"),
            BusError::Publish { channel } => write!(f, "LCM: publishing on `{channel}` failed"),
            BusError::Subscribe { pattern } => write!(f, "LCM: subscribing to `{pattern}` failed"),
            BusError::Handle { url } => write!(f, "LCM: receiving on `{url}` failed"),
            BusError::LogOpen { path } => {
                write!(f, "LCM: cannot open event log {}", path.display())
            }
            BusError::LogWrite { path } => {
                write!(f, "LCM: cannot write event log {}", path.display())
            }
        }
    }
}

impl std::error::Error for BusError {}

fn c_string(s: &str) -> Result<CString, BusError> {
    CString::new(s).map_err(|_| BusError::NulByte { what: s.to_owned() })
}

/// One received message: channel, raw bytes (fingerprint first), and when
/// liblcm received it.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Event {
    pub channel: String,
    pub data: Vec<u8>,
    pub recv_utime: i64,
}

impl Event {
    /// Decodes the bytes as `M`; the error says why they are not one.
    pub fn decode<M: Message>(&self) -> Result<M, DecodeError> {
        M::decode(&self.data)
    }
}

/// Outcome of one [`Bus::handle_timeout`] call.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Handled {
    Message,
    Timeout,
}

/// A subscription of this bus, to end it with [`Bus::unsubscribe`].
#[derive(Debug)]
pub struct Subscription {
    raw: ffi::RawSubscription,
    pattern: String,
}

/// An LCM instance with a queue of what its subscriptions received.
#[derive(Debug)]
pub struct Bus {
    // Field order matters: `raw` is dropped (lcm_destroy) before the inboxes
    // its callbacks point into.
    raw: ffi::RawLcm,
    url: String,
    inbox: Box<ffi::Inbox>,
    recording: Option<(Box<ffi::Inbox>, ffi::RawSubscription, LogWriter)>,
}

impl Bus {
    /// A bus on the provider `url`, e.g. `memq://` (in-process),
    /// `file:///tmp/run.log?mode=w` (publishing writes a log), or
    /// `udpm://239.255.76.67:7667?ttl=0`.
    pub fn new(url: &str) -> Result<Self, BusError> {
        let raw = ffi::RawLcm::create(&c_string(url)?).ok_or_else(|| BusError::Create {
            url: url.to_owned(),
        })?;
        Ok(Bus {
            raw,
            url: url.to_owned(),
            inbox: Box::default(),
            recording: None,
        })
    }

    pub fn url(&self) -> &str {
        &self.url
    }

    /// A file descriptor that is readable when a message waits (for `poll`).
    pub fn fileno(&self) -> i32 {
        self.raw.fileno()
    }

    pub fn publish_bytes(&self, channel: &str, data: &[u8]) -> Result<(), BusError> {
        match self.raw.publish(&c_string(channel)?, data) {
            0 => Ok(()),
            _ => Err(BusError::Publish {
                channel: channel.to_owned(),
            }),
        }
    }

    /// Encodes `message` (fingerprint first) and publishes it on `channel`.
    pub fn publish<M: Message>(&self, channel: &str, message: &M) -> Result<(), BusError> {
        self.publish_bytes(channel, &message.encode())
    }

    /// Queues messages on every channel matching `pattern` (a regular
    /// expression over the whole name; `.*` for all).
    pub fn subscribe(&mut self, pattern: &str) -> Result<Subscription, BusError> {
        let raw = self
            .raw
            .subscribe(&c_string(pattern)?, &self.inbox)
            .ok_or_else(|| BusError::Subscribe {
                pattern: pattern.to_owned(),
            })?;
        Ok(Subscription {
            raw,
            pattern: pattern.to_owned(),
        })
    }

    pub fn unsubscribe(&mut self, subscription: Subscription) -> Result<(), BusError> {
        let pattern = subscription.pattern;
        match self.raw.unsubscribe(subscription.raw) {
            0 => Ok(()),
            _ => Err(BusError::Subscribe { pattern }),
        }
    }

    /// Writes every message this bus sees from now on (its own publications
    /// included, on providers that loop them back: memq, udpm) to an LCM event
    /// log at `path`, as `lcm-logger` would. Written during `handle_timeout`.
    pub fn record(&mut self, path: &Path) -> Result<(), BusError> {
        let writer = LogWriter::create(path)?;
        let inbox: Box<ffi::Inbox> = Box::default();
        let raw = self
            .raw
            .subscribe(&c_string(".*")?, &inbox)
            .ok_or_else(|| BusError::Subscribe {
                pattern: ".*".into(),
            })?;
        if let Some((_, old, _)) = self.recording.replace((inbox, raw, writer)) {
            self.raw.unsubscribe(old);
        }
        Ok(())
    }

    /// Waits up to `timeout` (rounded up to whole ms; zero polls) for one
    /// message and queues it. On a `file://` provider in read mode the end
    /// of the log is a [`BusError::Handle`] (liblcm does not tell it apart).
    pub fn handle_timeout(&mut self, timeout: Duration) -> Result<Handled, BusError> {
        let ms = timeout.as_micros().div_ceil(1000).min(i32::MAX as u128) as i32;
        let status = self.raw.handle_timeout(ms);
        // A signal (the safe-stop handlers' SIGINT/SIGTERM/SIGHUP) ends
        // liblcm's select() with EINTR: that is a wait cut short, not a
        // broken bus, so the loop goes on to see the stop request.
        let interrupted =
            status < 0 && std::io::Error::last_os_error().kind() == std::io::ErrorKind::Interrupted;
        self.flush_recording()?;
        match status {
            0 => Ok(Handled::Timeout),
            _ if interrupted => Ok(Handled::Timeout),
            s if s > 0 => Ok(Handled::Message),
            _ => Err(BusError::Handle {
                url: self.url.clone(),
            }),
        }
    }

    fn flush_recording(&mut self) -> Result<(), BusError> {
        if let Some((inbox, _, writer)) = &mut self.recording {
            let received: Vec<_> = inbox.queue.borrow_mut().drain(..).collect();
            for r in received {
                writer.write(r.recv_utime, &r.channel, &r.data)?;
            }
        }
        Ok(())
    }

    /// The oldest queued message, without waiting.
    pub fn try_recv(&mut self) -> Option<Event> {
        self.inbox.queue.borrow_mut().pop_front().map(|r| Event {
            channel: r.channel,
            data: r.data,
            recv_utime: r.recv_utime,
        })
    }

    /// The oldest queued message, waiting up to `timeout` for one.
    pub fn recv_timeout(&mut self, timeout: Duration) -> Result<Option<Event>, BusError> {
        let deadline = Instant::now() + timeout;
        loop {
            if let Some(event) = self.try_recv() {
                return Ok(Some(event));
            }
            let left = deadline.saturating_duration_since(Instant::now());
            if self.handle_timeout(left)? == Handled::Timeout && left.is_zero() {
                return Ok(self.try_recv());
            }
        }
    }

    /// Handles everything already waiting, without blocking; returns how many.
    pub fn poll(&mut self) -> Result<usize, BusError> {
        let mut handled = 0;
        while self.handle_timeout(Duration::ZERO)? == Handled::Message {
            handled += 1;
        }
        Ok(handled)
    }
}
